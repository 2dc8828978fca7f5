#pragma once

/**
 * @file
 * The finite-element spaces of the mixture problem on a mesh: u in FE_Q(k_u)^dim, p-tilde in
 * FE_Q(k_p) and each solute in FE_Q(k_c) in mixture cells; u alone in solid-only cells
 * (FE_Nothing for the rest, no fake unknowns); dofs numbered field-wise (u, p-tilde, each
 * solute) and their MPI partition. Axisymmetric runs use dim = 2 with x = r, y = z: every
 * point quantity is 3D-embedded with the hoop direction as index 2, and integrals carry 2 pi R.
 */

#include <deal.II/base/index_set.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/tensor.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/hp/fe_collection.h>
#include <deal.II/hp/mapping_collection.h>
#include <deal.II/hp/q_collection.h>

#include <thrombosim/assembly/wall_cell.h>

#include <set>
#include <vector>

namespace thrombosim
{
  /**
   * What Discretisation::distribute() builds: the polynomial degrees (Finite element section),
   * the material ids of the solid-only cells (Mesh/Solid regions) and the wall's element
   * (Material/Solid region/Formulation). Filled from the parameters; no defaults here.
   */
  struct DiscretisationSpaces
  {
    unsigned int              degree_u = 0, degree_p = 0, degree_c = 0;
    std::vector<unsigned int> solid_regions;
    /** true: pbar and Jbar matched to degree_u (three-field); false: pointwise. */
    bool three_field_wall = false;
  };

  template <int dim>
  class Discretisation
  {
  public:
    Discretisation(const MPI_Comm                                     mpi,
                   const bool                                         axisymmetric,
                   const unsigned int                                 n_solutes,
                   dealii::parallel::distributed::Triangulation<dim> &tria);

    /** What distribute() builds (io/material_parameters.h's discretisation_spaces()). */
    using Spaces = DiscretisationSpaces;

    /** The spaces of @p spaces on the mesh; solid cells by material id. */
    void
    distribute(const Spaces &spaces);

    MPI_Comm                                           mpi;
    const bool                                         axisymmetric;
    const unsigned int                                 n_solutes;
    const unsigned int                                 n_components; // dim + 1 + n_solutes
    const unsigned int                                 n_fields;     // u, p-tilde, each solute
    dealii::parallel::distributed::Triangulation<dim> &tria;
    dealii::hp::FECollection<dim>                      fe;
    dealii::hp::QCollection<dim>                       quadrature;
    dealii::hp::QCollection<dim - 1>                   face_quadrature;
    dealii::hp::MappingCollection<dim>                 mapping;
    dealii::DoFHandler<dim>                            dof_handler;
    dealii::IndexSet                                   owned, relevant;
    std::vector<unsigned char>                         field_of_owned; // field of each owned dof
    std::set<dealii::types::material_id>               solid_ids;
    /**
     * The space of pbar and Jbar of the decoupled wall law in solid cells (Material/Solid
     * region/Formulation): the one matched to the displacement degree for three-field,
     * pointwise (no projection, the plain element) for displacement.
     */
    assembly::DilatationSpace wall_space = assembly::DilatationSpace::linear;

    bool
    is_solid(const typename dealii::DoFHandler<dim>::active_cell_iterator &cell) const
    {
      return cell->active_fe_index() == 1;
    }
    /** Field of FE component @p c: 0 for u, 1 for p-tilde, 2 + k for solute k. */
    unsigned int
    field_of_component(const unsigned int c) const
    {
      return c < dim ? 0 : c - dim + 1;
    }
    /** The integration weight of the geometry at @p x: 2 pi r in axisymmetry. */
    double
    weight(const dealii::Point<dim> &x) const
    {
      return axisymmetric ? 2. * dealii::numbers::PI * x[0] : 1.;
    }
  };

  /**
   * The 3x3 gradient of a dim-vector field, with the hoop term u_r/R in axisymmetry. On the
   * axis (R = 0, where u_r = 0 is constrained) the hoop term is its limit, du_r/dr.
   */
  template <int dim>
  dealii::Tensor<2, 3>
  embed_gradient(const dealii::Tensor<2, dim> &grad,
                 const dealii::Tensor<1, dim> &value,
                 const double                  R,
                 const bool                    axisymmetric)
  {
    dealii::Tensor<2, 3> G;
    for (unsigned int a = 0; a < dim; ++a)
      for (unsigned int b = 0; b < dim; ++b)
        G[a][b] = grad[a][b];
    if (axisymmetric)
      G[2][2] = R > 0. ? value[0] / R : grad[0][0];
    return G;
  }

  template <int dim>
  dealii::Tensor<1, 3>
  embed_vector(const dealii::Tensor<1, dim> &v)
  {
    dealii::Tensor<1, 3> r;
    for (unsigned int a = 0; a < dim; ++a)
      r[a] = v[a];
    return r;
  }
} // namespace thrombosim
