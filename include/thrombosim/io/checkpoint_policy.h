#pragma once

/**
 * @file
 * When a run writes a checkpoint (the Checkpoint section, doc/running.md): every N converged
 * steps, at every must-point, every S seconds of wall time, at a signal, and how many it
 * keeps; every rank agrees on it (a signal may reach one rank only, the clock is rank 0's).
 * Only the decision: the files are io/checkpoint.h's.
 */

#include <thrombosim/io/parameters.h>

#include <cstddef>
#include <mpi.h>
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

    /** What every rank agrees on after a step. */
    struct Agreement
    {
      int  signal   = 0;     // the largest signal any rank has received (0: none)
      bool time_due = false; // time_due() of rank 0's @p wall_time
    };
    /** The signals of every rank and rank 0's time_due(@p wall_time). Collective. */
    Agreement
    agree(const MPI_Comm &mpi, const double wall_time) const;

    /**
     * The line a run stopped by @p signal after @p step at @p time (s) ends with, saying
     * where its checkpoint is (none without an output @p directory).
     */
    static std::string
    stopped_line(const int          signal,
                 const unsigned int step,
                 const double       time,
                 const std::string &directory);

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
