#pragma once

/**
 * @file
 * Adaptive backward-Euler time stepping: the step grows by a factor when Newton converged in
 * at most a target number of iterations, is cut back after a failed step, stays within
 * [dt_min, dt_max], and is shortened so that every must-point is hit exactly.
 */

#include <vector>

namespace thrombosim
{
  class TimeStepper
  {
  public:
    struct Settings
    {
      double              start_time      = 0.;
      double              end_time        = 1.;
      double              initial_step    = 0.1;
      double              min_step        = 1e-6;
      double              max_step        = 1.;
      double              growth          = 1.5;
      double              cutback         = 0.5;
      unsigned int        easy_iterations = 4;
      std::vector<double> must_points;
      /** Restart from the initial step after each must-point (loads change there). */
      bool reset_at_must_points = true;
      /**
       * Intervals with their own step limits (the stages of a run), from @p start to the next
       * segment's start: the step restarts from @p initial_step at @p start and stays at most
       * @p max_step. Outside every segment the limits above hold.
       */
      struct Segment
      {
        double start        = 0.;
        double end          = 0.;
        double initial_step = 0.;
        double max_step     = 0.;
      };
      std::vector<Segment> segments;
    };

    explicit TimeStepper(const Settings &settings);

    double
    time() const
    {
      return t;
    }

    bool
    finished() const;

    /** The step to try next, shortened to land on the next must-point. */
    double
    next_step() const;

    /** The step next_step() proposed was taken, with @p newton_iterations iterations. */
    void
    accept(const unsigned int newton_iterations);

    /** The proposed step failed; returns false when the step cannot be cut any further. */
    bool
    reject();

    /** True if the last accepted step ended on a must-point. */
    bool
    at_must_point() const
    {
      return landed_on_must_point;
    }

    /** What changes as the stepper goes (a checkpoint stores it). */
    struct State
    {
      double t                    = 0.;
      double dt                   = 0.;
      bool   landed_on_must_point = false;
    };

    State
    state() const
    {
      return {t, dt, landed_on_must_point};
    }

    /** Continues from @p state, as written by state() under the same settings. */
    void
    restore(const State &state)
    {
      t                    = state.t;
      dt                   = state.dt;
      landed_on_must_point = state.landed_on_must_point;
    }

  private:
    Settings            s;
    double              t;
    double              dt;
    std::vector<double> must;
    bool                landed_on_must_point = false;

    double
    next_must_point() const;
    /** The segment that holds time @p t (the step's start), or null. */
    const Settings::Segment *
    segment_at(const double t) const;
    double
    max_step_at(const double t) const;
  };
} // namespace thrombosim
