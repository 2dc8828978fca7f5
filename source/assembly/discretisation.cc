/**
 * @file
 * The finite-element spaces of the mixture problem (assembly/discretisation.h).
 */

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/dofs/dof_renumbering.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_nothing.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/mapping_q.h>

#include <thrombosim/assembly/discretisation.h>

namespace thrombosim
{
  using namespace dealii;

  template <int dim>
  Discretisation<dim>::Discretisation(const MPI_Comm                             mpi,
                                      const bool                                 axisymmetric,
                                      const unsigned int                         n_solutes,
                                      parallel::distributed::Triangulation<dim> &tria)
    : mpi(mpi)
    , axisymmetric(axisymmetric)
    , n_solutes(n_solutes)
    , n_components(dim + 1 + n_solutes)
    , n_fields(2 + n_solutes)
    , tria(tria)
    , dof_handler(tria)
  {}



  template <int dim>
  void
  Discretisation<dim>::distribute(const Spaces &spaces)
  {
    solid_ids =
      std::set<types::material_id>(spaces.solid_regions.begin(), spaces.solid_regions.end());
    wall_space = spaces.three_field_wall ? assembly::default_dilatation_space(spaces.degree_u) :
                                           assembly::DilatationSpace::pointwise;
    {
      const FE_Q<dim> fe_u(spaces.degree_u), fe_p(spaces.degree_p), fe_c(spaces.degree_c);
      std::vector<const FiniteElement<dim> *> elements       = {&fe_u, &fe_p};
      std::vector<unsigned int>               multiplicities = {dim, 1};
      if (n_solutes > 0)
        {
          elements.push_back(&fe_c);
          multiplicities.push_back(n_solutes);
        }
      fe.push_back(FESystem<dim>(elements, multiplicities));
      // Solid-only regions: displacement alone; FE_Nothing puts no fake unknowns there, and
      // because it is dominated by FE_Q the mixture's p-tilde and c stay free on the
      // interface, which is therefore impermeable (a natural condition).
      const FE_Nothing<dim>                   nothing;
      std::vector<const FiniteElement<dim> *> solid_elements = {&fe_u, &nothing};
      std::vector<unsigned int>               solid_mult     = {dim, 1};
      if (n_solutes > 0)
        {
          solid_elements.push_back(&nothing);
          solid_mult.push_back(n_solutes);
        }
      fe.push_back(FESystem<dim>(solid_elements, solid_mult));
    }
    quadrature.push_back(QGauss<dim>(spaces.degree_u + 1));
    face_quadrature.push_back(QGauss<dim - 1>(spaces.degree_u + 1));
    for (const auto &cell : dof_handler.active_cell_iterators())
      if (cell->is_locally_owned() && solid_ids.count(cell->material_id()))
        cell->set_active_fe_index(1);
    quadrature.push_back(QGauss<dim>(spaces.degree_u + 1));
    face_quadrature.push_back(QGauss<dim - 1>(spaces.degree_u + 1));
    mapping.push_back(MappingQ<dim>(1));

    dof_handler.distribute_dofs(fe);
    // Field-wise numbering: u, p-tilde, then each solute, so that fields are contiguous.
    std::vector<unsigned int> block(n_components, 0);
    for (unsigned int c = dim; c < block.size(); ++c)
      block[c] = field_of_component(c);
    DoFRenumbering::component_wise(dof_handler, block);
    owned    = dof_handler.locally_owned_dofs();
    relevant = DoFTools::extract_locally_relevant_dofs(dof_handler);
    field_of_owned.assign(owned.n_elements(), 0);
    std::vector<types::global_dof_index> dofs;
    for (const auto &cell : dof_handler.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          dofs.resize(cell->get_fe().n_dofs_per_cell());
          cell->get_dof_indices(dofs);
          for (unsigned int i = 0; i < dofs.size(); ++i)
            if (owned.is_element(dofs[i]))
              field_of_owned[owned.index_within_set(dofs[i])] =
                field_of_component(cell->get_fe().system_to_component_index(i).first);
        }
  }

  template class Discretisation<2>;
  template class Discretisation<3>;
} // namespace thrombosim
