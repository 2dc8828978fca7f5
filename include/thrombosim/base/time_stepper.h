#pragma once

/**
 * @file
 * Adaptive time stepping: the step grows by a factor when Newton converged in at most a
 * target number of iterations (or, with a tolerance, as the local error estimate asks), is cut
 * back after a failed step, stays within [dt_min, dt_max], and is shortened so that every
 * must-point is hit exactly.
 */

#include <algorithm>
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
      /** The integrator's order: 1 backward Euler, 2 BDF2 (base/time_integrator.h). */
      unsigned int order = 1;
      /**
       * The error the run may make, relative to each field's scale (0: the step is chosen by
       * Newton's iterations as above). A step to t_{n+1} may make its share,
       * tolerance dt / (t_{n+1} - start_time): about 2.3 tolerance per decade of time, which
       * in a dissipative problem (errors made a decade ago have decayed) keeps the error at
       * the order of the tolerance. A step above its share is redone smaller, and the next
       * step is dt (share / error)^(1 / order) times a safety factor, growing at most by the
       * growth factor.
       */
      double tolerance = 0.;
      /**
       * The smallest share a step gets: the noise of a converged solution (Newton's update
       * tolerance, and more), which a smaller step does not reduce.
       */
      double error_floor = 0.;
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

    /**
     * The step next_step() proposed was taken, with @p newton_iterations iterations and the
     * local error estimate @p error (as the tolerance, relative; negative: not known, the
     * step then stays as it is under a tolerance).
     */
    void
    accept(const unsigned int newton_iterations, const double error = -1.);

    /** The proposed step failed; returns false when the step cannot be cut any further. */
    bool
    reject();

    /**
     * The proposed step converged with the error estimate @p error above the tolerance: the
     * step to redo it with; false when it is at the minimum step already (it is then taken
     * as it is).
     */
    bool
    reject_for_error(const double error);

    /** With a tolerance: true if the step next_step() proposed, with error estimate @p error,
     *  must be redone. */
    bool
    too_inaccurate(const double error) const
    {
      return s.tolerance > 0. && error > allowed_error(next_step());
    }

    /** The error the step of size @p dt from time() may make: its share of the tolerance. */
    double
    allowed_error(const double dt) const
    {
      return std::max(s.tolerance * dt / (t + dt - s.start_time), s.error_floor);
    }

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
      double last_taken           = 0.; // the last step taken (0: none yet)
    };

    State
    state() const
    {
      return {t, dt, landed_on_must_point, last_taken};
    }

    /** Continues from @p state, as written by state() under the same settings. */
    void
    restore(const State &state)
    {
      t                    = state.t;
      dt                   = state.dt;
      landed_on_must_point = state.landed_on_must_point;
      last_taken           = state.last_taken;
    }

    /** The largest ratio of a BDF2 step to the one before it (zero-stable below 1 + sqrt 2). */
    static constexpr double max_bdf2_ratio = 2.;

  private:
    Settings            s;
    double              t;
    double              dt;
    std::vector<double> must;
    bool                landed_on_must_point = false;
    double              last_taken           = 0.;

    double
    next_must_point() const;
    /** The step to aim at: dt, within the ratio BDF2 allows to the last step. */
    double
    aimed_step() const;
    /** The factor the error estimate @p error of step @p taken asks of the step, in [lo, hi]. */
    double
    error_factor(const double error, const double taken, const double lo, const double hi) const;
    /** The segment that holds time @p t (the step's start), or null. */
    const Settings::Segment *
    segment_at(const double t) const;
    double
    max_step_at(const double t) const;
  };
} // namespace thrombosim
