/**
 * @file
 * The mixture problem of a run (problems/mixture_problem.h): its parts wired, the Newton
 * system it is, and the run: the time loop (base/time_loop.h) over its steps. The steps as
 * the loop drives them: mixture_problem_steps.cc; set-up: mixture_problem_setup.cc;
 * checkpoints and restart: mixture_problem_checkpoint.cc; the run's first and last lines and
 * the Jacobian check: mixture_problem_diagnostics.cc; the entry points: run.cc.
 */

#include <deal.II/base/mpi.h>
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
    , quiet(quiet_in)
    , prm_text(prm_text_in)
    , pcout(std::cout, Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0 && !quiet_in)
    , tria(MPI_COMM_WORLD)
    , disc(MPI_COMM_WORLD, par_in.axisymmetric, par_in.solutes.list.size(), tria)
    , material(material_settings(par_in))
    , bcs(disc, par.bc, boundary_context(par_in), curves, material.transport().R_theta_Phi)
    , assembler(disc, material, bcs)
    , linear_solver(linear_solver_settings(par_in))
    , newton(newton_settings(par_in), 2 + par_in.solutes.list.size())
    , writer(disc, assembler, material, par)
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
    step_data.dt = dt;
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
  TimeLoop::Settings
  MixtureProblem<dim>::loop_settings() const
  {
    TimeLoop::Settings settings;
    settings.stepper   = run_time_settings(par, curves);
    settings.max_steps = par.time.max_steps;
    for (const Parameters::Stage &stage : par.stages)
      settings.stage_durations.push_back(stage.duration);
    return settings;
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

    TimeLoop loop(loop_settings());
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



  template class MixtureProblem<2>;
  template class MixtureProblem<3>;
} // namespace thrombosim
