#pragma once

/**
 * @file
 * The active platelet stress of the thrombus (the paper's section 4, MODEL.md section 3).
 */

#include <deal.II/base/symmetric_tensor.h>

#include <thrombosim/materials/fibre_family.h>

#include <cmath>

namespace thrombosim::materials
{
  /**
   * Active platelet stress sigma^a = T^a b (the paper's section 4), as a second Piola-Kirchhoff
   * stress: J^-1 F S^a F^T = T^a b gives S^a = J T^a I, and with dJ/dC = J C^-1 / 2,
   * CC^a = 2 dS^a/dC = J T^a I (x) C^-1. Not derived from an energy (W is unchanged) and CC^a
   * lacks the major symmetry.
   */
  template <typename Number>
  void
  add_active_stress(const SymmetricTensor<2, 3, Number> &C,
                    const double                         T_a,
                    StressResponse<Number>              &r)
  {
    if (T_a == 0.)
      return;
    const Number                        J     = std::sqrt(dealii::determinant(C));
    const SymmetricTensor<2, 3, Number> C_inv = dealii::invert(C);
    const auto                          I     = dealii::unit_symmetric_tensor<3>();
    internal::add_scaled(r.S, Number(T_a * J), I);
    internal::add_outer(r.CC, I, SymmetricTensor<2, 3, Number>(Number(T_a * J) * C_inv));
  }
} // namespace thrombosim::materials
