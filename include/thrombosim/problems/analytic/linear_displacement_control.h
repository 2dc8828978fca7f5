#pragma once

/**
 * @file
 * The linear column under a prescribed top displacement (Mow et al. 1980). Part of
 * problems/analytic.h, which states the setting and the sign conventions.
 */

#include <thrombosim/problems/analytic/common.h>

#include <utility>
#include <vector>

namespace thrombosim::problems
{
  /**
   * The linear biphasic column under a prescribed, continuous, piecewise-linear top displacement
   * U(t) with U(t) = 0 for t <= 0 (e.g. ramp_and_hold()).
   *
   * Derivation. Uniform total stress sigma(t) = H_A u_z - p and u_zt = k p_zz give
   * u_zt = c u_zzz; integrating in z, u_t = c u_zz + f(t). At z = 0, u = 0 (so u_t = 0) and
   * impermeability p_z = H_A u_zz = 0, hence f = 0. So u solves the heat equation
   *
   *   u_t = c u_zz,  u(0, t) = 0,  u(h, t) = U(t),  u(z, 0) = 0,
   *
   * and, the top being drained (p(h) = 0), the reaction stress is sigma(t) = H_A u_z(h, t), the
   * pressure p = H_A (u_z(z, t) - u_z(h, t)).
   *
   * Unit ramp U = t (slope 1 mm/s), with xi = z/h, tau = c t / h^2 (the steady part
   * (xi^3 - xi)/6 solves v_zz = xi/(c h) with zero end values):
   *
   *   v(z, t)   = (h^2/c) [tau xi + (xi^3 - xi)/6
   *                        + sum_{n>=1} 2 (-1)^(n+1) sin(n pi xi) exp(-n^2 pi^2 tau) / (n pi)^3]
   *   v_z(z, t) = (h/c)   [tau + (3 xi^2 - 1)/6
   *                        + sum_{n>=1} 2 (-1)^(n+1) cos(n pi xi) exp(-n^2 pi^2 tau) / (n pi)^2]
   *
   * so that the top strain is
   *
   *   v_z(h, t) = (h/c) [tau + 1/3 - (2/pi^2) sum_{n>=1} exp(-n^2 pi^2 tau) / n^2],
   *
   * the ramp reaction stress of Mow et al. (1980). Short-time form: images, odd about z = 0, of
   * the half-space response 4 t i2erfc(x / (2 sqrt(c t))) to a boundary value rising as t
   * (Carslaw & Jaeger 1959; ierfc and i2erfc are erfc integrated once and twice from x to
   * infinity), with A = 2 sqrt(tau):
   *
   *   v   = (h^2/c) 4 tau sum_{m>=0} [i2erfc((2m+1-xi)/A) - i2erfc((2m+1+xi)/A)]
   *   v_z = (h/c) 2 sqrt(tau) sum_{m>=0} [ierfc((2m+1-xi)/A) + ierfc((2m+1+xi)/A)]
   *
   * A general history is the Duhamel sum over its slope changes ds_j at times t_j:
   * u(z, t) = sum_j ds_j v(z, t - t_j). For ramp-and-hold this is
   *
   *   sigma(t) = -H_A eps0 [t/t0 + (h^2/(c t0)) (1/3 - (2/pi^2) S(tau))]          t <= t0
   *   sigma(t) = -H_A eps0 [1 + (h^2/(c t0)) (2/pi^2) (S(tau - tau0) - S(tau))]    t >= t0
   *
   * with S(tau) = sum_{n>=1} exp(-n^2 pi^2 tau)/n^2: the stress peaks at t0 above the
   * equilibrium value -H_A eps0 in magnitude and relaxes to it.
   */
  class LinearDisplacementControl
  {
  public:
    /**
     * @param height h (mm), @param aggregate_modulus H_A (MPa), @param permeability k
     * (mm^4/(N s)), @param top_displacement U(t) (mm, negative in compression). Throws
     * std::invalid_argument if U is not zero at and before its first point or that point is at
     * t < 0.
     */
    LinearDisplacementControl(const double                  height,
                              const double                  aggregate_modulus,
                              const double                  permeability,
                              const PiecewiseLinearHistory &top_displacement);

    /** c = H_A k (mm^2/s). */
    double
    consolidation_coefficient() const;

    /** U(t), the prescribed top displacement (mm). */
    double
    top_displacement(const double t) const;

    /** u(z, t) (mm). */
    double
    displacement(const double               z,
                 const double               t,
                 const SeriesRepresentation series = SeriesRepresentation::automatic) const;

    /** Axial strain u_z(z, t). */
    double
    strain(const double               z,
           const double               t,
           const SeriesRepresentation series = SeriesRepresentation::automatic) const;

    /** Pore pressure p(z, t) = H_A (u_z(z,t) - u_z(h,t)) (MPa, positive in compression). */
    double
    pressure(const double               z,
             const double               t,
             const SeriesRepresentation series = SeriesRepresentation::automatic) const;

    /** Total axial (reaction) stress at the top, sigma(t) = H_A u_z(h, t) (MPa). */
    double
    reaction_stress(const double               t,
                    const SeriesRepresentation series = SeriesRepresentation::automatic) const;

    /** sigma(infinity) = H_A U(infinity) / h (MPa). */
    double
    equilibrium_stress() const;

  private:
    /** v(z, t) and v_z(z, t) of the unit ramp; zero for t <= 0. */
    double
    unit_ramp_displacement(const double z, const double t, const SeriesRepresentation s) const;
    double
    unit_ramp_strain(const double z, const double t, const SeriesRepresentation s) const;

    double                                 h;
    double                                 H_A;
    double                                 k;
    PiecewiseLinearHistory                 U;
    std::vector<std::pair<double, double>> slope_changes; // (t_j, ds_j)
  };
} // namespace thrombosim::problems
