#pragma once

/**
 * @file
 * The prestretched incompressible neo-Hookean tube (the venous wall). Part of problems/analytic.h,
 * which states the setting and the sign conventions.
 */

namespace thrombosim::problems
{
  /**
   * An incompressible neo-Hookean thick-walled tube, W = G/2 (I1 - 3), with a total axial
   * stretch lambda_z held fixed (ends fixed axially: plane strain in the prestretched
   * configuration), under internal pressure p_i with the outer surface free. The reference for
   * the venous wall (issue 11; MODEL.md section 7): the decoupled law of
   * materials/decoupled_neo_hookean.h tends to it as G/K -> 0. Standard C++17 only, like the
   * rest of this file. Units mm, MPa, N.
   *
   * Configurations. Unloaded (stress free): radii A0 < R0 < B0. Prestretched (the FE
   * reference configuration, the one the parameters describe): axial stretch lambda_z,
   * R = R0 / sqrt(lambda_z), radii A < R < B. Deformed: radius r, inner radius a, outer b, the
   * same total axial stretch lambda_z. Incompressibility, r dr = R0 dR0 / lambda_z, gives
   *
   *   r^2 = a^2 + (R0^2 - A0^2) / lambda_z = a^2 + R^2 - A^2,
   *   lambda_theta = r / R0,   lambda_r = R0 / (lambda_z r)     (relative to the unloaded state).
   *
   * Equilibrium d sigma_rr / dr = (sigma_thth - sigma_rr) / r with sigma_rr(a) = -p_i,
   * sigma_rr(b) = 0 and sigma_thth - sigma_rr = G (lambda_theta^2 - lambda_r^2):
   *
   *   p_i = G int_a^b (lambda_theta^2 - lambda_r^2) dr / r
   *       = G [ln(R0^2) / (2 lambda_z) - ln(r) / lambda_z - c / (2 lambda_z^2 r^2)]_a^b,
   *
   * with R0^2 = lambda_z r^2 - c, c = lambda_z a^2 - A0^2 (closed form; the tests check it by
   * Gauss quadrature and by differentiating the strain energy). p_i(a) increases strictly
   * toward the limit pressure G ln(B/A) / lambda_z as a -> infinity (the inflation instability
   * of a neo-Hookean tube; 9.07e-3 MPa for the defaults), and a(p_i) is found by bisection to
   * round-off. Defaults at the venous p_b = 1.333e-3 MPa: a = 0.62821 mm, N = 0.095583 N. sigma_zz
   * = sigma_rr + G (lambda_z^2 - lambda_r^2). The axial force on a cross-section (the reaction at
   * the fixed wall ends of a tube whose pressure acts on the lateral surface only) is
   *
   *   N = 2 pi int_a^b sigma_zz r dr = F_red + pi a^2 p_i,
   *   F_red = pi G int_a^b (2 lambda_z^2 - lambda_r^2 - lambda_theta^2) r dr
   *
   * (the reduced axial force of Humphrey, Cardiovascular Solid Mechanics (2002) section 7.2,
   * using int (sigma_rr + sigma_thth) r dr = [r^2 sigma_rr]_a^b = a^2 p_i). At p_i = 0,
   * F_red = N = pi G (lambda_z^2 - 1/lambda_z) (B^2 - A^2).
   */
  class PrestretchedNeoHookeanTube
  {
  public:
    struct Parameters
    {
      /** Inner radius A of the prestretched configuration (mm). */
      double A = 0.6;
      /** Outer radius B of the prestretched configuration (mm). */
      double B = 0.7;
      /** Total axial stretch lambda_z relative to the unloaded state (-). */
      double lambda_z = 1.7;
      /** Shear modulus G (MPa). */
      double G = 0.1;
    };

    /** Throws std::invalid_argument unless 0 < A < B, lambda_z > 0, G > 0. */
    explicit PrestretchedNeoHookeanTube(const Parameters &parameters);

    /** The internal pressure p_i (MPa) that gives the deformed inner radius @p a (> 0). */
    double
    pressure(const double a) const;

    /**
     * The deformed inner radius a (mm) under the internal pressure @p p_i (MPa), to round-off.
     * Throws std::invalid_argument if no radius 1e-12 A < a < 1e6 B carries it (at and above
     * the limit pressure G ln(B/A) / lambda_z).
     */
    double
    inner_radius(const double p_i) const;

    /** The deformed radius r = sqrt(a^2 + R^2 - A^2) of prestretched radius @p R (mm). */
    double
    deformed_radius(const double R, const double a) const;

    /** The radial displacement u_r(R) = r(R) - R from the prestretched configuration (mm). */
    double
    radial_displacement(const double R, const double p_i) const;

    /** Principal Cauchy stresses of the tube (MPa). */
    struct Stress
    {
      double rr;
      double thth;
      double zz;
    };

    /** Cauchy stress at prestretched radius @p R under the internal pressure @p p_i. */
    Stress
    cauchy_stress(const double R, const double p_i) const;

    /** The axial force N = 2 pi int sigma_zz r dr on a cross-section (N). */
    double
    axial_force(const double p_i) const;

    /** The reduced axial force F_red = N - pi a^2 p_i (N). */
    double
    reduced_axial_force(const double p_i) const;

  private:
    /** G int_a^r (lambda_theta^2 - lambda_r^2) dr / r, i.e. sigma_rr(r) + p_i. */
    double
    radial_integral(const double a, const double r) const;

    Parameters prm;
    /** Unloaded inner radius A0 = A sqrt(lambda_z). */
    double A0;
  };
} // namespace thrombosim::problems
