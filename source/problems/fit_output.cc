/**
 * @file
 * The files of thrombosim fit (problems/fit.h): the estimates, their covariance and
 * correlation, the iterations, the curves, the .prm fragment and the summary of a fit, and
 * the synthetic curves of --synthesise.
 */

#include <thrombosim/io/output_files.h>
#include <thrombosim/problems/fit.h>

#include "fit_internal.h"

#include <cmath>
#include <iomanip>
#include <sstream>
#include <string>
#include <vector>

namespace thrombosim::fit
{
  using fit_internal::number;

  namespace
  {
    std::string
    csv_number(const double v)
    {
      std::ostringstream s;
      s << std::setprecision(12) << v;
      return s.str();
    }
  } // namespace


  void
  write_results(const Settings &settings, const Result &result, const std::string &directory)
  {
    make_directory(directory, "Fit/Output directory (or -o)");
    const auto        &names = parameter_names();
    const std::size_t  n     = result.estimated.size();
    std::ostringstream p;
    // standard_error_per_rms: sqrt((J^T J)^-1)_jj, the standard error a residual rms of 1
    // (relative to each sample's largest value) would give; times 0.01 for 1 % noise.
    p << "parameter,estimate,standard_error,relative_error,standard_error_per_rms,lower_bound,"
         "upper_bound,start\n";
    for (std::size_t j = 0; j < n; ++j)
      {
        const unsigned int  i  = result.estimated[j];
        const FitParameter &fp = settings.material[i];
        p << names[i] << "," << csv_number(result.values[i]) << "," << csv_number(result.sigma[j])
          << "," << csv_number(result.sigma[j] / std::abs(result.values[i])) << ","
          << csv_number(std::sqrt(result.unit_covariance[j][j])) << "," << csv_number(fp.lower)
          << "," << csv_number(fp.upper) << "," << csv_number(fp.start) << "\n";
      }
    write_atomically(directory + "/fit_parameters.csv", p.str());
    for (const bool corr : {true, false})
      {
        std::ostringstream c;
        c << "parameter";
        for (const unsigned int i : result.estimated)
          c << "," << names[i];
        c << "\n";
        for (std::size_t a = 0; a < n; ++a)
          {
            c << names[result.estimated[a]];
            for (std::size_t b = 0; b < n; ++b)
              c << "," << csv_number(corr ? result.correlation[a][b] : result.covariance[a][b]);
            c << "\n";
          }
        write_atomically(directory + (corr ? "/fit_correlation.csv" : "/fit_covariance.csv"),
                         c.str());
      }
    std::ostringstream it;
    it << "iteration,objective,gradient_max_norm,step_norm,trust_region_radius,successful,"
          "fe_runs,wall_seconds\n";
    for (const Iteration &i : result.iterations)
      it << i.iteration << "," << csv_number(i.objective) << "," << csv_number(i.gradient_max_norm)
         << "," << csv_number(i.step_norm) << "," << csv_number(i.radius) << ","
         << (i.successful ? 1 : 0) << "," << i.fe_runs << "," << csv_number(i.wall_seconds) << "\n";
    write_atomically(directory + "/fit_iterations.csv", it.str());
    std::ostringstream cv;
    cv << "# sample name, unit (N: force, MPa: nominal stress), measured, at start, fitted\n"
       << "sample,unit,stretch,measured,start,fitted\n";
    for (std::size_t k = 0; k < settings.samples.size(); ++k)
      {
        const Sample &s = settings.samples[k];
        for (std::size_t i = 0; i < s.curve.stretch.size(); ++i)
          cv << s.name << "," << (s.nominal_stress ? "MPa" : "N") << ","
             << csv_number(s.curve.stretch[i]) << "," << csv_number(s.curve.value[i]) << ","
             << csv_number(result.initial_curves[k][i]) << ","
             << csv_number(result.fitted_curves[k][i]) << "\n";
      }
    write_atomically(directory + "/fit_curves.csv", cv.str());

    // The .prm fragment: the pure constituents' parameters (the fraction model's reading).
    const auto sigma_of = [&](const unsigned int i) {
      for (std::size_t j = 0; j < n; ++j)
        if (result.estimated[j] == i)
          return "  # estimate, standard error " + csv_number(result.sigma[j]);
      return std::string("  # held");
    };
    std::ostringstream f;
    f << "# Material parameters estimated by thrombosim fit from " << settings.file << "\n"
      << "# (objective " << csv_number(result.final_objective) << ", " << result.n_residuals
      << " points, " << result.fe_runs << " FE runs; fit_parameters.csv has the errors and\n"
      << "# fit_correlation.csv the correlations). Fraction model: "
      << (settings.fraction_model == Settings::FractionModel::energy ? "energy" : "fibres")
      << ". Append to a .prm file.\n"
      << "subsection Material\n  subsection Ground substance\n"
      << "    set mu = " << csv_number(result.values[mu]) << sigma_of(mu) << "\n"
      << "    set lambda = " << csv_number(result.values[lambda]) << sigma_of(lambda) << "\n"
      << "  end\nend\nsubsection Thrombus\n  subsection Fibrin\n"
      << "    set k1 = " << csv_number(result.values[k1_f]) << sigma_of(k1_f) << "\n"
      << "    set k2 = " << csv_number(result.values[k2_f]) << sigma_of(k2_f) << "\n"
      << "  end\n  subsection Collagen\n"
      << "    set k1 = " << csv_number(result.values[k1_c]) << sigma_of(k1_c) << "\n"
      << "    set k2 = " << csv_number(result.values[k2_c]) << sigma_of(k2_c) << "\n"
      << "  end\nend\n";
    write_atomically(directory + "/fitted.prm", f.str());

    std::ostringstream s;
    s << "thrombosim fit " << settings.file << "\n"
      << result.termination << "\n"
      << "objective " << csv_number(result.initial_objective) << " -> "
      << csv_number(result.final_objective) << " in " << result.iterations.size()
      << " iterations; residual variance s^2 = " << csv_number(result.residual_variance) << " ("
      << result.n_residuals << " points, " << n << " parameters)\n"
      << "FE runs " << result.fe_runs << " (" << result.failed_runs << " failed), "
      << csv_number(result.fe_seconds) << " s in FE runs, " << csv_number(result.wall_seconds)
      << " s wall\n";
    for (std::size_t j = 0; j < n; ++j)
      s << names[result.estimated[j]] << " = " << csv_number(result.values[result.estimated[j]])
        << " +- " << csv_number(result.sigma[j]) << "  (with a residual rms of 1 % of each "
        << "sample's largest value: +- "
        << csv_number(0.01 * std::sqrt(result.unit_covariance[j][j])) << ")\n";
    if (!result.covariance_ok)
      s << result.covariance_message << "\n";
    for (const std::string &b : result.at_bound)
      s << b << "\n";
    for (const std::string &e : result.failures)
      s << e << "\n";
    write_atomically(directory + "/fit_summary.txt", s.str());
  }


  void
  write_curves(const Settings &settings, const std::vector<Curve> &curves)
  {
    for (std::size_t k = 0; k < settings.samples.size(); ++k)
      {
        const Sample      &s = settings.samples[k];
        std::ostringstream t;
        t << "# synthetic curve of sample '" << s.name << "' (thrombosim fit --synthesise)\n"
          << "stretch," << (s.nominal_stress ? "nominal_stress" : "force") << "\n";
        for (std::size_t i = 0; i < curves[k].stretch.size(); ++i)
          t << csv_number(curves[k].stretch[i]) << "," << number(curves[k].value[i]) << "\n";
        write_atomically(s.data_file, t.str());
      }
  }
} // namespace thrombosim::fit
