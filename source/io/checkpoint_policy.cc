/**
 * @file
 * When a run writes a checkpoint (io/checkpoint_policy.h).
 */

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
