#pragma once

/**
 * @file
 * Independent reference solutions for one-dimensional confined compression of a biphasic
 * (solid + fluid) column, against which the finite-element tests are checked. Standard C++17
 * only: nothing here uses deal.II or any other part of thrombosim, so that an error in the FE
 * code cannot leak into its own reference.
 *
 * Setting (all classes and functions of this file). A column of height h along z; the bottom
 * z = 0 is fixed (u = 0) and impermeable (zero fluid flux); the top z = h is loaded, either by a
 * prescribed total traction or by a prescribed displacement, and is free draining (p = 0).
 * Lateral displacements are zero (confined compression).
 *
 * Sign conventions (all of this file):
 *  - z, and its referential counterpart Z, point upward, from the bottom to the loaded top.
 *  - The axial displacement u is positive upward: compression gives u(h, t) < 0.
 *    The settlement s = -u(h, t) is positive in compression.
 *  - Stresses are the total axial stress sigma_zz = sigma^e_zz - p (solid effective part minus
 *    pore pressure), positive in tension, negative in compression. A "traction" t_z is the
 *    total axial stress at the top (outward normal +e_z): t_z < 0 pushes the top down. In 1D
 *    confined compression the first Piola (nominal) and Cauchy axial stresses coincide, because
 *    the lateral stretches are 1.
 *  - The pore pressure p is a gauge pressure, positive when the fluid is compressed; p = 0 at
 *    the top.
 *  - Only the Terzaghi class takes a magnitude: its @p compressive_traction T >= 0 corresponds to
 *    a top traction t_z = -T.
 *
 * Linear theory (small strain): aggregate modulus H_A = lambda + 2 mu, permeability k in
 * mm^4/(N s), consolidation coefficient c = H_A k (mm^2/s), time factor tau = c t / h^2.
 * Equilibrium makes the total stress uniform, sigma(t) = H_A u_z - p; fluid mass and Darcy give
 * u_zt = k p_zz (Mow, Kuei, Lai, Armstrong, J. Biomech. Eng. 102 (1980) 73-84).
 *
 * The finite-strain reference solver (FiniteStrainConfinedCompression) discretises the
 * referential form of MODEL.md section 2 with cell-centred finite volumes: a different method
 * from the FE code, so that agreement tests both.
 */

#include <utility>
#include <vector>

namespace thrombosim::problems
{
  /**
   * Which form of a series solution to sum. The Fourier (eigenfunction) series converges fast
   * for large times, the image (error-function) series fast for short times; @p automatic picks
   * the Fourier series for tau >= 0.1 and the image series below. Both are exact; tests compare
   * them where both converge.
   */
  enum class SeriesRepresentation
  {
    automatic,
    fourier,
    short_time
  };


  /**
   * A piecewise-linear function of time through points (t_i, f_i), t_i strictly increasing,
   * held constant before the first and after the last point. Used for prescribed top tractions
   * and top displacements.
   */
  class PiecewiseLinearHistory
  {
  public:
    /** Throws std::invalid_argument if @p points is empty or times do not increase strictly. */
    explicit PiecewiseLinearHistory(std::vector<std::pair<double, double>> points);

    /** The constant function f(t) = @p value. */
    static PiecewiseLinearHistory
    constant(const double value);

    double
    value(const double t) const;

    const std::vector<std::pair<double, double>> &
    points() const;

  private:
    std::vector<std::pair<double, double>> data;
  };


  /**
   * The top displacement of a ramp-and-hold test (Mow et al. 1980; FEBio verification problem
   * bp04): U(t) = -eps0 h t / t0 for 0 <= t <= t0, then U = -eps0 h. @p eps0 > 0 is the
   * compressive strain magnitude.
   */
  PiecewiseLinearHistory
  ramp_and_hold(const double eps0, const double height, const double ramp_time);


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


  /**
   * Permeability laws (MODEL.md section 5, the paper's eq. 16), spatial k and referential
   * K = J F^-1 k F^-T:
   *  - constant:   k = p0 I                  K = p0 J C^-1                   (p1 must be 0)
   *  - as_printed: k = p0 I + p1 J^-2 b      K = p0 J C^-1 + p1 J^-1 I       (eq. 16 as printed)
   *  - isochoric:  k = p0 I + p1 J^-2/3 b    K = p0 J C^-1 + p1 J^(1/3) I    (MODEL.md alternative)
   */
  enum class PermeabilityLaw
  {
    constant,
    as_printed,
    isochoric
  };

  /** A permeability law and its coefficients p0, p1 (mm^4/(N s)). */
  struct Permeability
  {
    PermeabilityLaw law = PermeabilityLaw::constant;
    double          p0  = 1e-3;
    double          p1  = 0.;
  };

  /**
   * K_zz for the homogeneous deformation F = diag(ls, ls, lz), J = ls^2 lz:
   * p0 ls^2/lz + p1/(ls^2 lz) (as printed), p0 ls^2/lz + p1 (ls^2 lz)^(1/3) (isochoric),
   * p0 ls^2/lz (constant). Confined compression is ls = 1: K_zz = p0/lz + p1/lz (as printed;
   * so p0 and p1 are interchangeable there) or p0/lz + p1 lz^(1/3) (isochoric). Throws
   * std::invalid_argument for non-positive stretches or a constant law with p1 != 0.
   */
  double
  referential_permeability_zz(const Permeability &permeability,
                              const double        lambda_s,
                              const double        lambda_z);

  /**
   * Steady permeation through a slab homogeneously stretched by F = diag(ls, ls, lz): with the
   * pressure dropping by @p pressure_drop (p at Z = 0 minus p at Z = H) across the referential
   * thickness @p H, Darcy's law W = -K Grad p gives the referential flux (fluid volume per unit
   * reference area and time, along +Z) W_z = K_zz pressure_drop / H. The spatial flux is
   * w_z = W_z / ls^2 (W = J F^-1 w).
   */
  double
  steady_permeation_flux(const Permeability &permeability,
                         const double        lambda_s,
                         const double        lambda_z,
                         const double        pressure_drop,
                         const double        H);


  /**
   * Times t_1 < t_2 < ... of a time grid (t_0 = 0 implied), made of consecutive segments
   * (end time, number of steps). Within a segment [a, b] the points are
   * a + (b - a) (i/n)^grading, so grading > 1 refines the start of each segment, where a step
   * load or a kink in the history leaves a boundary layer in time.
   */
  std::vector<double>
  make_time_grid(const std::vector<std::pair<double, unsigned int>> &segments,
                 const double                                        grading = 1.);


  /**
   * Independent fine 1D finite-strain reference: confined compression of a biphasic
   * neo-Hookean column (MODEL.md sections 1-3, 5, with no fibres, no solutes, no reactions).
   *
   * Kinematics F = diag(1, 1, lam(Z, t)), J = lam, Z the referential coordinate in [0, h].
   * Solid (eq. 8): S = mu (I - C^-1) + lambda ln J C^-1, so the axial solid first Piola stress
   * (= the effective Cauchy stress) is
   *
   *   P_e(lam) = lam S_zz = (mu (lam^2 - 1) + lambda ln lam) / lam.
   *
   * Total first Piola axial stress P = P_e(lam) - p (J F^-T_zz = 1); Div P = 0 makes P = P(t)
   * uniform. Fluid volume (MODEL.md section 2, no reactions): d lam/dt + dW/dZ = 0 with
   * W = -K_zz(lam) dp/dZ, K_zz = referential_permeability_zz(permeability, 1, lam).
   * Boundaries: W = 0 at Z = 0, p = 0 at Z = h. The initial state is undeformed with no fluid
   * moved: lam = 1, and p = -P(0) (in load control a nonzero traction at t = 0 is a step at 0+).
   *
   * Discretisation: M uniform cells of width dZ; per cell the stretch lam_k and, eliminated by
   * equilibrium, p_k = P_e(lam_k) - P. Interior face fluxes -(K_k + K_k+1)/2 (p_k+1 - p_k)/dZ;
   * the top flux uses the half-cell distance, W = K_{M-1} p_{M-1} / (dZ/2). Implicit Euler:
   *
   *   dZ (lam_k - lam_k^n) + dt (W_{k+1/2} - W_{k-1/2}) = 0.
   *
   * Load control prescribes P(t) = t_z(t): Newton on a tridiagonal system. Displacement
   * control prescribes U(t): P is an extra unknown and sum_k lam_k dZ = h + U(t) an extra
   * equation; the bordered tridiagonal Jacobian is solved by two Thomas sweeps with one
   * factorisation, O(M) per Newton iteration. Second order in space, first order in time.
   *
   * Its small-strain limit is the linear theory with H_A = lambda + 2 mu and k = K_zz(1). At a
   * strain eps = lam - 1 the departure is first order in eps: the stress law gives
   * P_e / (H_A eps) - 1 = -(2 mu + 3 lambda)/(2 H_A) eps + O(eps^2), and K_zz changes by a
   * relative -eps (constant, as_printed) or (p1/3 - p0)/(p0 + p1) eps (isochoric).
   */
  class FiniteStrainConfinedCompression
  {
  public:
    enum class Control
    {
      traction,    ///< the history is the top traction t_z(t) = P(t) (MPa, < 0 compresses)
      displacement ///< the history is the top displacement U(t) (mm, < 0 compresses)
    };

    struct Parameters
    {
      double       height = 1.;  ///< h (mm)
      double       mu     = 0.5; ///< shear modulus (MPa)
      double       lambda = 0.;  ///< Lame's first parameter (MPa)
      Permeability permeability;
      unsigned int n_cells = 400; ///< M
      /** Newton stops when the max-norm of the stretch update is below this. */
      double       newton_tolerance      = 1e-13;
      unsigned int max_newton_iterations = 30;
    };

    /**
     * Outputs at the requested times (linear interpolation in time between the two enclosing
     * steps, exact at step times). Stress and displacement sign conventions as in this file.
     */
    struct Results
    {
      std::vector<double> times;
      std::vector<double> top_displacement; ///< U = sum_k (lam_k - 1) dZ (mm)
      std::vector<double> total_stress;     ///< P = t_z, reaction in displacement control (MPa)
      /** Cumulative fluid volume expelled through the top per unit reference area (mm). */
      std::vector<double>              outflow;
      std::vector<std::vector<double>> pressure; ///< [time][point] p at the requested Z (MPa)

      /** The same at every step, t = 0 included: what a second run can be fed with. */
      std::vector<double> step_times;
      std::vector<double> step_top_displacement;
      std::vector<double> step_total_stress;

      std::vector<double> final_stretch; ///< lam_k at the last step
      unsigned int        n_newton_iterations            = 0;
      unsigned int        max_newton_iterations_per_step = 0;
    };

    /** Throws std::invalid_argument for h <= 0, M < 2, mu <= 0 or a bad permeability. */
    explicit FiniteStrainConfinedCompression(const Parameters &parameters);

    /**
     * March over @p step_times (t_1 < t_2 < ..., all > 0, from t_0 = 0). @p output_times lie in
     * [0, step_times.back()]; @p output_Z in [0, h] (p is linear between cell centres, zero at
     * the top, constant below the first centre where dp/dZ = 0). In displacement control the
     * history must vanish at t = 0. Throws std::runtime_error if Newton fails, naming the time.
     */
    Results
    run(const Control                 control,
        const PiecewiseLinearHistory &history,
        const std::vector<double>    &step_times,
        const std::vector<double>    &output_times,
        const std::vector<double>    &output_Z) const;

    /** P_e(lam) = (mu (lam^2 - 1) + lambda ln lam) / lam (MPa). */
    double
    effective_stress(const double lam) const;

    /** dP_e/dlam = mu (1 + lam^-2) + lambda (1 - ln lam) / lam^2 (MPa). */
    double
    effective_stress_derivative(const double lam) const;

    /** K_zz(lam) and dK_zz/dlam in confined compression (ls = 1). */
    std::pair<double, double>
    permeability_zz(const double lam) const;

  private:
    Parameters prm;
  };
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
