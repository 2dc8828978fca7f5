#pragma once

/**
 * @file
 * Strain-dependent permeability, the paper's eq. 16 (MODEL.md section 5):
 *
 *   k = p0 I + p1 J^-2 b                 (as printed; "J^-2 b")
 *   k = p0 I + p1 J^-2/3 b               (isochoric alternative)
 *
 * Pulled back, K = J F^-1 k F^-T = p0 J C^-1 + p1 J^m I with m = -1 (printed) or m = 1/3
 * (isochoric). Its directional derivative, needed by the consistent Jacobian, follows from
 * dJ = J tr(L), dC^-1 = -C^-1 dC C^-1 with L = dF F^-1 and dC = 2 sym(F^T dF).
 * The same form serves the solute diffusivities d = d0 I + d1 J^-2 b (eq. 17).
 */

#include <deal.II/base/symmetric_tensor.h>
#include <deal.II/base/tensor.h>

#include <cmath>

namespace thrombosim::materials
{
  using dealii::SymmetricTensor;
  using dealii::Tensor;

  class StrainDependentTensor final
  {
  public:
    StrainDependentTensor(const double c0, const double c1, const bool isochoric)
      : c0(c0)
      , c1(c1)
      , m(isochoric ? 1. / 3. : -1.)
    {}

    /** Referential K at J and C^-1. */
    SymmetricTensor<2, 3>
    referential(const double J, const SymmetricTensor<2, 3> &C_inv) const
    {
      return (c0 * J) * C_inv + (c1 * std::pow(J, m)) * dealii::unit_symmetric_tensor<3>();
    }

    /** Spatial k at J and b. */
    SymmetricTensor<2, 3>
    spatial(const double J, const SymmetricTensor<2, 3> &b) const
    {
      return c0 * dealii::unit_symmetric_tensor<3>() + (c1 * std::pow(J, m - 1.)) * b;
    }

    /**
     * dK[dF] g, given tr(L) = J^-1 dJ, dC and the vectors g and C^-1 g.
     */
    Tensor<1, 3>
    derivative_times(const double                 J,
                     const SymmetricTensor<2, 3> &C_inv,
                     const double                 tr_L,
                     const SymmetricTensor<2, 3> &dC,
                     const Tensor<1, 3>          &g,
                     const Tensor<1, 3>          &C_inv_g) const
    {
      const double a = c0 * J;
      const double b = c1 * std::pow(J, m);
      return (a * tr_L) * C_inv_g - a * (C_inv * (dC * C_inv_g)) + (m * b * tr_L) * g;
    }

    double c0;
    double c1;
    double m;
  };
} // namespace thrombosim::materials
