/**
 * @file
 * The mixture problem of a run (problems/mixture_problem.h): its parts wired, the Newton
 * system it is, and the run: the time loop (base/time_loop.h) over its steps, between its
 * first and last lines (io/run_log.h), and the Jacobian check's march. The steps as the loop
 * drives them: mixture_problem_steps.cc; set-up: mixture_problem_setup.cc; checkpoints and
 * restart: mixture_problem_checkpoint.cc; the entry points: run.cc.
 */

#include <deal.II/base/mpi.h>
#include <deal.II/base/multithread_info.h>
#include <deal.II/base/timer.h>
#include <deal.II/base/utilities.h>

#include <thrombosim/assembly/discretisation_tools.h>
#include <thrombosim/base/exceptions.h>
#include <thrombosim/base/interruption.h>
#include <thrombosim/base/text.h>
#include <thrombosim/base/time_loop.h>
#include <thrombosim/io/material_parameters.h>
#include <thrombosim/io/run_folder.h>
#include <thrombosim/io/solver_parameters.h>
#include <thrombosim/problems/mixture_problem.h>
#include <thrombosim/solvers/jacobian_check.h>

#include <unistd.h>

namespace thrombosim
{
  using namespace dealii;

  template <int dim>
  MixtureProblem<dim>::MixtureProblem(const Parameters  &par_in,
                                      const bool         quiet_in,
                                      const std::string &prm_text_in)
    : mpi(MPI_COMM_WORLD)
    , par(par_in)
    , prm_text(prm_text_in)
    , tria(MPI_COMM_WORLD)
    , disc(MPI_COMM_WORLD, par_in.axisymmetric, par_in.solutes.list.size(), tria)
    , material(material_settings(par_in))
    , bcs(disc, par.bc, boundary_context(par_in), curves, material.transport().R_theta_Phi)
    , assembler(disc, material, bcs)
    , linear_solver(linear_solver_settings(par_in))
    , newton(newton_settings(par_in), 2 + par_in.solutes.list.size())
    , writer(disc, assembler, material, par)
    , run_log(Utilities::MPI::this_mpi_process(mpi) == 0 && !quiet_in)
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
  MixtureProblem<dim>::set_time(const double t)
  {
    step_data.time = t;
    step_data.T_a =
      par.thrombus.active_stress * curves.get(par.thrombus.active_stress_curve).value(t);
    step_data.loads = bcs.face_loads(t);
  }



  template <int dim>
  void
  MixtureProblem<dim>::set_step(const double t_old, const double t_new, const double dt)
  {
    const TimeIntegrator::Weights w = integrator.weights(dt);
    step_data.dt                    = w.dt_eff;
    step_data.a_n                   = w.a_n;
    step_data.a_nm1                 = w.a_nm1;
    set_time(t_new);
    // The part of the step after Thrombus/Reactions start.
    step_data.reaction_dt = reaction_step(par, t_old, t_new);
  }



  template <int dim>
  void
  MixtureProblem<dim>::set_constraints(const bool homogeneous)
  {
    bcs.make_constraints(homogeneous, solution_ghosted);
  }



  template <int dim>
  void
  MixtureProblem<dim>::assemble(const bool with_matrix, const Vector &state, Vector &rhs)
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
  MixtureProblem<dim>::solve(Vector &rhs, Vector &update, const bool refactor)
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
      log_line(note);
    if (linear_solver.last_iterations() > 0 && run_log.is_open())
      run_log.file() << "    linear solver: " << linear_solver.last_iterations() << " iterations\n";
    bcs.constraints.distribute(update);
  }



  template <int dim>
  void
  MixtureProblem<dim>::field_norms(const Vector        &v,
                                   const bool           skip_constrained,
                                   std::vector<double> &norms) const
  {
    thrombosim::field_norms(disc, v, skip_constrained ? &bcs.constraints : nullptr, norms);
  }



  template <int dim>
  void
  MixtureProblem<dim>::state_changed(const Vector &state)
  {
    solution_ghosted = state;
  }



  template <int dim>
  RunSummary
  MixtureProblem<dim>::run()
  {
    clock.restart();
    run_log.set_terminal(par.output.progress && isatty(STDOUT_FILENO));
    install_signal_handlers();
    const bool restart = !restart_directory.empty();
    if (!par.output.directory.empty())
      open_run_folder(
        mpi, par.output.directory, prm_text, restart, run_log, &Checkpoints<dim>::remove_all_own);
    log_start();

    TimeLoop loop(time_loop_settings(par, curves));
    step_data.dt = loop.settings().stepper.initial_step;
    set_time(loop.time());
    step_data.reaction_dt = 0.;
    solution_ghosted      = solution;
    vtu_step              = 0;
    if (!(restart && resume(loop)))
      {
        loop.start_stages(*this);
        reports->record(solution, solution_ghosted, step_data);
        write_vtu(0);
      }
    first_step = loop.step();
    loop.run(*this);
    log_end(loop);
    return summary;
  }



  template <int dim>
  void
  MixtureProblem<dim>::log_start()
  {
    RunLog::Start start;
    start.axisymmetric              = par.axisymmetric;
    start.n_cells                   = summary.n_cells;
    start.n_dofs                    = summary.n_dofs;
    start.reference_volume          = summary.reference_volume;
    start.n_ranks                   = Utilities::MPI::n_mpi_processes(mpi);
    start.n_threads                 = MultithreadInfo::n_threads();
    const LinearSolverChoice solver = linear_solver_choice(par, summary.n_dofs, start.n_ranks);
    start.linear_solver             = solver.name;
    start.amg_unsuited              = solver.amg_unsuited;
    for (const std::string &line : RunLog::start_lines(start))
      log_line(line);
  }



  template <int dim>
  void
  MixtureProblem<dim>::log_end(const TimeLoop &loop)
  {
    summary.steps          = loop.step();
    summary.wall_seconds   = clock.wall_time();
    summary.factorisations = linear_solver.factorisations();
    run_log.end_progress();
    RunLog::Totals totals =
      RunLog::totals(summary, linear_solver.total_iterations(), linear_solver.amg_setups());
    if (estimates_errors())
      {
        totals.integrator = integrator.order() == 2 ? "BDF2" : "backward Euler";
        totals.tolerance  = par.time.tolerance;
      }
    log_line(RunLog::done_line(totals));
    log_line(RunLog::time_line(RunLog::phase_totals(phases, summary), summary.wall_seconds));
  }



  template <int dim>
  double
  MixtureProblem<dim>::jacobian_error(const unsigned int steps,
                                      const double       perturbation,
                                      std::string       *report)
  {
    // March a few steps so that the state is deformed and the history non-trivial.
    const double dt   = par.time.initial_step;
    double       time = 0.;
    set_time(0.);
    for (unsigned int s = 0; s < steps; ++s)
      {
        time += dt;
        set_step(time - dt, time, dt);
        solution_ghosted = solution;
        bcs.compute_dirichlet_targets(time);
        NewtonHistory h;
        newton.solve(*this, solution, h, nullptr);
        commit_history();
        integrator.accepted(dt); // BDF2: the checked step has its weights
      }
    jacobian_check::perturb(solution, perturbation);
    solution_ghosted = solution;
    time += dt;
    set_step(time - dt, time, dt);
    // The residual without constraints, as the differences see it.
    bcs.constraints.clear();
    bcs.constraints.reinit(disc.relevant);
    bcs.constraints.close();
    Vector rhs(disc.owned, mpi);
    assemble(true, solution, rhs);
    const auto unconstrained_rhs = [&](const Vector &x, Vector &r) {
      assembler.assemble(x, r, step_data, AssemblyOptions::unconstrained());
    };
    return jacobian_check::error(
      jacobian, solution, unconstrained_rhs, disc.field_of_owned, names, report);
  }



  template class MixtureProblem<2>;
  template class MixtureProblem<3>;
} // namespace thrombosim
