#pragma once

/**
 * @file
 * Strain-dependent transport tensors, the paper's eqs. 16 and 17 (MODEL.md section 5):
 *
 *   k = p0 I + p1 J^-2 b        (as printed; law "J^-2 b")
 *   k = p0 I + p1 J^-2/3 b      (isochoric alternative)
 *
 * and the same form for the solute diffusivities d = d0 I + d1 J^-2 b. Written as
 * c0 I + c1 J^(m-1) b with m = -1 (printed) or 1/3 (isochoric), so that the referential
 * tensor is J F^-1 k F^-T = c0 J C^-1 + c1 J^m I. The one place this law is written: the
 * mixture point applies it (and Sacado differentiates it), the outputs report its zz entry.
 */

#include <cmath>

namespace thrombosim::materials
{
  /** Which form of eqs. 16-17: as printed or isochoric. Chosen once, from the parameters. */
  enum class TransportLaw
  {
    printed,
    isochoric
  };

  class StrainDependentTensor final
  {
  public:
    StrainDependentTensor() = default;

    StrainDependentTensor(const double c0, const double c1, const TransportLaw law)
      : c0(c0)
      , c1(c1)
      , m(law == TransportLaw::isochoric ? 1. / 3. : -1.)
    {}

    /**
     * (c0 I + c1 J^(m-1) b) v, for any number type (plain 3x3 and 3-arrays, so that every
     * Sacado Fad type works).
     */
    template <typename Number, typename Matrix, typename Vec>
    Vec
    apply(const Number &J, const Matrix &b, const Vec &v) const
    {
      using std::pow;
      Vec r;
      for (unsigned int a = 0; a < 3; ++a)
        r[a] = c0 * v[a];
      if (c1 != 0.)
        {
          const Number f = c1 * pow(J, m - 1.);
          for (unsigned int a = 0; a < 3; ++a)
            r[a] += f * (b[a][0] * v[0] + b[a][1] * v[1] + b[a][2] * v[2]);
        }
      return r;
    }

    /** The spatial component zz of the tensor, given J and b_zz. */
    double
    component(const double J, const double b_zz) const
    {
      return c0 + c1 * std::pow(J, m - 1.) * b_zz;
    }

    double c0 = 0.;
    double c1 = 0.;
    double m  = -1.;
  };
} // namespace thrombosim::materials
