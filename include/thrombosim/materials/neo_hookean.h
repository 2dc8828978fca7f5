#pragma once

/**
 * @file
 * Compressible neo-Hookean ground substance (MODEL.md §3, the paper's eq. 8):
 *
 *   W^g = mu/2 (I1 - 3) - mu ln J + lambda/2 (ln J)^2,
 *   S   = mu (I - C^-1) + lambda ln J C^-1,
 *   CC  = 2 dS/dC = lambda C^-1 (x) C^-1 + 2 (mu - lambda ln J) I_{C^-1},
 *
 * with (I_{C^-1})_{ijkl} = 1/2 (C^-1_ik C^-1_jl + C^-1_il C^-1_jk). The spatial form of CC is
 * J^-1 [lambda I (x) I + 2 (mu - lambda ln J) II]; the paper's eq. 13 prints it without the 2.
 *
 * Pure function of C: templated on the number type so that Sacado can check the tangent.
 */

#include <deal.II/base/symmetric_tensor.h>

#include <cmath>

namespace thrombosim::materials
{
  using dealii::SymmetricTensor;

  /** Energy, second Piola-Kirchhoff stress and material tangent CC = dS/dE at one point. */
  template <typename Number>
  struct StressResponse
  {
    Number                        W = Number(0.);
    SymmetricTensor<2, 3, Number> S;
    SymmetricTensor<4, 3, Number> CC;
  };

  /** (I_A)_{ijkl} = (A_ik A_jl + A_il A_jk)/2 for symmetric A; -dA^-1/dA = I_{A^-1}. */
  template <typename Number>
  SymmetricTensor<4, 3, Number>
  symmetric_product(const SymmetricTensor<2, 3, Number> &A)
  {
    SymmetricTensor<4, 3, Number> R;
    for (unsigned int i = 0; i < 3; ++i)
      for (unsigned int j = i; j < 3; ++j)
        for (unsigned int k = 0; k < 3; ++k)
          for (unsigned int l = k; l < 3; ++l)
            R[i][j][k][l] = 0.5 * (A[i][k] * A[j][l] + A[i][l] * A[j][k]);
    return R;
  }

  /** Compressible neo-Hookean solid, eq. 8. Parameters in MPa. */
  class NeoHookean final
  {
  public:
    NeoHookean(const double mu, const double lambda)
      : mu(mu)
      , lambda(lambda)
    {}

    /** Adds W, S, CC of the ground substance at right Cauchy-Green tensor C to @p r. */
    template <typename Number>
    void
    add(const SymmetricTensor<2, 3, Number> &C, StressResponse<Number> &r) const
    {
      const Number                        J2    = dealii::determinant(C);
      const Number                        lnJ   = 0.5 * std::log(J2);
      const SymmetricTensor<2, 3, Number> C_inv = dealii::invert(C);
      const auto                          I     = dealii::unit_symmetric_tensor<3, Number>();
      r.W += 0.5 * mu * (dealii::trace(C) - 3.) - mu * lnJ + 0.5 * lambda * lnJ * lnJ;
      r.S += Number(mu) * (I - C_inv) + Number(lambda * lnJ) * C_inv;
      r.CC += Number(lambda) * dealii::outer_product(C_inv, C_inv) +
              Number(2. * (mu - lambda * lnJ)) * symmetric_product(C_inv);
    }

    double mu;
    double lambda;
  };
} // namespace thrombosim::materials
