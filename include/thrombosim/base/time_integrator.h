#pragma once

/**
 * @file
 * The time integrator of the storage terms (MODEL.md section 2: J - phi_s and
 * (J - phi_s) c of each solute), apart from the finite elements: backward Euler, or the
 * variable-step BDF2 (L-stable, second order), which starts with one backward-Euler step and
 * again after the state jumps (a stage that sets solutes). A step from t_n of size dt with
 * omega = dt / dt_{n-1} is
 *
 *     S_{n+1} - (a_n S_n - a_{n-1} S_{n-1}) = dt_eff * (the fluxes and supplies at t_{n+1}),
 *
 *     backward Euler: a_n = 1, a_{n-1} = 0, dt_eff = dt;
 *     BDF2: a_n = (1 + omega)^2 / (1 + 2 omega), a_{n-1} = omega^2 / (1 + 2 omega),
 *           dt_eff = dt (1 + omega) / (1 + 2 omega).
 *
 * Its local error is estimated by Milne's device: the converged solution against the
 * polynomial through the last order + 1 solutions extrapolated to t_{n+1}, scaled by
 * C / (C + C_p), with C the step's error constant (1/2 dt^2 for backward Euler,
 * (1 + omega)^2 dt^3 / (6 omega (1 + 2 omega)) for BDF2) and C_p the extrapolation's
 * ((t - t_n)(t - t_{n-1})... / (order + 1)! at t_{n+1}). The solutions are the caller's
 * (solvers/trajectory.h keeps them); this class holds only the step sizes.
 */

#include <array>

namespace thrombosim
{
  class TimeIntegrator
  {
  public:
    /** The weights of one step (see the file's comment). */
    struct Weights
    {
      double       a_n    = 1.;
      double       a_nm1  = 0.;
      double       dt_eff = 0.;
      unsigned int order  = 1;
    };

    /**
     * The local error estimate of a step: error = factor * (y - sum_i c[i] y_{n-i}) for
     * i < points; points = 0 when the history is too short to estimate it.
     */
    struct Estimator
    {
      unsigned int          points = 0;
      std::array<double, 3> c{};
      double                factor = 0.;
    };

    /** What a checkpoint stores: the steps since the last restart and their sizes. */
    struct State
    {
      unsigned int steps = 0;  // accepted steps since the start or the last restart
      double       dt_1  = 0.; // the last step
      double       dt_2  = 0.; // the one before
    };

    /** @p order: 1 backward Euler, 2 BDF2. */
    explicit TimeIntegrator(const unsigned int order);

    unsigned int
    order() const
    {
      return max_order;
    }

    /** The weights of a step of size @p dt from the present history. */
    Weights
    weights(const double dt) const;

    /**
     * The error estimator of a step of size @p dt, given the number of solutions at the
     * ends of the last steps (the step's start included) that lie on one smooth trajectory:
     * none before the start, a stage that sets solutes, or a must-point where the loads may
     * change (the state there is the one before the change, so it is not counted either).
     */
    Estimator
    estimator(const double dt, const unsigned int trajectory) const;

    /** A step of size @p dt was taken. */
    void
    accepted(const double dt);

    /** The state jumped (not by a step): the next step is backward Euler again. */
    void
    restart()
    {
      st = State();
    }

    State
    state() const
    {
      return st;
    }

    void
    restore(const State &state)
    {
      st = state;
    }

  private:
    unsigned int max_order;
    State        st;
  };
} // namespace thrombosim
