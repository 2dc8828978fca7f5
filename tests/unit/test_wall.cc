// Unit tests of the venous wall law (materials/decoupled_neo_hookean.h, MODEL.md sections
// 6-7): stress and tangent against finite differences and Sacado, equivalence with the
// push-forward definition of the prestretch, the stress-free state, closed forms, objectivity
// and transverse isotropy about the axis.

#include <deal.II/base/symmetric_tensor.h>
#include <deal.II/base/tensor.h>
#include <deal.II/differentiation/ad.h>

#include <thrombosim/materials/decoupled_neo_hookean.h>

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <functional>

using namespace thrombosim::materials;
using dealii::SymmetricTensor;
using dealii::Tensor;
using AD = Sacado::Fad::DFad<double>;

namespace
{
  /** The independent components (k, l), k <= l, in the order of the AD variables. */
  const std::array<std::pair<unsigned int, unsigned int>, 6> voigt{
    {{0, 0}, {1, 1}, {2, 2}, {0, 1}, {0, 2}, {1, 2}}};

  Tensor<2, 3>
  make_F(const std::array<double, 9> &v)
  {
    Tensor<2, 3> F;
    for (unsigned int i = 0; i < 3; ++i)
      for (unsigned int j = 0; j < 3; ++j)
        F[i][j] = v[3 * i + j];
    return F;
  }

  SymmetricTensor<2, 3>
  right_cauchy_green(const Tensor<2, 3> &F)
  {
    return dealii::symmetrize(dealii::transpose(F) * F);
  }

  /** A general deformation (J = 1.04, not isochoric) and one with J < 1. */
  const std::array<Tensor<2, 3>, 2> test_F{
    {make_F({{1.15, 0.1, 0.05, -0.05, 0.95, 0.08, 0.02, -0.1, 1.04}}),
     make_F({{0.9, -0.07, 0.03, 0.12, 0.97, -0.02, 0.05, 0.04, 0.93}})}};

  template <int rank>
  double
  rel_diff(const SymmetricTensor<rank, 3> &a, const SymmetricTensor<rank, 3> &b)
  {
    return (a - b).norm() / b.norm();
  }

  /** 1 for a diagonal component, 1/2 otherwise: d/dC_kl of the symmetric C moves both. */
  double
  gradient_factor(const unsigned int v)
  {
    return voigt[v].first == voigt[v].second ? 1. : 0.5;
  }

  /** S = 2 dW/dC by central differences, step h on each independent component. */
  SymmetricTensor<2, 3>
  fd_stress(const std::function<double(const SymmetricTensor<2, 3> &)> &W,
            const SymmetricTensor<2, 3>                                &C,
            const double                                                h)
  {
    SymmetricTensor<2, 3> S;
    for (unsigned int v = 0; v < 6; ++v)
      {
        const unsigned int    k = voigt[v].first, l = voigt[v].second;
        SymmetricTensor<2, 3> Cp = C, Cm = C;
        Cp[k][l] += h;
        Cm[k][l] -= h;
        // moving C[k][l] moves C[l][k] too: dW = dW/dC_kl (1 + (k != l)) h
        S[k][l] = 2. * gradient_factor(v) * (W(Cp) - W(Cm)) / (2. * h);
      }
    return S;
  }

  /** CC = 2 dS/dC by central differences. */
  SymmetricTensor<4, 3>
  fd_tangent(const std::function<SymmetricTensor<2, 3>(const SymmetricTensor<2, 3> &)> &S,
             const SymmetricTensor<2, 3>                                               &C,
             const double                                                               h)
  {
    SymmetricTensor<4, 3> CC;
    for (unsigned int v = 0; v < 6; ++v)
      {
        const unsigned int    k = voigt[v].first, l = voigt[v].second;
        SymmetricTensor<2, 3> Cp = C, Cm = C;
        Cp[k][l] += h;
        Cm[k][l] -= h;
        const SymmetricTensor<2, 3> dS = (S(Cp) - S(Cm)) / (2. * h);
        for (unsigned int i = 0; i < 3; ++i)
          for (unsigned int j = i; j < 3; ++j)
            CC[i][j][k][l] = 2. * gradient_factor(v) * dS[i][j];
      }
    return CC;
  }

  DecoupledNeoHookean
  wall_law(const double lambda_z, const unsigned int axis_index)
  {
    DecoupledNeoHookeanParameters p;
    p.lambda_z = lambda_z;
    return DecoupledNeoHookean(p, DecoupledNeoHookean::unit_axis(axis_index));
  }

  /** Rotation by angle t about the unit vector n (Rodrigues). */
  Tensor<2, 3>
  rotation(const Tensor<1, 3> &n, const double t)
  {
    Tensor<2, 3> R;
    for (unsigned int i = 0; i < 3; ++i)
      for (unsigned int j = 0; j < 3; ++j)
        R[i][j] = std::cos(t) * (i == j) + (1. - std::cos(t)) * n[i] * n[j];
    R[0][1] -= std::sin(t) * n[2];
    R[1][0] += std::sin(t) * n[2];
    R[0][2] += std::sin(t) * n[1];
    R[2][0] -= std::sin(t) * n[1];
    R[1][2] -= std::sin(t) * n[0];
    R[2][1] += std::sin(t) * n[0];
    return R;
  }

  /** sym(A B A^T) for symmetric B, as a SymmetricTensor. */
  SymmetricTensor<2, 3>
  push(const Tensor<2, 3> &A, const SymmetricTensor<2, 3> &B)
  {
    return dealii::symmetrize(A * Tensor<2, 3>(B) * dealii::transpose(A));
  }
} // namespace

// Requirement: the wall stress is the gradient of the wall energy and the tangent the gradient
// of the stress, for the whole law and for its isochoric part, with and without prestretch, in
// the axisymmetric (axis 1) and 3D (axis 2) embeddings. Central differences with h = 1e-6 on
// C: truncation ~h^2 |W'''| and cancellation ~1e-16 |W| / h; with K/G = 1e4 the volumetric
// part dominates |S| and |CC|, relative errors < 1e-6 leave a margin of ~100.
TEST(WallLaw, StressAndTangentAgainstFiniteDifferences)
{
  for (const double lz : {1., 1.7})
    for (const unsigned int axis : {1u, 2u})
      for (const Tensor<2, 3> &F : test_F)
        {
          const DecoupledNeoHookean   law = wall_law(lz, axis);
          const SymmetricTensor<2, 3> C   = right_cauchy_green(F);
          const auto                  r   = law.evaluate(C);
          const auto W = [&](const SymmetricTensor<2, 3> &X) { return law.evaluate(X).W; };
          const auto S = [&](const SymmetricTensor<2, 3> &X) { return law.evaluate(X).S; };
          EXPECT_LT(rel_diff(r.S, fd_stress(W, C, 1e-6)), 1e-6) << lz << " " << axis;
          EXPECT_LT(rel_diff(r.CC, fd_tangent(S, C, 1e-6)), 1e-6) << lz << " " << axis;

          StressResponse<double> iso;
          law.add_isochoric(C, iso);
          const auto W_iso = [&](const SymmetricTensor<2, 3> &X) {
            StressResponse<double> t;
            law.add_isochoric(X, t);
            return t.W;
          };
          const auto S_iso = [&](const SymmetricTensor<2, 3> &X) {
            StressResponse<double> t;
            law.add_isochoric(X, t);
            return t.S;
          };
          EXPECT_LT(rel_diff(iso.S, fd_stress(W_iso, C, 1e-6)), 1e-7);
          EXPECT_LT(rel_diff(iso.CC, fd_tangent(S_iso, C, 1e-6)), 1e-7);
          // the tangent is major-symmetric (it is a Hessian)
          for (unsigned int a = 0; a < 6; ++a)
            for (unsigned int b = 0; b < 6; ++b)
              EXPECT_NEAR(r.CC.access_raw_entry(6 * a + b),
                          r.CC.access_raw_entry(6 * b + a),
                          1e-12 * r.CC.norm());
        }
}

// Requirement: S and CC equal the Sacado derivatives of the energy and of S (exact methods:
// agreement to round-off, < 1e-12 relative).
TEST(WallLaw, TangentAgainstSacado)
{
  for (const double lz : {1., 1.7})
    for (const Tensor<2, 3> &F : test_F)
      {
        const DecoupledNeoHookean   law = wall_law(lz, 2);
        const SymmetricTensor<2, 3> C   = right_cauchy_green(F);
        const auto                  r   = law.evaluate(C);
        SymmetricTensor<2, 3, AD>   C_ad;
        for (unsigned int v = 0; v < 6; ++v)
          {
            const unsigned int k = voigt[v].first, l = voigt[v].second;
            C_ad[k][l] = AD(6, v, C[k][l]);
          }
        const StressResponse<AD> rad = law.evaluate(C_ad);
        SymmetricTensor<4, 3>    CC_ad;
        SymmetricTensor<2, 3>    S_ad;
        for (unsigned int v = 0; v < 6; ++v)
          {
            const unsigned int k = voigt[v].first, l = voigt[v].second;
            for (unsigned int i = 0; i < 3; ++i)
              for (unsigned int j = i; j < 3; ++j)
                CC_ad[i][j][k][l] = 2. * gradient_factor(v) * rad.S[i][j].dx(v);
            S_ad[k][l] = 2. * gradient_factor(v) * rad.W.dx(v);
          }
        EXPECT_LT(rel_diff(r.S, S_ad), 1e-12);
        EXPECT_LT(rel_diff(r.CC, CC_ad), 1e-12);
        EXPECT_NEAR(r.W, rad.W.val(), 1e-14);
      }
}

// Requirement: the structural-tensor form equals the definition of the prestretch,
// W(C) = W^(C_tot), S = F^z S^(C_tot) F^z, CC_ABCD = F^z_AI F^z_BJ F^z_CK F^z_DL CC^_IJKL, with
// ^ the law without prestretch and C_tot = F^z C F^z (same arithmetic up to round-off: 1e-12).
TEST(WallLaw, PrestretchEqualsPushForward)
{
  for (const unsigned int axis : {1u, 2u})
    for (const Tensor<2, 3> &F : test_F)
      {
        const DecoupledNeoHookean   law   = wall_law(1.7, axis);
        const DecoupledNeoHookean   plain = wall_law(1., axis);
        const SymmetricTensor<2, 3> Fz    = law.prestretch();
        const Tensor<2, 3>          Fzt(Fz);
        EXPECT_NEAR(dealii::determinant(Fz), 1., 1e-14);
        EXPECT_NEAR(Fz[axis][axis], 1.7, 1e-14);
        const SymmetricTensor<2, 3> C     = right_cauchy_green(F);
        const SymmetricTensor<2, 3> C_tot = right_cauchy_green(F * Fzt);
        const auto                  r     = law.evaluate(C);
        const auto                  rhat  = plain.evaluate(C_tot);
        EXPECT_NEAR(r.W, rhat.W, 1e-12 * std::abs(rhat.W));
        EXPECT_LT(rel_diff(r.S, push(Fzt, rhat.S)), 1e-12);
        SymmetricTensor<4, 3> CC_push;
        for (unsigned int A = 0; A < 3; ++A)
          for (unsigned int B = A; B < 3; ++B)
            for (unsigned int Cc = 0; Cc < 3; ++Cc)
              for (unsigned int D = Cc; D < 3; ++D)
                {
                  double s = 0.;
                  for (unsigned int I = 0; I < 3; ++I)
                    for (unsigned int J = 0; J < 3; ++J)
                      for (unsigned int K = 0; K < 3; ++K)
                        for (unsigned int L = 0; L < 3; ++L)
                          s += Fz[A][I] * Fz[B][J] * Fz[Cc][K] * Fz[D][L] * rhat.CC[I][J][K][L];
                  CC_push[A][B][Cc][D] = s;
                }
        EXPECT_LT(rel_diff(r.CC, CC_push), 1e-12);
      }
}

// Requirement: the prestretched reference configuration is stressed, and F = (F^z)^{-1}
// undoes the prestretch: W = 0 and S = 0 there (to round-off, K eps ~ 1e-13 MPa).
TEST(WallLaw, StressFreeAtInversePrestretch)
{
  for (const unsigned int axis : {1u, 2u})
    {
      const DecoupledNeoHookean law = wall_law(1.7, axis);
      const Tensor<2, 3>        F   = dealii::invert(Tensor<2, 3>(law.prestretch()));
      const auto                r   = law.evaluate(right_cauchy_green(F));
      EXPECT_NEAR(r.W, 0., 1e-13);
      EXPECT_LT(r.S.norm(), 1e-11); // round-off of K ln J: K eps ~ 1e-13
      // the reference configuration itself: sigma_zz - sigma_rr = G (lz^2 - 1/lz) at J = 1
      const auto         s0    = law.cauchy_stress(dealii::unit_symmetric_tensor<3>());
      const unsigned int other = axis == 1 ? 0 : 1;
      EXPECT_NEAR(s0[axis][axis] - s0[other][other], 0.1 * (1.7 * 1.7 - 1. / 1.7), 1e-13);
      EXPECT_NEAR(dealii::trace(s0), 0., 1e-12); // J = 1: no pressure
    }
}

// Requirement: Cauchy stress against the closed form of a diagonal (uniaxial-type) stretch
// F = diag, with the total stretches Lambda_i = lambda_i (F^z)_ii:
// sigma_ii = G J^{-5/3} (Lambda_i^2 - sum_k Lambda_k^2 / 3) + K ln J / J (Holzapfel 2000,
// eq. 6.151 with W_iso of the neo-Hookean). Also the incompressible uniaxial limit: with
// lambda_lat = lambda^{-1/2}, sigma_axial - sigma_lateral = G (Lambda^2 - 1/Lambda). Round-off
// only (1e-12 relative).
TEST(WallLaw, DiagonalStretchClosedForm)
{
  for (const double lz : {1., 1.7})
    for (const std::array<double, 3> &l :
         {std::array<double, 3>{{1.1, 0.97, 1.02}}, std::array<double, 3>{{0.9, 1.05, 1.2}}})
      {
        const DecoupledNeoHookean law = wall_law(lz, 1);
        Tensor<2, 3>              F;
        for (unsigned int i = 0; i < 3; ++i)
          F[i][i] = l[i];
        const double J = l[0] * l[1] * l[2];
        // total stretches: the axis (index 1) by lz, the others by lz^{-1/2}
        const std::array<double, 3> L{{l[0] / std::sqrt(lz), l[1] * lz, l[2] / std::sqrt(lz)}};
        const double                I1    = L[0] * L[0] + L[1] * L[1] + L[2] * L[2];
        const auto                  sigma = law.cauchy_stress(F);
        for (unsigned int i = 0; i < 3; ++i)
          {
            const double expected =
              0.1 * std::pow(J, -5. / 3.) * (L[i] * L[i] - I1 / 3.) + 1000. * std::log(J) / J;
            EXPECT_NEAR(sigma[i][i], expected, 1e-12 * std::abs(expected) + 1e-14);
          }
        EXPECT_NEAR(sigma[0][1], 0., 1e-14);
      }
  // incompressible uniaxial stretch along the axis on top of the prestretch
  const DecoupledNeoHookean law = wall_law(1.7, 2);
  for (const double lam : {0.8, 1.0, 1.3})
    {
      Tensor<2, 3> F;
      F[0][0] = F[1][1]  = 1. / std::sqrt(lam);
      F[2][2]            = lam;
      const auto   sigma = law.cauchy_stress(F);
      const double Lam   = 1.7 * lam;
      EXPECT_NEAR(sigma[2][2] - sigma[0][0], 0.1 * (Lam * Lam - 1. / Lam), 1e-12);
      EXPECT_NEAR(sigma[0][0] + sigma[1][1] + sigma[2][2], 0., 1e-10); // J = 1: U' = 0
    }
}

// Requirement: with lambda_z = 1 the law is the plain decoupled neo-Hookean
// S = G J^{-2/3} (I - I1/3 C^{-1}) + K ln J C^{-1}, written out here independently (round-off).
TEST(WallLaw, NoPrestretchIsDecoupledNeoHookean)
{
  for (const Tensor<2, 3> &F : test_F)
    {
      const DecoupledNeoHookean   law   = wall_law(1., 2);
      const SymmetricTensor<2, 3> C     = right_cauchy_green(F);
      const double                J     = dealii::determinant(F);
      const SymmetricTensor<2, 3> C_inv = dealii::invert(C);
      const SymmetricTensor<2, 3> S =
        0.1 * std::pow(J, -2. / 3.) *
          (dealii::unit_symmetric_tensor<3>() - dealii::trace(C) / 3. * C_inv) +
        1000. * std::log(J) * C_inv;
      const double W =
        0.05 * (std::pow(J, -2. / 3.) * dealii::trace(C) - 3.) + 500. * std::log(J) * std::log(J);
      const auto r = law.evaluate(C);
      EXPECT_LT(rel_diff(r.S, S), 1e-13);
      EXPECT_NEAR(r.W, W, 1e-13 * std::abs(W));
      // U, U', U'' by hand
      const auto v = law.volumetric(1.2);
      EXPECT_NEAR(v.U, 500. * std::pow(std::log(1.2), 2), 1e-12);
      EXPECT_NEAR(v.dU, 1000. * std::log(1.2) / 1.2, 1e-12);
      EXPECT_NEAR(v.d2U, 1000. * (1. - std::log(1.2)) / 1.44, 1e-12);
    }
}

// Requirement: the law is objective (sigma(Q F) = Q sigma(F) Q^T for any rotation Q) and, with
// prestretch, transversely isotropic about the axis N: S(R^T C R) = R^T S(C) R for rotations R
// about N, but not for rotations about another axis (round-off 1e-12; the anisotropy is O(G)).
TEST(WallLaw, ObjectivityAndTransverseIsotropy)
{
  const DecoupledNeoHookean law = wall_law(1.7, 2);
  Tensor<1, 3>              n;
  n[0] = 0.48;
  n[1] = -0.6;
  n[2] = 0.64;
  for (const Tensor<2, 3> &F : test_F)
    {
      const Tensor<2, 3>          Q  = rotation(n, 0.7);
      const SymmetricTensor<2, 3> s  = law.cauchy_stress(F);
      const SymmetricTensor<2, 3> sQ = law.cauchy_stress(Q * F);
      EXPECT_LT(rel_diff(sQ, push(Q, s)), 1e-12);

      const SymmetricTensor<2, 3> C  = right_cauchy_green(F);
      const auto                  S  = law.evaluate(C).S;
      const Tensor<2, 3>          Rz = rotation(DecoupledNeoHookean::unit_axis(2), 0.9);
      const auto                  SR = law.evaluate(push(dealii::transpose(Rz), C)).S;
      EXPECT_LT(rel_diff(SR, push(dealii::transpose(Rz), S)), 1e-12);
      const Tensor<2, 3> Rx  = rotation(DecoupledNeoHookean::unit_axis(0), 0.9);
      const auto         SRx = law.evaluate(push(dealii::transpose(Rx), C)).S;
      EXPECT_GT((SRx - push(dealii::transpose(Rx), S)).norm(), 1e-3);
    }
}
