#pragma once

/**
 * @file
 * The fine 1D finite-strain reference solver and its time grids. Part of problems/analytic.h, which
 * states the setting and the sign conventions.
 */

#include <thrombosim/problems/analytic/common.h>
#include <thrombosim/problems/analytic/permeation.h>

#include <utility>
#include <vector>

namespace thrombosim::problems
{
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
} // namespace thrombosim::problems
