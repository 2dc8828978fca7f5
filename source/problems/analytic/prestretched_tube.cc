#include <thrombosim/problems/analytic/prestretched_tube.h>

#include "analytic_internal.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace thrombosim::problems
{
  using analytic_internal::pi;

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
