/**
 * @file
 * Queries of a discretisation (assembly/discretisation_tools.h).
 */

#include <deal.II/base/mpi.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/hp/fe_values.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/sparsity_tools.h>

#include <thrombosim/assembly/discretisation_tools.h>

#include <cmath>
#include <set>

namespace thrombosim
{
  using namespace dealii;

  template <int dim>
  std::vector<types::material_id>
  mixture_material_ids(const Discretisation<dim> &disc)
  {
    std::set<types::material_id> local_ids;
    for (const auto &cell : disc.dof_handler.active_cell_iterators())
      if (cell->is_locally_owned() && !disc.is_solid(cell))
        local_ids.insert(cell->material_id());
    std::set<types::material_id> all_ids;
    for (const auto &v : Utilities::MPI::all_gather(
           disc.mpi, std::vector<types::material_id>(local_ids.begin(), local_ids.end())))
      all_ids.insert(v.begin(), v.end());
    return std::vector<types::material_id>(all_ids.begin(), all_ids.end());
  }



  template <int dim>
  double
  reference_volume(const Discretisation<dim> &disc)
  {
    hp::FEValues<dim> fv(disc.mapping,
                         disc.fe,
                         disc.quadrature,
                         update_quadrature_points | update_JxW_values);
    double            volume = 0.;
    for (const auto &cell : disc.dof_handler.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          fv.reinit(cell);
          const auto &v = fv.get_present_fe_values();
          for (unsigned int q = 0; q < v.n_quadrature_points; ++q)
            volume += v.JxW(q) * disc.weight(v.quadrature_point(q));
        }
    return Utilities::MPI::sum(volume, disc.mpi);
  }



  template <int dim>
  void
  field_norms(const Discretisation<dim>           &disc,
              const TrilinosWrappers::MPI::Vector &v,
              const AffineConstraints<double>     *skip,
              std::vector<double>                 &norms)
  {
    std::vector<double> local(disc.n_fields, 0.);
    norms.assign(disc.n_fields, 0.);
    unsigned int k = 0;
    for (const auto i : disc.owned)
      {
        const unsigned int f = disc.field_of_owned[k++];
        if (skip != nullptr && skip->is_constrained(i))
          continue;
        local[f] += v[i] * v[i];
      }
    for (unsigned int f = 0; f < disc.n_fields; ++f)
      norms[f] = std::sqrt(Utilities::MPI::sum(local[f], disc.mpi));
  }



  template <int dim>
  void
  reinit_matrix(const Discretisation<dim>       &disc,
                const AffineConstraints<double> &constraints,
                TrilinosWrappers::SparseMatrix  &matrix)
  {
    DynamicSparsityPattern dsp(disc.relevant);
    DoFTools::make_sparsity_pattern(disc.dof_handler, dsp, constraints, true);
    SparsityTools::distribute_sparsity_pattern(dsp, disc.owned, disc.mpi, disc.relevant);
    matrix.reinit(disc.owned, disc.owned, dsp, disc.mpi);
  }

  template std::vector<types::material_id>
  mixture_material_ids(const Discretisation<2> &);
  template std::vector<types::material_id>
  mixture_material_ids(const Discretisation<3> &);
  template double
  reference_volume(const Discretisation<2> &);
  template double
  reference_volume(const Discretisation<3> &);
  template void
  field_norms(const Discretisation<2> &,
              const TrilinosWrappers::MPI::Vector &,
              const AffineConstraints<double> *,
              std::vector<double> &);
  template void
  field_norms(const Discretisation<3> &,
              const TrilinosWrappers::MPI::Vector &,
              const AffineConstraints<double> *,
              std::vector<double> &);
  template void
  reinit_matrix(const Discretisation<2> &,
                const AffineConstraints<double> &,
                TrilinosWrappers::SparseMatrix &);
  template void
  reinit_matrix(const Discretisation<3> &,
                const AffineConstraints<double> &,
                TrilinosWrappers::SparseMatrix &);
} // namespace thrombosim
