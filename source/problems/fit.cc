/**
 * @file
 * The material fit (problems/fit.h): the FE model of a sample through thrombosim::run, the
 * residuals, the Ceres problem with finite-difference derivatives of FE runs, the covariance
 * at the optimum (the result files: fit_output.cc).
 */

#include <thrombosim/base/exceptions.h>
#include <thrombosim/base/text.h>
#include <thrombosim/io/output_files.h>
#include <thrombosim/problems/fit.h>
#include <thrombosim/thrombosim.h>

#include "fit_internal.h"

#include <ceres/ceres.h>
#include <chrono>
#include <cmath>
#include <exception>
#include <iomanip>
#include <iostream>
#include <map>
#include <random>
#include <sstream>

namespace thrombosim::fit
{
  namespace
  {
    /** Length of a drained load step [s]: consolidation (R^2 / (p1 H) ~ 1 s) is long over. */
    constexpr double drained_step = 1e12;

    using fit_internal::number;

    /** The energy scale of ground substance, fibrin, collagen (Fit/Fraction model). */
    std::array<double, 3>
    energy_scales(const Settings &settings, const Sample &sample)
    {
      if (settings.fraction_model == Settings::FractionModel::energy)
        return {{sample.fraction(0), sample.fraction(1), sample.fraction(2)}};
      const double fibres = sample.fractions[1] + sample.fractions[2];
      if (!(fibres > 0.))
        return {{1., 0., 0.}};
      return {{1., sample.fractions[1] / fibres, sample.fractions[2] / fibres}};
    }

    bool
    at_reference(const double stretch)
    {
      return std::abs(stretch - 1.) < 1e-14;
    }

    /** The times of the load curve's points, one per stretch (reference stretches skipped). */
    std::vector<double>
    load_times(const Settings &settings, const std::vector<double> &stretches)
    {
      std::vector<double> t;
      double              time = 0., previous = 1.;
      for (const double s : stretches)
        {
          if (at_reference(s))
            {
              t.push_back(0.);
              continue;
            }
          time += settings.stretch_rate > 0. ? std::abs(s - previous) / settings.stretch_rate :
                                               drained_step;
          previous = s;
          t.push_back(time);
        }
      return t;
    }
  } // namespace


  Values
  start_values(const Settings &settings)
  {
    Values v;
    for (unsigned int i = 0; i < n_material_parameters; ++i)
      v[i] =
        settings.material[i].estimate ? settings.material[i].start : settings.material[i].value;
    return v;
  }


  Values
  true_values(const Settings &settings)
  {
    Values v;
    for (unsigned int i = 0; i < n_material_parameters; ++i)
      v[i] = settings.material[i].value;
    return v;
  }


  std::string
  sample_case(const Settings            &settings,
              const Sample              &sample,
              const Values              &values,
              const std::vector<double> &stretches)
  {
    const std::array<double, 3> scale = energy_scales(settings, sample);
    const double                R     = 0.5 * sample.diameter;
    const double                H     = 0.5 * sample.length;
    const std::vector<double>   times = load_times(settings, stretches);
    double                      t_end = 0., max_dt = 0., t_prev = 0.;
    std::string                 curve = "0 0";
    for (std::size_t i = 0; i < stretches.size(); ++i)
      if (!at_reference(stretches[i]))
        {
          curve += ", " + number(times[i]) + " " + number((stretches[i] - 1.) * H);
          max_dt = std::max(max_dt, times[i] - t_prev);
          t_prev = t_end = times[i];
        }
    std::ostringstream s;
    s << "# thrombosim fit: sample '" << sample.name << "' (problems/fit.h)\n"
      << "subsection Problem\n  set Geometry = axisymmetric\nend\n"
      << "subsection Mesh\n  set Type = box\n  set Box size = " << number(R) << ", " << number(H)
      << "\n  set Box subdivisions = " << settings.radial_cells << ", " << settings.axial_cells
      << "\nend\n"
      << "subsection Material\n  subsection Ground substance\n    set mu = "
      << number(scale[0] * values[mu]) << "\n    set lambda = " << number(scale[0] * values[lambda])
      << "\n  end\nend\n"
      << "subsection Thrombus\n  set Fibres = true\n  set Active stress = 0\n"
      << "  subsection Fibrin\n    set k1 = " << number(scale[1] * values[k1_f])
      << "\n    set k2 = " << number(values[k2_f]) << "\n    set Reference density = 2\n  end\n"
      << "  subsection Collagen\n    set k1 = " << number(scale[2] * values[k1_c])
      << "\n    set k2 = " << number(values[k2_c]) << "\n    set Reference density = 2\n"
      << "    set Initial density = " << (scale[2] > 0. ? 2 : 0) << "\n  end\nend\n"
      << "subsection Time\n  set End time = " << number(t_end)
      << "\n  set Initial step = " << number(max_dt) << "\n  set Maximum step = " << number(max_dt)
      << "\n  set Minimum step = " << number(1e-6 * max_dt) << "\n  set Growth factor = 1\nend\n"
      << "subsection Load curves\n  set Curves = stretch: " << curve << "\nend\n"
      << "subsection Boundary conditions\n  set Displacement = 2 z 0; 3 z 1 stretch"
      << (settings.clamped ? "; 3 r 0" : "") << "\n  set Fluid pressure = 1 0\nend\n"
      << "subsection Newton\n  set Residual tolerance = 1e-11\n  set Update tolerance = 1e-11\n"
      << "  set Absolute residual = 1e-15\nend\n"
      << "subsection Output\n  set Directory = fit-run\n  set VTU = false\n"
      << "  set Boundary reports = 3\n  set Progress = false\nend\n";
    return s.str();
  }


  std::vector<double>
  simulate(const Settings            &settings,
           const Sample              &sample,
           const Values              &values,
           const std::vector<double> &stretches)
  {
    bool any = false;
    for (const double st : stretches)
      any = any || !at_reference(st);
    std::vector<double> out(stretches.size(), 0.);
    if (!any)
      return out;
    RunOptions o;
    o.input     = sample_case(settings, sample, values, stretches);
    o.is_text   = true;
    o.overrides = settings.overrides;
    o.overrides.push_back("Output/Directory=");
    o.quiet                       = true;
    const RunSummary          run = thrombosim::run(o);
    const std::vector<double> t   = load_times(settings, stretches);
    const double              A0  = M_PI * 0.25 * sample.diameter * sample.diameter;
    const Table              &b   = run.boundaries;
    for (std::size_t i = 0; i < stretches.size(); ++i)
      {
        if (at_reference(stretches[i]))
          continue;
        bool found = false;
        for (std::size_t r = 0; r < b.rows.size() && !found; ++r)
          if (std::abs(b.at(r, "time") - t[i]) <= 1e-9 * t[i])
            {
              out[i] = b.at(r, "b3_Fz") / (sample.nominal_stress ? A0 : 1.);
              found  = true;
            }
        if (!found)
          throw PhysicsError("the FE run of sample '" + sample.name +
                             "' has no converged state at stretch " + number(stretches[i]));
      }
    return out;
  }


  namespace
  {
    /** max_j |F_ij|: the residual scale of a sample. */
    double
    curve_scale(const Sample &sample)
    {
      double m = 0.;
      for (const double v : sample.curve.value)
        m = std::max(m, std::abs(v));
      return m > 0. ? m : 1.;
    }

    std::vector<double>
    sample_residuals(const Sample &sample, const std::vector<double> &model)
    {
      const double        w = std::sqrt(sample.weight) / curve_scale(sample);
      std::vector<double> r(model.size());
      for (std::size_t i = 0; i < model.size(); ++i)
        r[i] = w * (model[i] - sample.curve.value[i]);
      return r;
    }

    using Clock = std::chrono::steady_clock;

    double
    seconds_since(const Clock::time_point t0)
    {
      return std::chrono::duration<double>(Clock::now() - t0).count();
    }

    /**
     * The FE runs of a fit in scaled variables x_j = p_j / s_j (s_j the start value): each
     * run once (cached by sample and x), counted and timed; failures recorded.
     */
    class Evaluator
    {
    public:
      Evaluator(const Settings &settings, const bool quiet)
        : settings(settings)
        , quiet(quiet)
        , estimated(settings.estimated())
        , base(start_values(settings))
      {
        for (const unsigned int i : estimated)
          scale.push_back(settings.material[i].start);
      }

      Values
      values(const std::vector<double> &x) const
      {
        Values v = base;
        for (std::size_t j = 0; j < estimated.size(); ++j)
          v[estimated[j]] = x[j] * scale[j];
        return v;
      }

      /** The model curve of sample @p k at x; throws PhysicsError if the run fails. */
      const std::vector<double> &
      model(const unsigned int k, const std::vector<double> &x)
      {
        const auto key = std::make_pair(k, x);
        const auto it  = cache.find(key);
        if (it != cache.end())
          return it->second;
        const Sample &sample = settings.samples[k];
        const Values  v      = values(x);
        const auto    t0     = Clock::now();
        ++fe_runs;
        try
          {
            std::vector<double> m = simulate(settings, sample, v, sample.curve.stretch);
            fe_seconds += seconds_since(t0);
            return cache.emplace(key, std::move(m)).first->second;
          }
        catch (const PhysicsError &e)
          {
            fe_seconds += seconds_since(t0);
            ++failed_runs;
            std::ostringstream s;
            s << "FE run of sample '" << sample.name << "' failed at";
            for (const unsigned int i : estimated)
              s << " " << parameter_names()[i] << " = " << v[i];
            s << ": " << e.what();
            failures.push_back(s.str());
            if (!quiet)
              std::cout << "thrombosim fit: " << s.str() << "; the step is rejected" << std::endl;
            throw;
          }
      }

      const Settings           &settings;
      const bool                quiet;
      std::vector<unsigned int> estimated;
      Values                    base;
      std::vector<double>       scale;
      unsigned long             fe_runs = 0, failed_runs = 0;
      double                    fe_seconds = 0.;
      std::vector<std::string>  failures;
      std::exception_ptr        error; // an exception that is not a failed run
    private:
      std::map<std::pair<unsigned int, std::vector<double>>, std::vector<double>> cache;
    };

    /** The residuals of one sample for Ceres, with finite-difference derivatives. */
    class SampleCost final : public ceres::CostFunction
    {
    public:
      SampleCost(Evaluator &ev, const unsigned int k)
        : ev(ev)
        , k(k)
      {
        set_num_residuals(ev.settings.samples[k].curve.stretch.size());
        mutable_parameter_block_sizes()->push_back(ev.estimated.size());
      }

      bool
      Evaluate(double const *const *p, double *r, double **jacobians) const override
      {
        const std::size_t   n      = ev.estimated.size();
        const Sample       &sample = ev.settings.samples[k];
        std::vector<double> x(p[0], p[0] + n);
        try
          {
            const std::vector<double> r0 = sample_residuals(sample, ev.model(k, x));
            std::copy(r0.begin(), r0.end(), r);
            if (jacobians == nullptr || jacobians[0] == nullptr)
              return true;
            const std::size_t m = r0.size();
            const double      h = ev.settings.fd_step;
            for (std::size_t j = 0; j < n; ++j)
              {
                // x_j - h, x_j + h (forward: x_j, x_j + h), one-sided where a step would
                // leave the parameter's bounds.
                const FitParameter &fp = ev.settings.material[ev.estimated[j]];
                double              a  = ev.settings.central ? x[j] - h : x[j];
                double              b  = x[j] + h;
                if (a < fp.lower / ev.scale[j])
                  a = x[j];
                if (b > fp.upper / ev.scale[j])
                  b = x[j];
                const auto at = [&](const double xj) {
                  if (xj == x[j])
                    return r0;
                  std::vector<double> xs = x;
                  xs[j]                  = xj;
                  return sample_residuals(sample, ev.model(k, xs));
                };
                const std::vector<double> ra = at(a), rb = at(b);
                for (std::size_t i = 0; i < m; ++i)
                  jacobians[0][i * n + j] = (rb[i] - ra[i]) / (b - a);
              }
            return true;
          }
        catch (const PhysicsError &)
          {
            return false;
          }
        catch (...)
          {
            if (!ev.error)
              ev.error = std::current_exception();
            return false;
          }
      }

    private:
      Evaluator         &ev;
      const unsigned int k;
    };

    class Progress final : public ceres::IterationCallback
    {
    public:
      Progress(Evaluator &ev, std::vector<Iteration> &out, const bool quiet, Clock::time_point t0)
        : ev(ev)
        , out(out)
        , quiet(quiet)
        , t0(t0)
      {}

      ceres::CallbackReturnType
      operator()(const ceres::IterationSummary &s) override
      {
        Iteration it;
        it.iteration         = s.iteration;
        it.objective         = s.cost;
        it.gradient_max_norm = s.gradient_max_norm;
        it.step_norm         = s.step_norm;
        it.radius            = s.trust_region_radius;
        it.successful        = s.step_is_successful;
        it.fe_runs           = ev.fe_runs;
        it.wall_seconds      = seconds_since(t0);
        out.push_back(it);
        if (!quiet)
          {
            std::ostringstream line;
            line << "thrombosim fit: iteration " << std::setw(3) << s.iteration << "  objective "
                 << std::scientific << std::setprecision(6) << s.cost << "  |gradient| "
                 << std::setprecision(2) << s.gradient_max_norm
                 << (s.step_is_successful ? "" : "  (step rejected)") << "  FE runs " << ev.fe_runs
                 << ", " << std::fixed << std::setprecision(1) << it.wall_seconds << " s";
            std::cout << line.str() << std::endl;
          }
        return ceres::SOLVER_CONTINUE;
      }

    private:
      Evaluator              &ev;
      std::vector<Iteration> &out;
      const bool              quiet;
      Clock::time_point       t0;
    };
  } // namespace


  std::vector<std::vector<double>>
  residuals(const Settings &settings, const Values &values)
  {
    std::vector<std::vector<double>> r;
    for (const Sample &s : settings.samples)
      r.push_back(sample_residuals(s, simulate(settings, s, values, s.curve.stretch)));
    return r;
  }


  double
  objective(const Settings &settings, const Values &values)
  {
    double f = 0.;
    for (const auto &r : residuals(settings, values))
      for (const double v : r)
        f += 0.5 * v * v;
    return f;
  }


  Result
  estimate(const Settings &settings, const bool quiet)
  {
    const auto t0 = Clock::now();
    Evaluator  ev(settings, quiet);
    Result     result;
    result.estimated      = ev.estimated;
    const std::size_t   n = ev.estimated.size();
    std::vector<double> x(n, 1.);

    // The start outside Ceres: a bad Fit/Overrides or a start the FE model cannot run
    // is reported as such, not as a failed optimisation.
    for (unsigned int k = 0; k < settings.samples.size(); ++k)
      {
        try
          {
            result.initial_curves.push_back(ev.model(k, x));
          }
        catch (const PhysicsError &e)
          {
            throw PhysicsError("the FE run of sample '" + settings.samples[k].name +
                               "' at the start values failed: " + e.what());
          }
      }

    ceres::Problem problem;
    for (unsigned int k = 0; k < settings.samples.size(); ++k)
      problem.AddResidualBlock(new SampleCost(ev, k), nullptr, x.data());
    for (std::size_t j = 0; j < n; ++j)
      {
        const FitParameter &p = settings.material[ev.estimated[j]];
        problem.SetParameterLowerBound(x.data(), j, p.lower / ev.scale[j]);
        problem.SetParameterUpperBound(x.data(), j, p.upper / ev.scale[j]);
      }
    ceres::Solver::Options options;
    options.trust_region_strategy_type =
      settings.dogleg ? ceres::DOGLEG : ceres::LEVENBERG_MARQUARDT;
    options.linear_solver_type           = ceres::DENSE_QR;
    options.max_num_iterations           = settings.max_iterations;
    options.function_tolerance           = settings.function_tolerance;
    options.parameter_tolerance          = settings.parameter_tolerance;
    options.gradient_tolerance           = settings.gradient_tolerance;
    options.logging_type                 = ceres::SILENT;
    options.minimizer_progress_to_stdout = false;
    Progress progress(ev, result.iterations, quiet, t0);
    options.callbacks.push_back(&progress);
    ceres::Solver::Summary summary;
    ceres::Solve(options, &problem, &summary);
    if (ev.error)
      std::rethrow_exception(ev.error);
    result.termination = summary.message;
    result.converged   = summary.termination_type == ceres::CONVERGENCE;
    if (summary.termination_type == ceres::FAILURE)
      throw PhysicsError("the optimiser failed: " + summary.message);
    result.initial_objective = summary.initial_cost;
    result.final_objective   = summary.final_cost;
    result.values            = ev.values(x);

    std::size_t m = 0;
    for (const Sample &s : settings.samples)
      m += s.curve.stretch.size();
    result.n_residuals       = m;
    result.residual_variance = 2. * summary.final_cost / static_cast<double>(m - n);
    for (unsigned int k = 0; k < settings.samples.size(); ++k)
      result.fitted_curves.push_back(ev.model(k, x));

    // The Gauss-Newton covariance (J^T J)^-1 of the scaled variables, from the Jacobian at the
    // optimum (the evaluations are cached: Ceres computed it at the last accepted point).
    ceres::Covariance::Options copt;
    copt.algorithm_type = ceres::DENSE_SVD;
    ceres::Covariance                                      covariance(copt);
    std::vector<std::pair<const double *, const double *>> blocks{{x.data(), x.data()}};
    std::vector<double>                                    c(n * n, 0.);
    result.covariance_ok = covariance.Compute(blocks, &problem) &&
                           covariance.GetCovarianceBlock(x.data(), x.data(), c.data());
    if (ev.error)
      std::rethrow_exception(ev.error);
    result.covariance.assign(n, std::vector<double>(n, std::nan("")));
    result.correlation     = result.covariance;
    result.unit_covariance = result.covariance;
    result.sigma.assign(n, std::nan(""));
    if (result.covariance_ok)
      {
        for (std::size_t i = 0; i < n; ++i)
          for (std::size_t j = 0; j < n; ++j)
            {
              result.unit_covariance[i][j] = ev.scale[i] * ev.scale[j] * c[i * n + j];
              result.covariance[i][j] = result.residual_variance * result.unit_covariance[i][j];
            }
        for (std::size_t i = 0; i < n; ++i)
          result.sigma[i] = std::sqrt(result.covariance[i][i]);
        for (std::size_t i = 0; i < n; ++i)
          for (std::size_t j = 0; j < n; ++j)
            result.correlation[i][j] =
              result.covariance[i][j] / (result.sigma[i] * result.sigma[j]);
      }
    else
      result.covariance_message =
        "the Jacobian at the estimate is rank deficient (reciprocal condition number below "
        "1e-14): these data do not determine every estimated parameter; fix some (Estimate = "
        "false) or add samples";

    for (std::size_t j = 0; j < n; ++j)
      {
        const FitParameter &p   = settings.material[ev.estimated[j]];
        const double        v   = result.values[ev.estimated[j]];
        const double        tol = 1e-9 * (p.upper - p.lower);
        if (v - p.lower <= tol || p.upper - v <= tol)
          result.at_bound.push_back("Fit/" + p.name + ": the estimate " + number(v, 8) +
                                    " is at its " + (v - p.lower <= tol ? "lower" : "upper") +
                                    " bound " + number(v - p.lower <= tol ? p.lower : p.upper, 8) +
                                    "; its standard error is meaningless: widen the bound or "
                                    "hold the parameter (Estimate = false)");
      }
    result.fe_runs      = ev.fe_runs;
    result.failed_runs  = ev.failed_runs;
    result.failures     = ev.failures;
    result.fe_seconds   = ev.fe_seconds;
    result.wall_seconds = seconds_since(t0);
    return result;
  }


  std::vector<Curve>
  synthesise(const Settings &settings, const double noise, const unsigned int seed)
  {
    std::mt19937                     gen(seed);
    std::normal_distribution<double> normal(0., 1.);
    std::vector<Curve>               out;
    for (const Sample &s : settings.samples)
      {
        Curve c;
        c.stretch    = s.synthetic_stretches;
        c.value      = simulate(settings, s, true_values(settings), c.stretch);
        double scale = 0.;
        for (const double v : c.value)
          scale = std::max(scale, std::abs(v));
        for (double &v : c.value)
          v += noise * scale * normal(gen);
        out.push_back(c);
      }
    return out;
  }
} // namespace thrombosim::fit
