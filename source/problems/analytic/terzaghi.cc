#include <thrombosim/problems/analytic/terzaghi.h>

#include "analytic_internal.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace thrombosim::problems
{
  using analytic_internal::erfc_antiderivative;
  using analytic_internal::image_argument_cutoff;
  using analytic_internal::n_fourier_terms;
  using analytic_internal::pi;
  using analytic_internal::require_positive;
  using analytic_internal::use_fourier;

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
} // namespace thrombosim::problems
