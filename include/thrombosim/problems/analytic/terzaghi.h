#pragma once

/**
 * @file
 * Terzaghi consolidation under a step load. Part of problems/analytic.h, which states the setting
 * and the sign conventions.
 */

#include <thrombosim/problems/analytic/common.h>

namespace thrombosim::problems
{
  /**
   * Terzaghi consolidation of the linear biphasic column under a step load: a compressive top
   * traction of magnitude T (t_z = -T) applied at t = 0+. Source: Terzaghi (1925), in the
   * textbook form of e.g. Verruijt, "Theory and Problems of Poroelasticity"; the image series is
   * the method of images of Carslaw & Jaeger, "Conduction of Heat in Solids" (1959). Both were
   * re-derived here and are checked against each other and a finite-difference solve in the
   * tests.
   *
   * With the total stress fixed at -T, p = H_A u_z + T obeys p_t = c p_zz, p(h) = 0,
   * p_z(0) = 0, p(z, 0+) = T (undrained: no fluid has moved yet). With beta_n = (2n+1) pi / 2,
   * tau = c t / h^2 and xi = z / h:
   *
   *   p(z, t) = T sum_{n>=0} (2 (-1)^n / beta_n) cos(beta_n xi) exp(-beta_n^2 tau)
   *   u(z, t) = -(T h / H_A) [xi - sum_{n>=0} (2 (-1)^n / beta_n^2) sin(beta_n xi)
   *                                                  exp(-beta_n^2 tau)]
   *   s(t) = -u(h, t) = (T h / H_A) U(t),  U(t) = 1 - sum_{n>=0} (2 / beta_n^2) exp(-beta_n^2 tau)
   *
   * Short-time form (method of images about the drained top, zeta = 1 - xi, a = 2 sqrt(tau)):
   *
   *   p = T [1 - sum_{m>=0} (-1)^m (erfc((2m + zeta)/a) + erfc((2m + 2 - zeta)/a))]
   *
   * and its integrals, with G(y) = y erfc(y) - exp(-y^2)/sqrt(pi) the antiderivative of erfc;
   * e.g. U(t) = a sum_{m>=0} (-1)^m [G((2m+2)/a) - G(2m/a)] ~ 2 sqrt(tau / pi) as tau -> 0.
   * Each sum is truncated when its terms fall below ~1e-19 relative, far below 1e-12.
   *
   * t = 0 is read as 0+: p(z, 0) = T for z < h and 0 at z = h; u(z, 0) = 0.
   */
  class TerzaghiConsolidation
  {
  public:
    /**
     * @param height h (mm), @param aggregate_modulus H_A = lambda + 2 mu (MPa),
     * @param permeability k (mm^4/(N s)), @param compressive_traction T >= 0 (MPa).
     */
    TerzaghiConsolidation(const double height,
                          const double aggregate_modulus,
                          const double permeability,
                          const double compressive_traction);

    /** c = H_A k (mm^2/s). */
    double
    consolidation_coefficient() const;

    /** tau = c t / h^2. */
    double
    time_factor(const double t) const;

    /** Pore pressure p(z, t) (MPa, positive in compression). */
    double
    pressure(const double               z,
             const double               t,
             const SeriesRepresentation series = SeriesRepresentation::automatic) const;

    /** Axial displacement u(z, t) (mm, negative in compression). */
    double
    displacement(const double               z,
                 const double               t,
                 const SeriesRepresentation series = SeriesRepresentation::automatic) const;

    /** Settlement s(t) = -u(h, t) >= 0 (mm). */
    double
    settlement(const double               t,
               const SeriesRepresentation series = SeriesRepresentation::automatic) const;

    /** s(infinity) = T h / H_A. */
    double
    final_settlement() const;

    /** Degree of consolidation U(t) = s(t) / s(infinity), from 0 at t = 0+ to 1. */
    double
    degree_of_consolidation(
      const double               t,
      const SeriesRepresentation series = SeriesRepresentation::automatic) const;

  private:
    /** The bracket of u(z,t) = -(T h/H_A) [...], i.e. int_0^xi (1 - p/T) dxi'. */
    double
    compacted_fraction(const double xi, const double tau, const SeriesRepresentation series) const;

    double h;
    double H_A;
    double k;
    double T;
  };
} // namespace thrombosim::problems
