#pragma once

/**
 * @file
 * The venous wall: a decoupled (isochoric-volumetric) neo-Hookean solid with an axial
 * prestretch of its reference configuration (MODEL.md sections 6-7; the paper's section 4).
 *
 * Energy per unit reference volume, of the total deformation F_tot = F F^z:
 *
 *   W(F_tot) = W_iso + U(J),
 *   W_iso    = G/2 (J^{-2/3} I1_tot - 3),     I1_tot = tr(F_tot^T F_tot),
 *   U(J)     = K/2 (ln J)^2,                  J = det F_tot = det F,
 *   F^z      = lambda_z N (x) N + lambda_z^{-1/2} (I - N (x) N),   det F^z = 1,
 *
 * N the vessel axis (unit vector; index 1 of the axisymmetric (r, z, theta) embedding, index 2
 * in 3D). Defaults G = 0.1 MPa, K = 1000 MPa (MODEL.md section 6), lambda_z = 1.
 *
 * Everything here is a function of the right Cauchy-Green tensor C = F^T F of the
 * *reference (prestressed)* configuration. Since F^z is symmetric and unimodular,
 * C_tot = F^z C F^z, J_tot = J, and I1_tot = C : B^z with the structural tensor
 * B^z = F^z F^z = lambda_z^2 N (x) N + lambda_z^{-1} (I - N (x) N). Then (no push-forward of
 * fourth-order tensors needed; it is the same as S = F^z S^(C_tot) F^z, CC pushed with F^z,
 * which the tests check):
 *
 *   S_iso  = 2 dW_iso/dC = G J^{-2/3} (B^z - I1_tot/3 C^{-1}),
 *   CC_iso = 4 d2W_iso/dC dC
 *          = 2 G J^{-2/3} [ I1_tot/9 C^{-1}(x)C^{-1} - 1/3 (B^z (x) C^{-1} + C^{-1} (x) B^z)
 *                           + I1_tot/3 I_{C^{-1}} ],
 *   U' = K ln J / J,   U'' = K (1 - ln J) / J^2,
 *   S_vol  = J U' C^{-1},
 *   CC_vol = (J U' + J^2 U'') C^{-1}(x)C^{-1} - 2 J U' I_{C^{-1}},
 *
 * with (I_A)_{ijkl} = (A_ik A_jl + A_il A_jk)/2 (see neo_hookean.h). With lambda_z = 1,
 * B^z = I and these are the decoupled neo-Hookean law of Holzapfel, Nonlinear Solid Mechanics
 * (2000), section 6.5 (eqs. 6.147-6.170 for the split). The stress-free state of the reference
 * configuration is F = (F^z)^{-1}: the prestretch is undone. Cauchy stress:
 * sigma = G J^{-5/3} dev(F B^z F^T) + U'(J) I.
 *
 * The split into W_iso(C) and U(J) is what the three-field wall element (assembly/wall_cell.h)
 * needs; add() is the plain (one-field) law.
 *
 * Pure functions of C, templated on the number type so that Sacado can check the tangent.
 * With the Trilinos of Debian's deal.II 9.4 a Sacado expression times a tensor does not
 * compile, so the tensor algebra is written on components.
 */

#include <deal.II/base/exceptions.h>
#include <deal.II/base/symmetric_tensor.h>
#include <deal.II/base/tensor.h>

#include <thrombosim/materials/decoupled_neo_hookean_parameters.h>
#include <thrombosim/materials/neo_hookean.h>

#include <cmath>

namespace thrombosim::materials
{
  /** The volumetric function U(J) and its first two derivatives at one J. */
  template <typename Number>
  struct VolumetricResponse
  {
    Number U   = Number(0.);
    Number dU  = Number(0.);
    Number d2U = Number(0.);
  };

  /**
   * Decoupled neo-Hookean solid with axial prestretch (the file comment has the equations).
   * Parameters in MPa; C, S, CC as in StressResponse (CC = 2 dS/dC = dS/dE).
   */
  class DecoupledNeoHookean final
  {
  public:
    /**
     * @p axis is the unit vessel axis N of the 3x3 embedding (e_1 in axisymmetry, e_2 in
     * 3D); it is normalised here. G > 0, K > 0, lambda_z > 0 are checked.
     */
    DecoupledNeoHookean(const DecoupledNeoHookeanParameters &parameters,
                        const dealii::Tensor<1, 3>          &axis)
      : prm(parameters)
    {
      AssertThrow(prm.G > 0. && prm.K > 0. && prm.lambda_z > 0.,
                  dealii::ExcMessage("DecoupledNeoHookean: G, K and lambda_z must be > 0"));
      const double n = axis.norm();
      AssertThrow(n > 0., dealii::ExcMessage("DecoupledNeoHookean: the axis must not be 0"));
      const dealii::Tensor<1, 3> N  = axis / n;
      const double               lz = prm.lambda_z;
      for (unsigned int i = 0; i < 3; ++i)
        for (unsigned int j = i; j < 3; ++j)
          {
            const double NN = N[i] * N[j];
            const double d  = (i == j ? 1. : 0.);
            F_z[i][j]       = lz * NN + (d - NN) / std::sqrt(lz);
            B_z[i][j]       = lz * lz * NN + (d - NN) / lz;
          }
    }

    /** The axis given as index @p axis_index (1: axisymmetric (r, z, theta); 2: 3D). */
    static dealii::Tensor<1, 3>
    unit_axis(const unsigned int axis_index)
    {
      dealii::Tensor<1, 3> N;
      N[axis_index] = 1.;
      return N;
    }

    const DecoupledNeoHookeanParameters &
    parameters() const
    {
      return prm;
    }

    /** The prestretch F^z (symmetric, det = 1). */
    const SymmetricTensor<2, 3> &
    prestretch() const
    {
      return F_z;
    }

    /** The structural tensor B^z = F^z F^z, so that I1_tot = C : B^z. */
    const SymmetricTensor<2, 3> &
    structural_tensor() const
    {
      return B_z;
    }

    /** U(J) = K/2 (ln J)^2 with U' and U''. J must be > 0 (the caller checks). */
    template <typename Number>
    VolumetricResponse<Number>
    volumetric(const Number &J) const
    {
      VolumetricResponse<Number> v;
      const Number               lnJ = std::log(J);
      v.U                            = 0.5 * prm.K * lnJ * lnJ;
      v.dU                           = prm.K * lnJ / J;
      v.d2U                          = prm.K * (1. - lnJ) / (J * J);
      return v;
    }

    /** Adds W_iso, S_iso, CC_iso at the reference right Cauchy-Green tensor @p C to @p r. */
    template <typename Number>
    void
    add_isochoric(const SymmetricTensor<2, 3, Number> &C, StressResponse<Number> &r) const
    {
      const Number                        J2    = dealii::determinant(C);
      const SymmetricTensor<2, 3, Number> C_inv = dealii::invert(C);
      const Number                        J_m23 = std::pow(J2, -1. / 3.); // J^{-2/3}
      Number                              I1    = Number(0.);
      for (unsigned int i = 0; i < 3; ++i)
        for (unsigned int j = 0; j < 3; ++j)
          I1 += C[i][j] * B_z[i][j];

      r.W += 0.5 * prm.G * (J_m23 * I1 - 3.);
      const Number g = prm.G * J_m23;
      for (unsigned int i = 0; i < 3; ++i)
        for (unsigned int j = i; j < 3; ++j)
          r.S[i][j] += g * (B_z[i][j] - I1 / 3. * C_inv[i][j]);

      const Number a = 2. * g * I1 / 9.;
      const Number b = -2. * g / 3.;
      const Number c = 2. * g * I1 / 3.;
      for (unsigned int i = 0; i < 3; ++i)
        for (unsigned int j = i; j < 3; ++j)
          for (unsigned int k = 0; k < 3; ++k)
            for (unsigned int l = k; l < 3; ++l)
              r.CC[i][j][k][l] += a * C_inv[i][j] * C_inv[k][l] +
                                  b * (B_z[i][j] * C_inv[k][l] + C_inv[i][j] * B_z[k][l]) +
                                  c * 0.5 * (C_inv[i][k] * C_inv[j][l] + C_inv[i][l] * C_inv[j][k]);
    }

    /** Adds U(J), S_vol, CC_vol at @p C to @p r (J = sqrt(det C)). */
    template <typename Number>
    void
    add_volumetric(const SymmetricTensor<2, 3, Number> &C, StressResponse<Number> &r) const
    {
      const Number                        J     = std::sqrt(dealii::determinant(C));
      const SymmetricTensor<2, 3, Number> C_inv = dealii::invert(C);
      const VolumetricResponse<Number>    v     = volumetric(J);
      r.W += v.U;
      const Number s = J * v.dU;
      const Number a = J * v.dU + J * J * v.d2U;
      for (unsigned int i = 0; i < 3; ++i)
        for (unsigned int j = i; j < 3; ++j)
          {
            r.S[i][j] += s * C_inv[i][j];
            for (unsigned int k = 0; k < 3; ++k)
              for (unsigned int l = k; l < 3; ++l)
                r.CC[i][j][k][l] += a * C_inv[i][j] * C_inv[k][l] -
                                    s * (C_inv[i][k] * C_inv[j][l] + C_inv[i][l] * C_inv[j][k]);
          }
    }

    /** Adds the whole law (isochoric + volumetric) at @p C to @p r. */
    template <typename Number>
    void
    add(const SymmetricTensor<2, 3, Number> &C, StressResponse<Number> &r) const
    {
      add_isochoric(C, r);
      add_volumetric(C, r);
    }

    /** W, S, CC of the whole law at @p C. */
    template <typename Number>
    StressResponse<Number>
    evaluate(const SymmetricTensor<2, 3, Number> &C) const
    {
      StressResponse<Number> r;
      add(C, r);
      return r;
    }

    /** Cauchy stress sigma = J^{-1} F S F^T of the whole law at the deformation @p F. */
    SymmetricTensor<2, 3>
    cauchy_stress(const dealii::Tensor<2, 3> &F) const
    {
      const StressResponse<double> r = evaluate(SymmetricTensor<2, 3>(dealii::transpose(F) * F));
      return SymmetricTensor<2, 3>(
               dealii::symmetrize(F * dealii::Tensor<2, 3>(r.S) * dealii::transpose(F))) /
             dealii::determinant(F);
    }

  private:
    DecoupledNeoHookeanParameters prm;
    SymmetricTensor<2, 3>         F_z;
    SymmetricTensor<2, 3>         B_z;
  };
} // namespace thrombosim::materials
