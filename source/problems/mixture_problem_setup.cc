/**
 * @file
 * The mixture problem's set-up (problems/mixture_problem.h): the mesh and its checks against
 * the parameters (problems/run_checks.h), the spaces, the field layout and the matrix pattern,
 * the initial state, and the solutes a stage sets at its start (assembly/initial_state.h).
 */

#include <thrombosim/assembly/discretisation_tools.h>
#include <thrombosim/assembly/initial_state.h>
#include <thrombosim/base/text.h>
#include <thrombosim/base/time_loop.h>
#include <thrombosim/io/material_parameters.h>
#include <thrombosim/problems/meshes.h>
#include <thrombosim/problems/mixture_problem.h>
#include <thrombosim/problems/run_checks.h>
#include <thrombosim/solvers/field_layout.h>

#include <string>
#include <vector>

namespace thrombosim
{
  using namespace dealii;

  template <int dim>
  void
  MixtureProblem<dim>::setup()
  {
    // The time settings are checked here, so that `thrombosim check` refuses what `run` would
    // (the stepper's order of steps, the step-count guard), and before any file is written.
    TimeLoop(time_loop_settings(par, curves)).check_step_count();
    make_mesh<dim>(par, tria);
    check_run_against_mesh(par, tria, bcs);
    disc.distribute(discretisation_spaces(par));
    // The fields of the unknowns, for a field-split preconditioner.
    linear_solver.set_layout(field_layout(disc, par.fe.degree_u));
    solution.reinit(disc.owned, mpi);
    solution_ghosted.reinit(disc.owned, disc.relevant, mpi);
    // Initial state: u = 0, c = the initial concentrations, and p-tilde such that the fluid
    // pressure p = p-tilde + R theta Phi sum c is zero.
    const std::vector<SoluteStart> solutes = solute_starts(par);
    set_initial_state(disc, solutes, material.transport().R_theta_Phi, solution);
    solution_ghosted = solution;

    // The sparsity pattern must hold every Dirichlet coupling that any constraint set makes.
    bcs.compute_dirichlet_targets(0.);
    bcs.make_constraints(false, solution_ghosted);
    linear_solver.release(); // its factorisation refers to the old matrix
    reinit_matrix(disc, bcs.constraints, jacobian);

    std::vector<double> c0;
    for (const SoluteStart &solute : solutes)
      c0.push_back(solute.at_start());
    assembler.setup_history(c0);
    set_time(0.);
    step_data.reaction_dt = 0.;
    commit_history(); // the storage terms of the initial state, region values included
    mixture_ids              = mixture_material_ids(disc);
    summary.reference_volume = reference_volume(disc);
    summary.n_dofs           = disc.dof_handler.n_dofs();
    summary.n_cells          = tria.n_global_active_cells();
    reports = std::make_unique<Reports<dim>>(disc, assembler, material, par, mixture_ids, summary);
    checkpoints = std::make_unique<Checkpoints<dim>>(disc, assembler, par, prm_text);
  }



  template <int dim>
  void
  MixtureProblem<dim>::enter_stage(const std::size_t k)
  {
    const Parameters::Stage &stage = par.stages[k];
    log_line("stage " + stage.name + " from t = " + scientific(step_data.time) + " s");
    if (stage.set_solutes.empty())
      return;
    // Each solute the stage sets goes from 0 to its initial (or region) concentration in the
    // mixture cells, at constant fluid pressure p = p-tilde + R theta Phi sum c.
    std::vector<unsigned int> set;
    for (const std::string &name : stage.set_solutes)
      set.push_back(bcs.solute_index(name));
    set_stage_solutes(disc, solute_starts(par), set, material.transport().R_theta_Phi, solution);
    solution_ghosted = solution;
    // A jump of the state: the integrator starts again (backward Euler, no trajectory).
    integrator.restart();
    trajectory.clear();
    // The storage terms of the new state: the step after it sees no jump.
    commit_history();
  }



  template class MixtureProblem<2>;
  template class MixtureProblem<3>;
} // namespace thrombosim
