/**
 * @file
 * The discretised mixture (problems/mixture_system.h): its parts wired, its set-up (the mesh
 * and its checks against the parameters, problems/run_checks.h; the spaces, the field layout
 * and the matrix pattern; the initial state, assembly/initial_state.h), one step as Newton
 * solves it, the history commit, the solutes a stage sets, and the Jacobian check's march.
 */

#include <deal.II/base/timer.h>
#include <deal.II/base/utilities.h>

#include <thrombosim/assembly/discretisation_tools.h>
#include <thrombosim/assembly/initial_state.h>
#include <thrombosim/base/exceptions.h>
#include <thrombosim/base/interruption.h>
#include <thrombosim/base/text.h>
#include <thrombosim/io/history_footprint.h>
#include <thrombosim/io/material_parameters.h>
#include <thrombosim/io/solver_parameters.h>
#include <thrombosim/problems/meshes.h>
#include <thrombosim/problems/mixture_system.h>
#include <thrombosim/problems/run_checks.h>
#include <thrombosim/solvers/field_layout.h>
#include <thrombosim/solvers/jacobian_check.h>

#include <string>
#include <vector>

namespace thrombosim
{
  using namespace dealii;

  template <int dim>
  MixtureSystem<dim>::MixtureSystem(const Parameters &par_in,
                                    RunLog           &log,
                                    RunSummary       &summary_in,
                                    TimerOutput      &phases_in)
    : mpi(MPI_COMM_WORLD)
    , par(par_in)
    , run_log(log)
    , summary(summary_in)
    , phases(phases_in)
    , tria(MPI_COMM_WORLD)
    , disc(MPI_COMM_WORLD, par_in.axisymmetric, par_in.solutes.list.size(), tria)
    , material(material_settings(par_in))
    , bcs(disc, par.bc, boundary_context(par_in), curves, material.transport().R_theta_Phi)
    , assembler(disc, material, bcs)
    , linear_solver(linear_solver_settings(par_in))
    , newton(newton_settings(par_in), 2 + par_in.solutes.list.size())
  {
    names = {"u", "p"};
    for (const auto &sol : par.solutes.list)
      names.push_back(sol.name);
    read_load_curves(par, curves);
    bcs.check_curves_and_components();
    check_active_stress_curve(par, curves);
  }



  template <int dim>
  void
  MixtureSystem<dim>::setup()
  {
    make_mesh<dim>(par, tria);
    check_run_against_mesh(par, tria, bcs);
    disc.distribute(discretisation_spaces(par));
    // The fields of the unknowns, for a field-split preconditioner.
    linear_solver.set_layout(field_layout(disc, par.fe.degree_u));
    solution_owned.reinit(disc.owned, mpi);
    solution_ghosted.reinit(disc.owned, disc.relevant, mpi);
    // Initial state: u = 0, c = the initial concentrations, and p-tilde such that the fluid
    // pressure p = p-tilde + R theta Phi sum c is zero.
    const std::vector<SoluteStart> solutes = solute_starts(par);
    set_initial_state(disc, solutes, material.transport().R_theta_Phi, solution_owned);
    solution_ghosted = solution_owned;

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
    mixture_ids              = thrombosim::mixture_material_ids(disc);
    summary.reference_volume = reference_volume(disc);
    summary.n_dofs           = disc.dof_handler.n_dofs();
    summary.n_cells          = tria.n_global_active_cells();
  }



  template <int dim>
  void
  MixtureSystem<dim>::set_time(const double t)
  {
    step_data.time = t;
    step_data.T_a =
      par.thrombus.active_stress * curves.get(par.thrombus.active_stress_curve).value(t);
    step_data.loads = bcs.face_loads(t);
  }



  template <int dim>
  void
  MixtureSystem<dim>::start_at(const double t, const double dt)
  {
    step_data.dt = dt;
    set_time(t);
    step_data.reaction_dt = 0.;
    solution_ghosted      = solution_owned;
  }



  template <int dim>
  void
  MixtureSystem<dim>::set_step(const double                   t_old,
                               const double                   t_new,
                               const TimeIntegrator::Weights &w)
  {
    step_data.dt    = w.dt_eff;
    step_data.a_nm1 = w.a_nm1;
    set_time(t_new);
    // The part of the step after Thrombus/Reactions start.
    step_data.reaction_dt = reaction_step(par, t_old, t_new);
  }



  template <int dim>
  unsigned int
  MixtureSystem<dim>::solve_step(NewtonHistory &history, std::ostream *log)
  {
    solution_ghosted = solution_owned;
    bcs.compute_dirichlet_targets(step_data.time);
    return newton.solve(*this, solution_owned, history, log);
  }



  template <int dim>
  void
  MixtureSystem<dim>::commit_history()
  {
    TimerOutput::Scope             scope(phases, "history");
    double                         n_points = 0.;
    const materials::HistoryMemory memory =
      assembler.commit_history(solution_ghosted, step_data.reaction_dt, step_data.T_a, n_points);
    if (!material.fibres())
      return;
    const HistoryFootprint footprint = history_footprint(memory, n_points, mpi);
    summary.max_generations          = footprint.max_generations;
    summary.history_bytes_per_point  = footprint.bytes_per_point;
    history_report                   = footprint.line();
  }



  template <int dim>
  void
  MixtureSystem<dim>::set_solutes(const std::vector<std::string> &solutes)
  {
    std::vector<unsigned int> set;
    for (const std::string &name : solutes)
      set.push_back(bcs.solute_index(name));
    set_stage_solutes(
      disc, solute_starts(par), set, material.transport().R_theta_Phi, solution_owned);
    solution_ghosted = solution_owned;
    // The storage terms of the new state: the step after it sees no jump.
    commit_history();
  }



  template <int dim>
  double
  MixtureSystem<dim>::jacobian_error(const unsigned int steps,
                                     const double       perturbation,
                                     std::string       *report)
  {
    // March a few steps so that the state is deformed and the history non-trivial.
    TimeIntegrator integrator(par.time.order);
    const double   dt   = par.time.initial_step;
    double         time = 0.;
    set_time(0.);
    for (unsigned int s = 0; s < steps; ++s)
      {
        time += dt;
        set_step(time - dt, time, integrator.weights(dt));
        NewtonHistory h;
        solve_step(h, nullptr);
        commit_history();
        integrator.accepted(dt); // BDF2: the checked step has its weights
      }
    jacobian_check::perturb(solution_owned, perturbation);
    solution_ghosted = solution_owned;
    time += dt;
    set_step(time - dt, time, integrator.weights(dt));
    // The residual without constraints, as the differences see it.
    bcs.constraints.clear();
    bcs.constraints.reinit(disc.relevant);
    bcs.constraints.close();
    Vector rhs(disc.owned, mpi);
    assemble(true, solution_owned, rhs);
    const auto unconstrained_rhs = [&](const Vector &x, Vector &r) {
      assembler.assemble(x, r, step_data, AssemblyOptions::unconstrained());
    };
    return jacobian_check::error(
      jacobian, solution_owned, unconstrained_rhs, disc.field_of_owned, names, report);
  }



  template <int dim>
  void
  MixtureSystem<dim>::set_constraints(const bool homogeneous)
  {
    bcs.make_constraints(homogeneous, solution_ghosted);
  }



  template <int dim>
  void
  MixtureSystem<dim>::assemble(const bool with_matrix, const Vector &state, Vector &rhs)
  {
    TimerOutput::Scope clock(phases, "assembly");
    AssemblyOptions    options;
    options.with_matrix =
      with_matrix || Utilities::MPI::logical_or(bcs.constraints.has_inhomogeneities(), disc.mpi);
    if (options.with_matrix)
      ++summary.jacobian_assemblies;
    assembler.assemble(state, rhs, step_data, options, &jacobian);
  }



  template <int dim>
  void
  MixtureSystem<dim>::solve(Vector &rhs, Vector &update, const bool refactor)
  {
    try
      {
        TimerOutput::Scope clock(phases, "solve");
        linear_solver.solve(jacobian, update, rhs, refactor);
      }
    catch (const dealii::ExceptionBase &e)
      {
        // A singular or failed factorisation: the step is cut like any other failure.
        throw PhysicsError("the linear solver failed: " + exception_summary(e.what()));
      }
    if (const std::string note = linear_solver.take_note(); !note.empty())
      run_log.line(note);
    if (linear_solver.last_iterations() > 0 && run_log.is_open())
      run_log.file() << "    linear solver: " << linear_solver.last_iterations() << " iterations\n";
    bcs.constraints.distribute(update);
  }



  template <int dim>
  void
  MixtureSystem<dim>::field_norms(const Vector        &v,
                                  const bool           skip_constrained,
                                  std::vector<double> &norms) const
  {
    thrombosim::field_norms(disc, v, skip_constrained ? &bcs.constraints : nullptr, norms);
  }



  template <int dim>
  void
  MixtureSystem<dim>::state_changed(const Vector &state)
  {
    solution_ghosted = state;
  }



  template class MixtureSystem<2>;
  template class MixtureSystem<3>;
} // namespace thrombosim
