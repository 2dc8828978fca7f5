#include <thrombosim/problems/analytic/linear_displacement_control.h>

#include "analytic_internal.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace thrombosim::problems
{
  using analytic_internal::i2erfc;
  using analytic_internal::ierfc;
  using analytic_internal::image_argument_cutoff;
  using analytic_internal::n_fourier_terms;
  using analytic_internal::pi;
  using analytic_internal::require_positive;
  using analytic_internal::use_fourier;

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
} // namespace thrombosim::problems
