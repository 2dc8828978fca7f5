/**
 * @file
 * When a run writes a checkpoint (io/checkpoint_policy.h).
 */

#include <deal.II/base/array_view.h>
#include <deal.II/base/mpi.h>

#include <thrombosim/base/interruption.h>
#include <thrombosim/base/text.h>
#include <thrombosim/io/checkpoint_policy.h>

#include <string>

namespace thrombosim
{
  CheckpointPolicy::CheckpointPolicy(const Parameters::Checkpoint &settings)
    : s(settings)
  {}



  bool
  CheckpointPolicy::time_due(const double wall_time) const
  {
    return s.every_seconds > 0. && wall_time - last_written >= s.every_seconds;
  }



  CheckpointPolicy::Agreement
  CheckpointPolicy::agree(const MPI_Comm &mpi, const double wall_time) const
  {
    using namespace dealii;
    const bool         by_time  = Utilities::MPI::this_mpi_process(mpi) == 0 && time_due(wall_time);
    const unsigned int flags[2] = {static_cast<unsigned int>(pending_signal()), by_time ? 1u : 0u};
    unsigned int       all[2];
    Utilities::MPI::max(ArrayView<const unsigned int>(flags, 2),
                        mpi,
                        ArrayView<unsigned int>(all, 2));
    Agreement a;
    a.signal   = static_cast<int>(all[0]);
    a.time_due = all[1] != 0;
    return a;
  }



  std::string
  CheckpointPolicy::stopped_line(const int          signal,
                                 const unsigned int step,
                                 const double       time,
                                 const std::string &directory)
  {
    const std::string where = directory.empty() ?
                                std::string("no output directory: no checkpoint") :
                                "checkpoint in " + directory + "/checkpoints";
    return "stopped by signal " + std::to_string(signal) + " after step " + std::to_string(step) +
           " at t = " + scientific(time) + " s (" + where + ")";
  }



  std::string
  CheckpointPolicy::reason(const Step &step) const
  {
    if (!step.converged || step.finished)
      return "";
    if (s.every_steps > 0 && step.step % s.every_steps == 0)
      return "Checkpoint/Every steps";
    if (s.must_points && step.at_must_point)
      return "Checkpoint/At must points";
    if (step.time_due)
      return "Checkpoint/Every seconds";
    return "";
  }
} // namespace thrombosim
