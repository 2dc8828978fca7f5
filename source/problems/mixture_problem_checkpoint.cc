/**
 * @file
 * The mixture problem's durable side (problems/mixture_problem.h, doc/running.md): the
 * checkpoints the time loop writes (after each attempt, when io/checkpoint_policy.h asks or
 * at a signal; when the run cannot go on) and the restart from them. The files themselves are
 * io/checkpoint.h's, the output folder io/run_folder.h's.
 */

#include <deal.II/base/timer.h>

#include <thrombosim/base/exceptions.h>
#include <thrombosim/io/checkpoint.h>
#include <thrombosim/problems/mixture_problem.h>

#include <string>
#include <vector>

namespace thrombosim
{
  using namespace dealii;

  template <int dim>
  void
  MixtureProblem<dim>::set_restart(const std::string &directory,
                                   const bool         if_any,
                                   const bool         force)
  {
    restart_directory = directory;
    restart_if_any    = if_any;
    force_restart     = force;
  }



  template <int dim>
  void
  MixtureProblem<dim>::write_checkpoint(const TimeLoop    &loop,
                                        const std::string &why,
                                        const double       wall_time)
  {
    checkpoint_policy.written(wall_time);
    if (par.output.directory.empty())
      return;
    RunState rs;
    rs.loop        = loop.state();
    rs.newton      = system.newton_solver().scales();
    rs.summary     = summary;
    rs.pvd_records = writer.records();
    rs.integrator  = integrator.state();
    rs.trajectory  = trajectory.owned_entries(system.discretisation().owned);
    Timer write_timer;
    checkpoints->write(par.output.directory, rs, system.solution());
    if (!run_log.is_open())
      return;
    // What it cost: the write's wall time and the newest checkpoint's size on disk (rank 0
    // writes the log; the sizes of every rank's file are there).
    RunLog::Checkpoint c;
    c.seconds = write_timer.wall_time();
    c.bytes   = Checkpoints<dim>::newest_bytes(par.output.directory);
    c.step    = rs.loop.step;
    c.time    = system.step().time;
    c.why     = why;
    run_log.file() << RunLog::checkpoint_line(c) << '\n';
  }



  template <int dim>
  bool
  MixtureProblem<dim>::resume(TimeLoop &loop)
  {
    RunState                 rs;
    std::vector<std::string> messages;
    const bool               restarted =
      checkpoints->read(restart_directory, force_restart, rs, system.solution(), messages);
    for (const std::string &m : messages)
      log_line(m);
    if (!restarted && !restart_if_any)
      throw InputError("--restart: " + restart_directory +
                       " holds no checkpoint (no checkpoints/step-* folder)");
    if (!restarted)
      return false;
    loop.restore(rs.loop);
    vtu_step = rs.loop.step;
    system.newton_solver().restore(rs.newton);
    rs.restore_summary(summary); // the tables and counters so far; the mesh counts this run's
    writer.restore_records(rs.pvd_records);
    integrator.restore(rs.integrator);
    trajectory.restore(rs.trajectory, system.discretisation().owned, mpi);
    system.update_ghosted();
    system.set_time(loop.time());
    return true;
  }



  template <int dim>
  void
  MixtureProblem<dim>::after_attempt(const TimeLoop &loop, const bool converged)
  {
    TimerOutput::Scope                scope(phases, "output");
    const double                      wall_time = clock.wall_time();
    const CheckpointPolicy::Agreement all       = checkpoint_policy.agree(mpi, wall_time);
    if (all.signal != 0)
      {
        write_checkpoint(loop, "signal " + std::to_string(all.signal), wall_time);
        if (vtu_step != loop.step() && par.output.vtu)
          write_vtu(loop.step());
        run_log.end_progress();
        const std::string what = CheckpointPolicy::stopped_line(all.signal,
                                                                loop.step(),
                                                                system.step().time,
                                                                par.output.directory);
        log_line(what);
        throw Interrupted(what + "; continue with the same command and --resume");
      }
    CheckpointPolicy::Step step;
    step.step             = loop.step();
    step.converged        = converged;
    step.at_must_point    = loop.stepper().at_must_point();
    step.finished         = loop.stepper().finished();
    step.time_due         = all.time_due;
    const std::string why = checkpoint_policy.reason(step);
    if (!why.empty())
      write_checkpoint(loop, why, wall_time);
  }



  template class MixtureProblem<2>;
  template class MixtureProblem<3>;
} // namespace thrombosim
