/**
 * @file
 * The run of a mixture problem (problems/mixture_problem.h): the parts wired, the time loop
 * (base/time_loop.h) over the mixture's steps between the run's first and last lines
 * (io/run_log.h), and a stage's start. The steps as the loop drives them:
 * mixture_problem_steps.cc; checkpoints and restart: mixture_problem_checkpoint.cc; the
 * mixture itself: mixture_system.cc; the entry points: run.cc.
 */

#include <deal.II/base/mpi.h>
#include <deal.II/base/multithread_info.h>
#include <deal.II/base/utilities.h>

#include <thrombosim/base/interruption.h>
#include <thrombosim/base/text.h>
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
    , prm_text(prm_text_in)
    , run_log(Utilities::MPI::this_mpi_process(mpi) == 0 && !quiet_in)
    , system(par, run_log, summary, phases)
    , writer(system.discretisation(), system.mixture_assembler(), system.mixture_material(), par)
  {}



  template <int dim>
  void
  MixtureProblem<dim>::setup()
  {
    // The time settings are checked here, so that `thrombosim check` refuses what `run` would
    // (the stepper's order of steps, the step-count guard), and before any file is written.
    TimeLoop(time_loop_settings(par, system.load_curves())).check_step_count();
    system.setup();
    reports     = std::make_unique<Reports<dim>>(system.discretisation(),
                                             system.mixture_assembler(),
                                             system.mixture_material(),
                                             par,
                                             system.mixture_material_ids(),
                                             summary);
    checkpoints = std::make_unique<Checkpoints<dim>>(system.discretisation(),
                                                     system.mixture_assembler(),
                                                     par,
                                                     prm_text);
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

    TimeLoop loop(time_loop_settings(par, system.load_curves()));
    system.start_at(loop.time(), loop.settings().stepper.initial_step);
    vtu_step = 0;
    if (!(restart && resume(loop)))
      {
        loop.start_stages(*this);
        reports->record(system.solution(), system.ghosted(), system.step());
        write_vtu(0);
      }
    first_step = loop.step();
    loop.run(*this);
    log_end(loop);
    return summary;
  }



  template <int dim>
  void
  MixtureProblem<dim>::enter_stage(const std::size_t k)
  {
    const Parameters::Stage &stage = par.stages[k];
    log_line("stage " + stage.name + " from t = " + scientific(system.step().time) + " s");
    if (stage.set_solutes.empty())
      return;
    system.set_solutes(stage.set_solutes);
    // A jump of the state: the integrator starts again (backward Euler, no trajectory).
    integrator.restart();
    trajectory.clear();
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
    summary.factorisations = system.linear().factorisations();
    run_log.end_progress();
    RunLog::Totals totals =
      RunLog::totals(summary, system.linear().total_iterations(), system.linear().amg_setups());
    if (estimates_errors())
      {
        totals.integrator = integrator.order() == 2 ? "BDF2" : "backward Euler";
        totals.tolerance  = par.time.tolerance;
      }
    log_line(RunLog::done_line(totals));
    log_line(RunLog::time_line(RunLog::phase_totals(phases, summary), summary.wall_seconds));
  }



  template class MixtureProblem<2>;
  template class MixtureProblem<3>;
} // namespace thrombosim
