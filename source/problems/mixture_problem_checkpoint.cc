/**
 * @file
 * The mixture problem's durable side (problems/mixture_problem.h, doc/running.md): the
 * checkpoints the time loop writes (Checkpoint section, must-points, a signal, a run that
 * cannot go on) and the restart from them. The files themselves are io/checkpoint.h's, the
 * output folder io/run_folder.h's.
 */

#include <deal.II/base/mpi.h>
#include <deal.II/base/timer.h>

#include <thrombosim/base/exceptions.h>
#include <thrombosim/base/interruption.h>
#include <thrombosim/base/text.h>
#include <thrombosim/io/checkpoint.h>
#include <thrombosim/problems/mixture_problem.h>

#include <cstdint>
#include <iomanip>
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
    rs.newton      = newton.scales();
    rs.summary     = summary;
    rs.pvd_records = writer.records();
    Timer write_timer;
    checkpoints->write(par.output.directory, rs, solution);
    const double seconds = write_timer.wall_time();
    if (run_log.is_open())
      {
        // What it cost: the write's wall time and the newest checkpoint's size on disk (rank
        // 0 writes the log; the sizes of every rank's file are there).
        const std::uintmax_t bytes = Checkpoints<dim>::newest_bytes(par.output.directory);
        run_log.file() << "checkpoint after step " << rs.loop.step << " at t = " << step_data.time
                       << " (" << why << "; " << std::fixed << std::setprecision(2) << seconds
                       << " s, " << std::setprecision(1) << bytes / 1e6 << " MB)"
                       << std::defaultfloat << std::setprecision(6) << '\n';
      }
  }



  template <int dim>
  bool
  MixtureProblem<dim>::resume(TimeLoop &loop)
  {
    RunState                 rs;
    std::vector<std::string> messages;
    const bool               restarted =
      checkpoints->read(restart_directory, force_restart, rs, solution, messages);
    for (const std::string &m : messages)
      log_line(m);
    if (!restarted && !restart_if_any)
      throw InputError("--restart: " + restart_directory +
                       " holds no checkpoint (no checkpoints/step-* folder)");
    if (!restarted)
      return false;
    loop.restore(rs.loop);
    vtu_step = rs.loop.step;
    newton.restore(rs.newton);
    rs.restore_summary(summary); // the tables and counters so far; the mesh counts this run's
    writer.restore_records(rs.pvd_records);
    solution_ghosted = solution;
    set_time(loop.time());
    return true;
  }



  template <int dim>
  void
  MixtureProblem<dim>::checkpoint_after_step(const TimeLoop &loop,
                                             const bool      converged,
                                             const double    wall_time)
  {
    // Every rank takes the same decision: a signal may reach one rank only, the wall clock is
    // rank 0's.
    const bool by_time =
      Utilities::MPI::this_mpi_process(mpi) == 0 && checkpoint_policy.time_due(wall_time);
    const unsigned int flags[2] = {static_cast<unsigned int>(pending_signal()), by_time ? 1u : 0u};
    unsigned int       all[2];
    Utilities::MPI::max(ArrayView<const unsigned int>(flags, 2),
                        mpi,
                        ArrayView<unsigned int>(all, 2));
    if (all[0] != 0)
      {
        const std::string signal = "signal " + std::to_string(all[0]);
        write_checkpoint(loop, signal, wall_time);
        if (vtu_step != loop.step() && par.output.vtu)
          write_vtu(loop.step());
        run_log.end_progress();
        const std::string where = par.output.directory.empty() ?
                                    std::string("no output directory: no checkpoint") :
                                    "checkpoint in " + par.output.directory + "/checkpoints";
        const std::string what  = "stopped by " + signal + " after step " +
                                 std::to_string(loop.step()) +
                                 " at t = " + scientific(step_data.time) + " s (" + where + ")";
        log_line(what);
        throw Interrupted(what + "; continue with the same command and --resume");
      }
    CheckpointPolicy::Step step;
    step.step             = loop.step();
    step.converged        = converged;
    step.at_must_point    = loop.stepper().at_must_point();
    step.finished         = loop.stepper().finished();
    step.time_due         = all[1] != 0;
    const std::string why = checkpoint_policy.reason(step);
    if (!why.empty())
      write_checkpoint(loop, why, wall_time);
  }



  template class MixtureProblem<2>;
  template class MixtureProblem<3>;
} // namespace thrombosim
