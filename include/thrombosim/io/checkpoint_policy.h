#pragma once

/**
 * @file
 * When a run writes a checkpoint (the Checkpoint section, doc/running.md): every N converged
 * steps, at every must-point, every S seconds of wall time, and how many it keeps. Only the
 * decision: the files are io/checkpoint.h's, the collective agreement (a signal on one rank,
 * rank 0's clock) the caller's.
 */

#include <thrombosim/io/parameters.h>

#include <cstddef>
#include <string>

namespace thrombosim
{
  class CheckpointPolicy
  {
  public:
    explicit CheckpointPolicy(const Parameters::Checkpoint &settings);

    /** Whether Every seconds asks for a checkpoint at wall time @p wall_time. */
    bool
    time_due(const double wall_time) const;

    /** What the step says about the next checkpoint. */
    struct Step
    {
      unsigned int step          = 0;     // converged steps so far
      bool         converged     = false; // the attempt just made converged
      bool         at_must_point = false; // ... and landed on a must-point
      bool         finished      = false; // the run is at its end time
      bool         time_due      = false; // time_due(), agreed by every rank
    };

    /**
     * The reason for a checkpoint after @p step (the Checkpoint parameter that asks for it),
     * or "" for none. None at the end (the outputs are complete) or after a failed attempt.
     */
    std::string
    reason(const Step &step) const;

    /** A checkpoint was written at wall time @p wall_time (the clock restarts there). */
    void
    written(const double wall_time)
    {
      last_written = wall_time;
    }

    /** Whether the checkpoint @p index of a list newest first is kept (Keep). */
    bool
    keeps(const std::size_t index) const
    {
      return index < s.keep;
    }

  private:
    const Parameters::Checkpoint s;
    double                       last_written = 0.;
  };
} // namespace thrombosim
