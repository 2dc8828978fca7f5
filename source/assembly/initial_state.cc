/**
 * @file
 * The initial state and a stage's solutes (assembly/initial_state.h).
 */

#include <deal.II/base/function.h>
#include <deal.II/numerics/vector_tools.h>

#include <thrombosim/assembly/initial_state.h>

#include <set>
#include <utility>
#include <vector>

namespace thrombosim
{
  using namespace dealii;

  template <int dim>
  void
  set_initial_state(const Discretisation<dim>      &disc,
                    const std::vector<SoluteStart> &solutes,
                    const double                    R_theta_Phi,
                    TrilinosWrappers::MPI::Vector  &solution)
  {
    std::vector<double> initial(disc.n_components, 0.);
    for (unsigned int k = 0; k < disc.n_solutes; ++k)
      {
        initial[dim + 1 + k] = solutes[k].at_start();
        initial[dim] -= R_theta_Phi * solutes[k].at_start();
      }
    VectorTools::interpolate(disc.mapping,
                             disc.dof_handler,
                             Functions::ConstantFunction<dim>(initial),
                             solution);
    // Per-region initial concentrations (and the matching p-tilde), cell by cell; a dof shared
    // by several cells of the region is corrected once.
    std::vector<types::global_dof_index>                       dofs;
    std::set<std::pair<types::global_dof_index, unsigned int>> corrected;
    for (unsigned int k = 0; k < disc.n_solutes; ++k)
      for (const auto &[id, value] : solutes[k].set_by_stage ?
                                       std::vector<std::pair<unsigned int, double>>() :
                                       solutes[k].initial_by_region)
        for (const auto &cell : disc.dof_handler.active_cell_iterators())
          if (cell->is_locally_owned() && cell->material_id() == id && !disc.is_solid(cell))
            {
              const auto &cfe = cell->get_fe();
              dofs.resize(cfe.n_dofs_per_cell());
              cell->get_dof_indices(dofs);
              for (unsigned int i = 0; i < dofs.size(); ++i)
                if (disc.owned.is_element(dofs[i]))
                  {
                    const unsigned int c = cfe.system_to_component_index(i).first;
                    if (c == dim + 1 + k)
                      solution[dofs[i]] = value;
                    else if (c == dim && corrected.insert({dofs[i], k}).second)
                      solution[dofs[i]] =
                        double(solution[dofs[i]]) - R_theta_Phi * (value - solutes[k].initial);
                  }
            }
    solution.compress(VectorOperation::insert);
  }



  template <int dim>
  void
  set_stage_solutes(const Discretisation<dim>       &disc,
                    const std::vector<SoluteStart>  &solutes,
                    const std::vector<unsigned int> &set,
                    const double                     R_theta_Phi,
                    TrilinosWrappers::MPI::Vector   &solution)
  {
    std::vector<types::global_dof_index> dofs;
    std::set<types::global_dof_index>    done;
    for (const unsigned int k : set)
      {
        const SoluteStart &sol = solutes[k];
        done.clear();
        for (const auto &cell : disc.dof_handler.active_cell_iterators())
          if (cell->is_locally_owned() && !disc.is_solid(cell))
            {
              double value = sol.initial;
              for (const auto &[id, v] : sol.initial_by_region)
                if (cell->material_id() == id)
                  value = v;
              const auto &cfe = cell->get_fe();
              dofs.resize(cfe.n_dofs_per_cell());
              cell->get_dof_indices(dofs);
              for (unsigned int i = 0; i < dofs.size(); ++i)
                if (disc.owned.is_element(dofs[i]) && done.insert(dofs[i]).second)
                  {
                    const unsigned int c = cfe.system_to_component_index(i).first;
                    if (c == dim + 1 + k)
                      solution[dofs[i]] = value;
                    else if (c == dim)
                      // Written, not added: mixing add and set on a Trilinos vector makes a
                      // rank assemble (collectively) when the mode switches: a deadlock.
                      solution[dofs[i]] = double(solution[dofs[i]]) - R_theta_Phi * value;
                  }
            }
      }
    solution.compress(VectorOperation::insert);
  }

  template void
  set_initial_state(const Discretisation<2> &,
                    const std::vector<SoluteStart> &,
                    const double,
                    TrilinosWrappers::MPI::Vector &);
  template void
  set_initial_state(const Discretisation<3> &,
                    const std::vector<SoluteStart> &,
                    const double,
                    TrilinosWrappers::MPI::Vector &);
  template void
  set_stage_solutes(const Discretisation<2> &,
                    const std::vector<SoluteStart> &,
                    const std::vector<unsigned int> &,
                    const double,
                    TrilinosWrappers::MPI::Vector &);
  template void
  set_stage_solutes(const Discretisation<3> &,
                    const std::vector<SoluteStart> &,
                    const std::vector<unsigned int> &,
                    const double,
                    TrilinosWrappers::MPI::Vector &);
} // namespace thrombosim
