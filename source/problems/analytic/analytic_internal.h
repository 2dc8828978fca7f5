#pragma once

/**
 * @file
 * Private to source/problems/analytic: the series cut-offs, erfc and its integrals, and the
 * argument check that the analytic references share. Standard C++17 only.
 */

#include <thrombosim/problems/analytic/common.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace thrombosim::problems::analytic_internal
{
  constexpr double pi = 3.14159265358979323846;

  /** Fourier sums are used from this time factor on, image sums below it. */
  constexpr double fourier_threshold = 0.1;

  /** A Fourier term carries exp(-x): x > 45 means below 3e-20 of the leading term. */
  constexpr double fourier_exponent_cutoff = 45.;

  /** An image term carries erfc(y) or its integrals: y > 8 means below 1e-29. */
  constexpr double image_argument_cutoff = 8.;

  inline bool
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
  inline unsigned long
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
  inline double
  erfc_antiderivative(const double y)
  {
    return y * std::erfc(y) - std::exp(-y * y) / std::sqrt(pi);
  }

  /** ierfc(y) = int_y^inf erfc = exp(-y^2)/sqrt(pi) - y erfc(y) = -G(y). */
  inline double
  ierfc(const double y)
  {
    return -erfc_antiderivative(y);
  }

  /** i2erfc(y) = int_y^inf ierfc = ((1 + 2 y^2) erfc(y) - 2 y exp(-y^2)/sqrt(pi)) / 4. */
  inline double
  i2erfc(const double y)
  {
    return 0.25 * ((1. + 2. * y * y) * std::erfc(y) - 2. * y * std::exp(-y * y) / std::sqrt(pi));
  }

  inline void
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
} // namespace thrombosim::problems::analytic_internal
