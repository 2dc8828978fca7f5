#include <thrombosim/problems/analytic.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <tuple>

namespace thrombosim::problems
{
  namespace
  {
    constexpr double pi = 3.14159265358979323846;

    /** Fourier sums are used from this time factor on, image sums below it. */
    constexpr double fourier_threshold = 0.1;

    /** A Fourier term carries exp(-x): x > 45 means below 3e-20 of the leading term. */
    constexpr double fourier_exponent_cutoff = 45.;

    /** An image term carries erfc(y) or its integrals: y > 8 means below 1e-29. */
    constexpr double image_argument_cutoff = 8.;

    bool
    use_fourier(const SeriesRepresentation series, const double tau)
    {
      switch (series)
        {
          case SeriesRepresentation::fourier:
            return true;
          case SeriesRepresentation::short_time:
            return false;
          case SeriesRepresentation::automatic:
          default:
            return tau >= fourier_threshold;
        }
    }

    /** The number of Fourier terms with exponent mode^2 tau below the cutoff, for a mode
     * sequence mode_n = first + n * spacing. */
    unsigned long
    n_fourier_terms(const double tau, const double first, const double spacing)
    {
      const double mode_max = std::sqrt(fourier_exponent_cutoff / tau);
      const double n        = std::ceil((mode_max - first) / spacing) + 1.;
      if (!(n < 1e8))
        throw std::invalid_argument(
          "thrombosim::problems: a Fourier series at time factor " + std::to_string(tau) +
          " needs more than 1e8 terms; use SeriesRepresentation::short_time.");
      return static_cast<unsigned long>(std::max(1., n));
    }

    /** G(y) = y erfc(y) - exp(-y^2)/sqrt(pi), the antiderivative of erfc with G(inf) = 0. */
    double
    erfc_antiderivative(const double y)
    {
      return y * std::erfc(y) - std::exp(-y * y) / std::sqrt(pi);
    }

    /** ierfc(y) = int_y^inf erfc = exp(-y^2)/sqrt(pi) - y erfc(y) = -G(y). */
    double
    ierfc(const double y)
    {
      return -erfc_antiderivative(y);
    }

    /** i2erfc(y) = int_y^inf ierfc = ((1 + 2 y^2) erfc(y) - 2 y exp(-y^2)/sqrt(pi)) / 4. */
    double
    i2erfc(const double y)
    {
      return 0.25 * ((1. + 2. * y * y) * std::erfc(y) - 2. * y * std::exp(-y * y) / std::sqrt(pi));
    }

    void
    require_positive(const double value, const char *name, const char *where)
    {
      if (!(value > 0.) || !std::isfinite(value))
        {
          std::ostringstream message;
          message << "thrombosim::problems::" << where << ": " << name << " = " << value
                  << " is not allowed; it must be a positive finite number.";
          throw std::invalid_argument(message.str());
        }
    }
  } // namespace


  // ------------------------------------------------------------------------------------------
  // PiecewiseLinearHistory

  PiecewiseLinearHistory::PiecewiseLinearHistory(std::vector<std::pair<double, double>> points)
    : data(std::move(points))
  {
    if (data.empty())
      throw std::invalid_argument("thrombosim::problems::PiecewiseLinearHistory: no points.");
    for (std::size_t i = 1; i < data.size(); ++i)
      if (!(data[i].first > data[i - 1].first))
        {
          std::ostringstream message;
          message << "thrombosim::problems::PiecewiseLinearHistory: time " << data[i].first
                  << " of point " << i << " does not exceed the previous time " << data[i - 1].first
                  << "; times must increase strictly.";
          throw std::invalid_argument(message.str());
        }
  }


  PiecewiseLinearHistory
  PiecewiseLinearHistory::constant(const double value)
  {
    return PiecewiseLinearHistory({{0., value}});
  }


  double
  PiecewiseLinearHistory::value(const double t) const
  {
    if (t <= data.front().first)
      return data.front().second;
    if (t >= data.back().first)
      return data.back().second;
    const auto   upper = std::upper_bound(data.begin(),
                                        data.end(),
                                        t,
                                        [](const double s, const std::pair<double, double> &p) {
                                          return s < p.first;
                                        });
    const auto   lower = upper - 1;
    const double w     = (t - lower->first) / (upper->first - lower->first);
    return (1. - w) * lower->second + w * upper->second;
  }


  const std::vector<std::pair<double, double>> &
  PiecewiseLinearHistory::points() const
  {
    return data;
  }


  PiecewiseLinearHistory
  ramp_and_hold(const double eps0, const double height, const double ramp_time)
  {
    require_positive(height, "height", "ramp_and_hold");
    require_positive(ramp_time, "ramp time", "ramp_and_hold");
    return PiecewiseLinearHistory({{0., 0.}, {ramp_time, -eps0 * height}});
  }


  // ------------------------------------------------------------------------------------------
  // TerzaghiConsolidation

  TerzaghiConsolidation::TerzaghiConsolidation(const double height,
                                               const double aggregate_modulus,
                                               const double permeability,
                                               const double compressive_traction)
    : h(height)
    , H_A(aggregate_modulus)
    , k(permeability)
    , T(compressive_traction)
  {
    require_positive(h, "height", "TerzaghiConsolidation");
    require_positive(H_A, "aggregate modulus", "TerzaghiConsolidation");
    require_positive(k, "permeability", "TerzaghiConsolidation");
    if (!(T >= 0.) || !std::isfinite(T))
      throw std::invalid_argument(
        "thrombosim::problems::TerzaghiConsolidation: the compressive traction is a magnitude "
        "and must be >= 0, got " +
        std::to_string(T) + ".");
  }


  double
  TerzaghiConsolidation::consolidation_coefficient() const
  {
    return H_A * k;
  }


  double
  TerzaghiConsolidation::time_factor(const double t) const
  {
    return H_A * k * t / (h * h);
  }


  double
  TerzaghiConsolidation::pressure(const double               z,
                                  const double               t,
                                  const SeriesRepresentation series) const
  {
    const double xi = z / h;
    if (xi >= 1.)
      return 0.;
    if (t <= 0.)
      return T; // 0+: undrained, the fluid carries the whole load
    const double tau = time_factor(t);

    if (use_fourier(series, tau))
      {
        const unsigned long n_terms = n_fourier_terms(tau, 0.5 * pi, pi);
        double              sum     = 0.;
        for (unsigned long n = 0; n < n_terms; ++n)
          {
            const double beta = (n + 0.5) * pi;
            const double sign = (n % 2 == 0) ? 1. : -1.;
            sum += sign * 2. / beta * std::cos(beta * xi) * std::exp(-beta * beta * tau);
          }
        return T * sum;
      }

    // Images about the drained top: 1 - p/T is the response to a unit value at zeta = 0.
    const double zeta = 1. - xi;
    const double a    = 2. * std::sqrt(tau);
    double       q    = 0.;
    for (unsigned int m = 0; (2. * m + zeta) / a < image_argument_cutoff; ++m)
      {
        const double sign = (m % 2 == 0) ? 1. : -1.;
        q += sign * (std::erfc((2. * m + zeta) / a) + std::erfc((2. * m + 2. - zeta) / a));
      }
    return T * (1. - q);
  }


  double
  TerzaghiConsolidation::compacted_fraction(const double               xi,
                                            const double               tau,
                                            const SeriesRepresentation series) const
  {
    if (tau <= 0.)
      return 0.;

    if (use_fourier(series, tau))
      {
        const unsigned long n_terms = n_fourier_terms(tau, 0.5 * pi, pi);
        double              sum     = 0.;
        for (unsigned long n = 0; n < n_terms; ++n)
          {
            const double beta = (n + 0.5) * pi;
            const double sign = (n % 2 == 0) ? 1. : -1.;
            sum += sign * 2. / (beta * beta) * std::sin(beta * xi) * std::exp(-beta * beta * tau);
          }
        return xi - sum;
      }

    // int_{zeta1}^{1} q dzeta with zeta1 = 1 - xi, term by term with the antiderivative G.
    const double zeta1 = 1. - xi;
    const double a     = 2. * std::sqrt(tau);
    double       sum   = 0.;
    for (unsigned int m = 0; (2. * m + zeta1) / a < image_argument_cutoff; ++m)
      {
        const double sign = (m % 2 == 0) ? 1. : -1.;
        sum += sign * (erfc_antiderivative((2. * m + 2. - zeta1) / a) -
                       erfc_antiderivative((2. * m + zeta1) / a));
      }
    return a * sum;
  }


  double
  TerzaghiConsolidation::displacement(const double               z,
                                      const double               t,
                                      const SeriesRepresentation series) const
  {
    const double xi = std::min(std::max(z / h, 0.), 1.);
    return -(T * h / H_A) * compacted_fraction(xi, time_factor(t), series);
  }


  double
  TerzaghiConsolidation::settlement(const double t, const SeriesRepresentation series) const
  {
    return -displacement(h, t, series);
  }


  double
  TerzaghiConsolidation::final_settlement() const
  {
    return T * h / H_A;
  }


  double
  TerzaghiConsolidation::degree_of_consolidation(const double               t,
                                                 const SeriesRepresentation series) const
  {
    return compacted_fraction(1., time_factor(t), series);
  }


  // ------------------------------------------------------------------------------------------
  // LinearDisplacementControl

  LinearDisplacementControl::LinearDisplacementControl(
    const double                  height,
    const double                  aggregate_modulus,
    const double                  permeability,
    const PiecewiseLinearHistory &top_displacement)
    : h(height)
    , H_A(aggregate_modulus)
    , k(permeability)
    , U(top_displacement)
  {
    require_positive(h, "height", "LinearDisplacementControl");
    require_positive(H_A, "aggregate modulus", "LinearDisplacementControl");
    require_positive(k, "permeability", "LinearDisplacementControl");

    const auto &points = U.points();
    if (points.front().first < 0. || points.front().second != 0.)
      throw std::invalid_argument(
        "thrombosim::problems::LinearDisplacementControl: the top displacement must start from "
        "0 at a time >= 0 (a jump would need an infinite stress); its first point is (" +
        std::to_string(points.front().first) + ", " + std::to_string(points.front().second) + ").");

    // Slope changes: from 0 before the first point, to 0 after the last.
    double previous_slope = 0.;
    for (std::size_t i = 0; i < points.size(); ++i)
      {
        const double slope = (i + 1 < points.size()) ? (points[i + 1].second - points[i].second) /
                                                         (points[i + 1].first - points[i].first) :
                                                       0.;
        if (slope != previous_slope)
          slope_changes.emplace_back(points[i].first, slope - previous_slope);
        previous_slope = slope;
      }
  }


  double
  LinearDisplacementControl::consolidation_coefficient() const
  {
    return H_A * k;
  }


  double
  LinearDisplacementControl::top_displacement(const double t) const
  {
    return U.value(t);
  }


  double
  LinearDisplacementControl::unit_ramp_displacement(const double               z,
                                                    const double               t,
                                                    const SeriesRepresentation series) const
  {
    if (t <= 0.)
      return 0.;
    const double c   = H_A * k;
    const double xi  = std::min(std::max(z / h, 0.), 1.);
    const double tau = c * t / (h * h);

    if (use_fourier(series, tau))
      {
        const unsigned long n_terms = n_fourier_terms(tau, pi, pi);
        double              sum     = 0.;
        for (unsigned long n = 1; n <= n_terms; ++n)
          {
            const double alpha = n * pi;
            const double sign  = (n % 2 == 1) ? 1. : -1.;
            sum += sign * 2. * std::sin(alpha * xi) * std::exp(-alpha * alpha * tau) /
                   (alpha * alpha * alpha);
          }
        return (h * h / c) * (tau * xi + (xi * xi * xi - xi) / 6. + sum);
      }

    const double A   = 2. * std::sqrt(tau);
    double       sum = 0.;
    for (unsigned int m = 0; (2. * m + 1. - xi) / A < image_argument_cutoff; ++m)
      sum += i2erfc((2. * m + 1. - xi) / A) - i2erfc((2. * m + 1. + xi) / A);
    return (h * h / c) * 4. * tau * sum;
  }


  double
  LinearDisplacementControl::unit_ramp_strain(const double               z,
                                              const double               t,
                                              const SeriesRepresentation series) const
  {
    if (t <= 0.)
      return 0.;
    const double c   = H_A * k;
    const double xi  = std::min(std::max(z / h, 0.), 1.);
    const double tau = c * t / (h * h);

    if (use_fourier(series, tau))
      {
        const unsigned long n_terms = n_fourier_terms(tau, pi, pi);
        double              sum     = 0.;
        for (unsigned long n = 1; n <= n_terms; ++n)
          {
            const double alpha = n * pi;
            const double sign  = (n % 2 == 1) ? 1. : -1.;
            sum +=
              sign * 2. * std::cos(alpha * xi) * std::exp(-alpha * alpha * tau) / (alpha * alpha);
          }
        return (h / c) * (tau + (3. * xi * xi - 1.) / 6. + sum);
      }

    const double A   = 2. * std::sqrt(tau);
    double       sum = 0.;
    for (unsigned int m = 0; (2. * m + 1. - xi) / A < image_argument_cutoff; ++m)
      sum += ierfc((2. * m + 1. - xi) / A) + ierfc((2. * m + 1. + xi) / A);
    return (h / c) * A * sum;
  }


  double
  LinearDisplacementControl::displacement(const double               z,
                                          const double               t,
                                          const SeriesRepresentation series) const
  {
    double u = 0.;
    for (const auto &[t_j, ds_j] : slope_changes)
      u += ds_j * unit_ramp_displacement(z, t - t_j, series);
    return u;
  }


  double
  LinearDisplacementControl::strain(const double               z,
                                    const double               t,
                                    const SeriesRepresentation series) const
  {
    double e = 0.;
    for (const auto &[t_j, ds_j] : slope_changes)
      e += ds_j * unit_ramp_strain(z, t - t_j, series);
    return e;
  }


  double
  LinearDisplacementControl::pressure(const double               z,
                                      const double               t,
                                      const SeriesRepresentation series) const
  {
    // Subtract per ramp, before summing, so that the growing tau terms cancel exactly.
    double p = 0.;
    for (const auto &[t_j, ds_j] : slope_changes)
      p += ds_j * (unit_ramp_strain(z, t - t_j, series) - unit_ramp_strain(h, t - t_j, series));
    return H_A * p;
  }


  double
  LinearDisplacementControl::reaction_stress(const double               t,
                                             const SeriesRepresentation series) const
  {
    return H_A * strain(h, t, series);
  }


  double
  LinearDisplacementControl::equilibrium_stress() const
  {
    return H_A * U.points().back().second / h;
  }


  // ------------------------------------------------------------------------------------------
  // Permeability

  double
  referential_permeability_zz(const Permeability &permeability,
                              const double        lambda_s,
                              const double        lambda_z)
  {
    require_positive(lambda_s, "lateral stretch", "referential_permeability_zz");
    require_positive(lambda_z, "axial stretch", "referential_permeability_zz");
    const double J         = lambda_s * lambda_s * lambda_z;
    const double isotropic = permeability.p0 * lambda_s * lambda_s / lambda_z; // p0 J C^-1_zz
    switch (permeability.law)
      {
        case PermeabilityLaw::constant:
          if (permeability.p1 != 0.)
            throw std::invalid_argument(
              "thrombosim::problems::referential_permeability_zz: the constant law k = p0 I "
              "takes no p1, got p1 = " +
              std::to_string(permeability.p1) + ".");
          return isotropic;
        case PermeabilityLaw::as_printed:
          return isotropic + permeability.p1 / J;
        case PermeabilityLaw::isochoric:
          return isotropic + permeability.p1 * std::cbrt(J);
      }
    throw std::invalid_argument(
      "thrombosim::problems::referential_permeability_zz: unknown permeability law.");
  }


  double
  steady_permeation_flux(const Permeability &permeability,
                         const double        lambda_s,
                         const double        lambda_z,
                         const double        pressure_drop,
                         const double        H)
  {
    require_positive(H, "referential thickness", "steady_permeation_flux");
    return referential_permeability_zz(permeability, lambda_s, lambda_z) * pressure_drop / H;
  }


  // ------------------------------------------------------------------------------------------
  // Time grid

  std::vector<double>
  make_time_grid(const std::vector<std::pair<double, unsigned int>> &segments, const double grading)
  {
    require_positive(grading, "grading", "make_time_grid");
    std::vector<double> times;
    double              start = 0.;
    for (const auto &[end, n] : segments)
      {
        if (!(end > start) || n == 0)
          {
            std::ostringstream message;
            message << "thrombosim::problems::make_time_grid: segment (" << end << ", " << n
                    << ") must end after " << start << " and have at least one step.";
            throw std::invalid_argument(message.str());
          }
        for (unsigned int i = 1; i <= n; ++i)
          times.push_back(
            i == n ? end : start + (end - start) * std::pow(static_cast<double>(i) / n, grading));
        start = end;
      }
    return times;
  }


  // ------------------------------------------------------------------------------------------
  // FiniteStrainConfinedCompression

  namespace
  {
    /**
     * Thomas algorithm for A x = d with two right-hand sides at once (one elimination).
     * lower[k] multiplies x[k-1] in row k (lower[0] unused), upper[k] x[k+1] (upper[M-1]
     * unused). d1, d2 are overwritten by the solutions; work has size M. @p d2 may be null.
     */
    void
    solve_tridiagonal(const std::vector<double> &lower,
                      const std::vector<double> &diag,
                      const std::vector<double> &upper,
                      std::vector<double>       &d1,
                      std::vector<double>       *d2,
                      std::vector<double>       &work)
    {
      const std::size_t M = diag.size();
      double            m = diag[0];
      work[0]             = upper[0] / m;
      d1[0] /= m;
      if (d2)
        (*d2)[0] /= m;
      for (std::size_t k = 1; k < M; ++k)
        {
          m       = diag[k] - lower[k] * work[k - 1];
          work[k] = (k + 1 < M) ? upper[k] / m : 0.;
          d1[k]   = (d1[k] - lower[k] * d1[k - 1]) / m;
          if (d2)
            (*d2)[k] = ((*d2)[k] - lower[k] * (*d2)[k - 1]) / m;
        }
      for (std::size_t k = M - 1; k-- > 0;)
        {
          d1[k] -= work[k] * d1[k + 1];
          if (d2)
            (*d2)[k] -= work[k] * (*d2)[k + 1];
        }
    }
  } // namespace


  FiniteStrainConfinedCompression::FiniteStrainConfinedCompression(const Parameters &parameters)
    : prm(parameters)
  {
    require_positive(prm.height, "height", "FiniteStrainConfinedCompression");
    require_positive(prm.mu, "mu", "FiniteStrainConfinedCompression");
    if (!(prm.lambda >= 0.))
      throw std::invalid_argument(
        "thrombosim::problems::FiniteStrainConfinedCompression: lambda = " +
        std::to_string(prm.lambda) + " is not allowed; it must be >= 0.");
    if (prm.n_cells < 2)
      throw std::invalid_argument(
        "thrombosim::problems::FiniteStrainConfinedCompression: n_cells = " +
        std::to_string(prm.n_cells) + " is not allowed; at least 2 cells are needed.");
    // Checks the law and its coefficients once.
    const double K = referential_permeability_zz(prm.permeability, 1., 1.);
    require_positive(K, "reference permeability K_zz(1)", "FiniteStrainConfinedCompression");
  }


  double
  FiniteStrainConfinedCompression::effective_stress(const double lam) const
  {
    return (prm.mu * (lam * lam - 1.) + prm.lambda * std::log(lam)) / lam;
  }


  double
  FiniteStrainConfinedCompression::effective_stress_derivative(const double lam) const
  {
    return prm.mu * (1. + 1. / (lam * lam)) + prm.lambda * (1. - std::log(lam)) / (lam * lam);
  }


  std::pair<double, double>
  FiniteStrainConfinedCompression::permeability_zz(const double lam) const
  {
    const double p0 = prm.permeability.p0;
    const double p1 = prm.permeability.p1;
    switch (prm.permeability.law)
      {
        case PermeabilityLaw::constant:
          return {p0 / lam, -p0 / (lam * lam)};
        case PermeabilityLaw::as_printed:
          return {(p0 + p1) / lam, -(p0 + p1) / (lam * lam)};
        case PermeabilityLaw::isochoric:
          {
            const double cbrt_lam = std::cbrt(lam);
            return {p0 / lam + p1 * cbrt_lam, -p0 / (lam * lam) + p1 / (3. * cbrt_lam * cbrt_lam)};
          }
      }
    return {0., 0.};
  }


  FiniteStrainConfinedCompression::Results
  FiniteStrainConfinedCompression::run(const Control                 control,
                                       const PiecewiseLinearHistory &history,
                                       const std::vector<double>    &step_times,
                                       const std::vector<double>    &output_times,
                                       const std::vector<double>    &output_Z) const
  {
    const std::string where = "thrombosim::problems::FiniteStrainConfinedCompression::run: ";
    if (step_times.empty())
      throw std::invalid_argument(where + "no time steps.");
    for (std::size_t i = 0; i < step_times.size(); ++i)
      if (!(step_times[i] > (i == 0 ? 0. : step_times[i - 1])))
        throw std::invalid_argument(where + "step time " + std::to_string(step_times[i]) +
                                    " does not exceed the previous one; step times must "
                                    "increase strictly from t = 0.");
    for (const double t : output_times)
      if (!(t >= 0. && t <= step_times.back()))
        throw std::invalid_argument(where + "output time " + std::to_string(t) +
                                    " is outside [0, " + std::to_string(step_times.back()) + "].");
    for (const double Z : output_Z)
      if (!(Z >= 0. && Z <= prm.height))
        throw std::invalid_argument(where + "output point Z = " + std::to_string(Z) +
                                    " is outside [0, h].");
    const bool displacement_control = (control == Control::displacement);
    if (displacement_control && std::abs(history.value(0.)) > 1e-14 * prm.height)
      throw std::invalid_argument(where + "the top displacement at t = 0 is " +
                                  std::to_string(history.value(0.)) +
                                  "; it must be 0 (no fluid can have moved yet).");

    const unsigned int M  = prm.n_cells;
    const double       h  = prm.height;
    const double       dZ = h / M;

    std::vector<double> lam(M, 1.), lam_old(M), lam_trial(M);
    std::vector<double> Pe(M), dPe(M), K(M), dK(M);
    std::vector<double> lower(M), diag(M), upper(M), R(M), D(M), x2(M), work(M);

    // The total stress: prescribed in load control, the border unknown in displacement
    // control. Before any fluid moves, P = P(0) and p = -P(0).
    double P = displacement_control ? 0. : history.value(0.);

    // Per step: U, P, outflow and p at the output points; t = 0 first.
    const std::size_t   n_Z = output_Z.size();
    std::vector<double> s_U, s_P, s_Q, s_p;
    s_U.reserve(step_times.size() + 1);
    s_P.reserve(step_times.size() + 1);
    s_Q.reserve(step_times.size() + 1);
    s_p.reserve((step_times.size() + 1) * n_Z);

    auto pressure_at = [&](const double Z) {
      const double s = Z / dZ - 0.5;
      if (s <= 0.)
        return Pe[0] - P;
      if (s >= M - 1.)
        return (Pe[M - 1] - P) * (h - Z) / (0.5 * dZ);
      const unsigned int i = static_cast<unsigned int>(s);
      const double       w = s - i;
      return (1. - w) * (Pe[i] - P) + w * (Pe[i + 1] - P);
    };

    double outflow = 0.;
    auto   record  = [&]() {
      double U = 0.;
      for (unsigned int i = 0; i < M; ++i)
        U += (lam[i] - 1.) * dZ;
      s_U.push_back(U);
      s_P.push_back(P);
      s_Q.push_back(outflow);
      for (const double Z : output_Z)
        s_p.push_back(pressure_at(Z));
    };

    // Fills Pe, dPe, K, dK at the stretch lam_in and the residual R (scaled per unit dZ,
    // so that it reads as a stretch change) and, if asked, the Jacobian. Returns the max-norm
    // of the residual, the constraint g = (sum lam dZ - h - U)/h included.
    double border   = 0.; // dR_{M-1}/dP
    auto   evaluate = [&](const std::vector<double> &lam_in,
                        const double               P_in,
                        const double               dt,
                        const double               U_target,
                        const bool                 jacobian,
                        double                    &g) {
      const double r = dt / dZ;
      for (unsigned int i = 0; i < M; ++i)
        {
          Pe[i]                 = effective_stress(lam_in[i]);
          dPe[i]                = effective_stress_derivative(lam_in[i]);
          std::tie(K[i], dK[i]) = permeability_zz(lam_in[i]);
          R[i]                  = lam_in[i] - lam_old[i];
        }
      if (jacobian)
        {
          std::fill(lower.begin(), lower.end(), 0.);
          std::fill(upper.begin(), upper.end(), 0.);
          std::fill(diag.begin(), diag.end(), 1.);
        }
      for (unsigned int i = 0; i + 1 < M; ++i)
        {
          // Interior face between cells i and i+1; P cancels from the pressure difference.
          const double K_f   = 0.5 * (K[i] + K[i + 1]);
          const double dPe_f = Pe[i + 1] - Pe[i];
          const double W     = -K_f * dPe_f / dZ;
          R[i] += r * W;
          R[i + 1] -= r * W;
          if (jacobian)
            {
              const double dW_left  = (-0.5 * dK[i] * dPe_f + K_f * dPe[i]) / dZ;
              const double dW_right = (-0.5 * dK[i + 1] * dPe_f - K_f * dPe[i + 1]) / dZ;
              diag[i] += r * dW_left;
              upper[i] += r * dW_right;
              lower[i + 1] -= r * dW_left;
              diag[i + 1] -= r * dW_right;
            }
        }
      {
        // Top face, p = 0 at half a cell from the last centre.
        const unsigned int i = M - 1;
        const double       p = Pe[i] - P_in;
        const double       W = 2. * K[i] * p / dZ;
        R[i] += r * W;
        if (jacobian)
          {
            diag[i] += r * 2. * (dK[i] * p + K[i] * dPe[i]) / dZ;
            border = -r * 2. * K[i] / dZ;
          }
      }
      double norm = 0.;
      for (unsigned int i = 0; i < M; ++i)
        norm = std::max(norm, std::abs(R[i]));
      g = 0.;
      if (displacement_control)
        {
          double sum = 0.;
          for (unsigned int i = 0; i < M; ++i)
            sum += lam_in[i] - 1.;
          g    = (sum * dZ - U_target) / h;
          norm = std::max(norm, std::abs(g));
        }
      return norm;
    };

    for (unsigned int i = 0; i < M; ++i)
      Pe[i] = effective_stress(lam[i]);
    Results results;
    record();

    double t_old = 0.;
    for (const double t : step_times)
      {
        const double dt       = t - t_old;
        const double U_target = displacement_control ? history.value(t) : 0.;
        if (!displacement_control)
          P = history.value(t);
        lam_old = lam;

        bool         converged = false;
        unsigned int it        = 0;
        double       g         = 0.;
        double       norm      = evaluate(lam, P, dt, U_target, true, g);
        while (it < prm.max_newton_iterations && !converged)
          {
            ++it;
            // Newton direction: A dlam + b dP = -R, (1/M) sum dlam = -g.
            for (unsigned int i = 0; i < M; ++i)
              D[i] = -R[i];
            double dP = 0.;
            if (displacement_control)
              {
                std::fill(x2.begin(), x2.end(), 0.);
                x2[M - 1] = border;
                solve_tridiagonal(lower, diag, upper, D, &x2, work);
                double sum_D = 0., sum_x2 = 0.;
                for (unsigned int i = 0; i < M; ++i)
                  {
                    sum_D += D[i];
                    sum_x2 += x2[i];
                  }
                dP = (sum_D / M + g) / (sum_x2 / M);
                for (unsigned int i = 0; i < M; ++i)
                  D[i] -= dP * x2[i];
              }
            else
              solve_tridiagonal(lower, diag, upper, D, nullptr, work);

            // Damping only to keep every stretch positive: no stretch may lose more than
            // half its value in one iteration. (A residual-decrease line search would mix the
            // scales of the constraint and of the balance equations and stall the first
            // iteration of a displacement step, where only the constraint is violated.)
            double alpha = 1.;
            for (unsigned int i = 0; i < M; ++i)
              if (D[i] < 0.)
                alpha = std::min(alpha, 0.5 * lam[i] / -D[i]);
            for (unsigned int i = 0; i < M; ++i)
              lam_trial[i] = lam[i] + alpha * D[i];
            const double new_norm   = evaluate(lam_trial, P + alpha * dP, dt, U_target, true, g);
            double       max_update = 0.;
            for (unsigned int i = 0; i < M; ++i)
              max_update = std::max(max_update, std::abs(alpha * D[i]));
            lam.swap(lam_trial);
            P += alpha * dP;
            norm      = new_norm;
            converged = (max_update < prm.newton_tolerance || norm < 1e-15);
          }
        if (!converged || !std::isfinite(norm))
          {
            std::ostringstream message;
            message << where << "Newton did not converge at t = " << t << " (dt = " << dt
                    << ") within " << prm.max_newton_iterations << " iterations; residual max-norm "
                    << norm << ".";
            throw std::runtime_error(message.str());
          }
        results.n_newton_iterations += it;
        results.max_newton_iterations_per_step =
          std::max(results.max_newton_iterations_per_step, it);

        // Pe, K are those of the converged state: the implicit top flux of this step.
        outflow += dt * 2. * K[M - 1] * (Pe[M - 1] - P) / dZ;
        record();
        t_old = t;
      }

    // Outputs, interpolated linearly in time between steps.
    results.step_times.reserve(step_times.size() + 1);
    results.step_times.push_back(0.);
    results.step_times.insert(results.step_times.end(), step_times.begin(), step_times.end());
    results.step_top_displacement = s_U;
    results.step_total_stress     = s_P;
    results.final_stretch         = lam;
    for (const double t : output_times)
      {
        const auto upper_it =
          std::lower_bound(results.step_times.begin(), results.step_times.end(), t);
        std::size_t  j1 = std::min<std::size_t>(upper_it - results.step_times.begin(),
                                               results.step_times.size() - 1);
        std::size_t  j0 = (j1 == 0) ? 0 : j1 - 1;
        const double t0 = results.step_times[j0];
        const double t1 = results.step_times[j1];
        const double w  = (j1 == j0) ? 1. : (t - t0) / (t1 - t0);
        auto         mix =
          [&](const std::vector<double> &v, const std::size_t stride, const std::size_t offset) {
            return (1. - w) * v[j0 * stride + offset] + w * v[j1 * stride + offset];
          };
        results.times.push_back(t);
        results.top_displacement.push_back(mix(s_U, 1, 0));
        results.total_stress.push_back(mix(s_P, 1, 0));
        results.outflow.push_back(mix(s_Q, 1, 0));
        std::vector<double> p(n_Z);
        for (std::size_t i = 0; i < n_Z; ++i)
          p[i] = mix(s_p, n_Z, i);
        results.pressure.push_back(std::move(p));
      }
    return results;
  }
  PrestretchedNeoHookeanTube::PrestretchedNeoHookeanTube(const Parameters &parameters)
    : prm(parameters)
    , A0(parameters.A * std::sqrt(parameters.lambda_z))
  {
    if (!(prm.A > 0. && prm.B > prm.A && prm.lambda_z > 0. && prm.G > 0.))
      throw std::invalid_argument("PrestretchedNeoHookeanTube: need 0 < A < B, lambda_z > 0, "
                                  "G > 0");
  }

  double
  PrestretchedNeoHookeanTube::radial_integral(const double a, const double r) const
  {
    // antiderivative of (r^2/R0^2 - R0^2/(lz^2 r^2)) / r with R0^2 = lz r^2 - c
    const double lz = prm.lambda_z;
    const double c  = lz * a * a - A0 * A0;
    const auto   F  = [&](const double x) {
      return std::log(lz * x * x - c) / (2. * lz) - std::log(x) / lz - c / (2. * lz * lz * x * x);
    };
    return prm.G * (F(r) - F(a));
  }

  double
  PrestretchedNeoHookeanTube::deformed_radius(const double R, const double a) const
  {
    return std::sqrt(a * a + R * R - prm.A * prm.A);
  }

  double
  PrestretchedNeoHookeanTube::pressure(const double a) const
  {
    if (!(a > 0.))
      throw std::invalid_argument("PrestretchedNeoHookeanTube::pressure: need a > 0");
    return radial_integral(a, deformed_radius(prm.B, a));
  }

  double
  PrestretchedNeoHookeanTube::inner_radius(const double p_i) const
  {
    // p(a) increases strictly, p(A) = 0: bracket from a = A, then bisect to round-off.
    double lo = prm.A, hi = prm.A;
    if (p_i >= 0.)
      while (pressure(hi) < p_i)
        {
          lo = hi;
          hi *= 2.;
          if (hi > 1e6 * prm.B)
            throw std::invalid_argument("PrestretchedNeoHookeanTube: no radius carries p_i");
        }
    else
      {
        while (pressure(lo) > p_i)
          {
            hi = lo;
            lo *= 0.5;
            if (lo < 1e-12 * prm.A)
              throw std::invalid_argument(
                "PrestretchedNeoHookeanTube: the tube collapses before p_i");
          }
      }
    for (unsigned int it = 0; it < 200 && hi - lo > 1e-16 * hi; ++it)
      {
        const double mid                = 0.5 * (lo + hi);
        (pressure(mid) < p_i ? lo : hi) = mid;
      }
    return 0.5 * (lo + hi);
  }

  double
  PrestretchedNeoHookeanTube::radial_displacement(const double R, const double p_i) const
  {
    return deformed_radius(R, inner_radius(p_i)) - R;
  }

  PrestretchedNeoHookeanTube::Stress
  PrestretchedNeoHookeanTube::cauchy_stress(const double R, const double p_i) const
  {
    const double a   = inner_radius(p_i);
    const double r   = deformed_radius(R, a);
    const double lz  = prm.lambda_z;
    const double R0  = R * std::sqrt(lz);
    const double lt  = r / R0;
    const double lr  = R0 / (lz * r);
    const double srr = -p_i + radial_integral(a, r);
    return {srr, srr + prm.G * (lt * lt - lr * lr), srr + prm.G * (lz * lz - lr * lr)};
  }

  double
  PrestretchedNeoHookeanTube::reduced_axial_force(const double p_i) const
  {
    // pi G int_a^b (2 lz^2 r - r^3/R0^2 - R0^2/(lz^2 r)) dr, R0^2 = lz r^2 - c, in closed form
    const double a  = inner_radius(p_i);
    const double b  = deformed_radius(prm.B, a);
    const double lz = prm.lambda_z;
    const double c  = lz * a * a - A0 * A0;
    const auto   F  = [&](const double x) {
      return lz * lz * x * x - 0.5 * (x * x / lz + c / (lz * lz) * std::log(lz * x * x - c)) -
             x * x / (2. * lz) + c / (lz * lz) * std::log(x);
    };
    return pi * prm.G * (F(b) - F(a));
  }

  double
  PrestretchedNeoHookeanTube::axial_force(const double p_i) const
  {
    const double a = inner_radius(p_i);
    return reduced_axial_force(p_i) + pi * a * a * p_i;
  }
} // namespace thrombosim::problems
