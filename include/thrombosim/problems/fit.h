#pragma once

/**
 * @file
 * Estimation of the thrombus material (the paper's section 4, paragraph on material
 * parameters): mu, lambda of the ground substance and k1, k2 of fibrin and collagen from
 * uniaxial load-stretch curves of cylindrical samples, all samples at once, by nonlinear least
 * squares with Ceres Solver (trust region, Levenberg-Marquardt or dogleg, bounds).
 *
 * Each sample is an FE run of the same MixtureProblem as every other case (thrombosim::run on
 * a generated parameter text): the axisymmetric half cylinder [0, R] x [0, L/2], symmetry
 * u_z = 0 on z = 0, the grip z = L/2 displaced by (lambda - 1) L/2 (clamped grips: u_r = 0
 * there too), free draining on r = R; the grip's reaction force is the model's curve. The
 * fractions scale the constituents' energies (Fit/Fraction model, doc/fitting.md); collagen
 * is one isotropic generation in its natural state in the reference configuration
 * (Thrombus/Collagen/Initial density). Residuals
 *   r_ij = sqrt(w_i) (F_FE(lambda_ij; p) - F_ij) / max_j |F_ij|,   objective f = 1/2 sum r^2,
 * derivatives by finite differences of FE runs (central by default), standard errors from the
 * Gauss-Newton covariance s^2 (J^T J)^-1 at the optimum with s^2 = 2 f / (m - n).
 */

#include <thrombosim/io/fit_parameters.h>

#include <string>
#include <vector>

namespace thrombosim::fit
{
  /** Values of mu, lambda, k1_f, k2_f, k1_c, k2_c (MaterialParameter order). */
  using Values = std::array<double, n_material_parameters>;

  /** The fixed values, and the start values of the estimated parameters. */
  Values
  start_values(const Settings &settings);

  /** The true values (Value of every parameter): the truth of --synthesise. */
  Values
  true_values(const Settings &settings);

  /** The parameter text of the FE run of @p sample loaded through @p stretches. */
  std::string
  sample_case(const Settings            &settings,
              const Sample              &sample,
              const Values              &values,
              const std::vector<double> &stretches);

  /**
   * The FE model's curve of @p sample at @p stretches (force [N] or nominal stress [MPa], as
   * the sample's data). Throws PhysicsError if the FE run fails.
   */
  std::vector<double>
  simulate(const Settings            &settings,
           const Sample              &sample,
           const Values              &values,
           const std::vector<double> &stretches);

  /** The residuals r_ij of every sample at @p values, one vector per sample. */
  std::vector<std::vector<double>>
  residuals(const Settings &settings, const Values &values);

  /** f = 1/2 sum r_ij^2. */
  double
  objective(const Settings &settings, const Values &values);

  /** One iteration of the optimiser. */
  struct Iteration
  {
    unsigned int  iteration = 0;
    double        objective = 0., gradient_max_norm = 0., step_norm = 0., radius = 0.;
    bool          successful   = false;
    unsigned long fe_runs      = 0; // so far
    double        wall_seconds = 0.;
  };

  struct Result
  {
    Values                           values{};  // estimates (and the fixed values)
    std::vector<unsigned int>        estimated; // indices into Values
    std::vector<double>              sigma;     // standard error per estimated parameter
    std::vector<std::vector<double>> covariance, correlation; // physical units
    /** (J^T J)^-1 in physical units: the covariance per unit residual variance. */
    std::vector<std::vector<double>> unit_covariance;
    bool                             covariance_ok = false;
    std::string                      covariance_message;
    double                           initial_objective = 0., final_objective = 0.;
    double                           residual_variance = 0.; // s^2 = 2 f / (m - n)
    unsigned int                     n_residuals       = 0;
    std::vector<Iteration>           iterations;
    unsigned long                    fe_runs = 0, failed_runs = 0;
    double                           wall_seconds = 0., fe_seconds = 0.;
    std::string                      termination;
    bool                             converged = false;
    /** Per sample: the model at the start and at the estimate, at the data's stretches. */
    std::vector<std::vector<double>> initial_curves, fitted_curves;
    /** Messages of FE runs that failed (their steps were rejected). */
    std::vector<std::string> failures;
    /** One message per estimate that ended at a bound (its standard error is meaningless). */
    std::vector<std::string> at_bound;
  };

  /** The fit. Prints the objective per iteration unless @p quiet. */
  Result
  estimate(const Settings &settings, const bool quiet);

  /**
   * Writes into @p directory: fit_parameters.csv (estimate, standard error, bounds, start),
   * fit_correlation.csv, fit_covariance.csv, fit_iterations.csv (objective per iteration),
   * fit_curves.csv (measured, start and fitted curves per sample), fitted.prm (a ready .prm
   * fragment), fit_summary.txt.
   */
  void
  write_results(const Settings &settings, const Result &result, const std::string &directory);

  /**
   * Synthetic curves of every sample at its Synthetic stretches from the true values, plus
   * Gaussian noise of standard deviation @p noise times the sample's largest |value| (fixed
   * @p seed, std::mt19937).
   */
  std::vector<Curve>
  synthesise(const Settings &settings, const double noise, const unsigned int seed);

  /** Writes the curves as the samples' Data files (stretch, force or nominal_stress). */
  void
  write_curves(const Settings &settings, const std::vector<Curve> &curves);
} // namespace thrombosim::fit
