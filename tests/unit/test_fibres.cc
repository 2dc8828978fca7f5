// Unit tests of the fibre families, the active stress and the fibre kinetics at a material
// point (MODEL.md sections 3 and 4): closed forms, tangents (finite differences and Sacado),
// exactness and order of the reaction update, prestretch, and history compression.

#include <deal.II/base/symmetric_tensor.h>
#include <deal.II/base/tensor.h>
#include <deal.II/differentiation/ad.h>

#include <thrombosim/base/exceptions.h>
#include <thrombosim/materials/active_stress.h>
#include <thrombosim/materials/fibre_family.h>
#include <thrombosim/materials/microsphere.h>
#include <thrombosim/materials/neo_hookean.h>
#include <thrombosim/materials/reactive_fibres.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <iostream>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

using namespace thrombosim::materials;
using dealii::SymmetricTensor;
using dealii::Tensor;
using AD = Sacado::Fad::DFad<double>;

namespace
{
  // Table 1 values used throughout.
  const double mu_g = 0.0038, lambda_g = 0.058;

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

  Tensor<2, 3>
  diag(const double a, const double b, const double c)
  {
    return make_F({{a, 0., 0., 0., b, 0., 0., 0., c}});
  }

  SymmetricTensor<2, 3>
  right_cauchy_green(const Tensor<2, 3> &F)
  {
    return dealii::symmetrize(dealii::transpose(F) * F);
  }

  /** Cauchy stress J^-1 F S F^T. */
  Tensor<2, 3>
  cauchy(const Tensor<2, 3> &F, const SymmetricTensor<2, 3> &S)
  {
    return (1. / dealii::determinant(F)) * F * Tensor<2, 3>(S) * dealii::transpose(F);
  }

  Tensor<2, 3>
  rotation(const Tensor<1, 3> &axis, const double angle)
  {
    const Tensor<1, 3> a = axis / axis.norm();
    Tensor<2, 3>       K, Q;
    K[0][1] = -a[2];
    K[0][2] = a[1];
    K[1][0] = a[2];
    K[1][2] = -a[0];
    K[2][0] = -a[1];
    K[2][1] = a[0];
    Q       = dealii::unit_symmetric_tensor<3>();
    return Q + std::sin(angle) * K + (1. - std::cos(angle)) * K * K;
  }

  template <int rank>
  double
  rel_diff(const SymmetricTensor<rank, 3> &A, const SymmetricTensor<rank, 3> &B)
  {
    return (A - B).norm() / B.norm();
  }

  double
  rel_diff(const Tensor<2, 3> &A, const Tensor<2, 3> &B)
  {
    return (A - B).norm() / B.norm();
  }

  template <typename T>
  SymmetricTensor<2, 3, T>
  to_number(const SymmetricTensor<2, 3> &C)
  {
    SymmetricTensor<2, 3, T> R;
    for (unsigned int i = 0; i < 6; ++i)
      R.access_raw_entry(i) = C.access_raw_entry(i);
    return R;
  }

  /** C as 6 AD variables (indices 0..5 of @p n_vars), in the order of voigt. */
  SymmetricTensor<2, 3, AD>
  ad_variables(const SymmetricTensor<2, 3> &C, const int n_vars)
  {
    SymmetricTensor<2, 3, AD> R;
    for (unsigned int v = 0; v < 6; ++v)
      R[voigt[v].first][voigt[v].second] = AD(n_vars, v, C[voigt[v].first][voigt[v].second]);
    return R;
  }

  /**
   * Converts derivatives with respect to the 6 independent entries of symmetric C (perturbing
   * C_kl and C_lk together) into the symmetric gradient: d/dC_kl = d/dv (k = l), d/dv / 2 else.
   */
  double
  gradient_factor(const unsigned int v)
  {
    return (voigt[v].first == voigt[v].second) ? 1. : 0.5;
  }

  /** CC = 2 dS/dC from central differences of S, step h in each independent entry. */
  SymmetricTensor<4, 3>
  fd_tangent(const std::function<SymmetricTensor<2, 3>(const SymmetricTensor<2, 3> &)> &S_of,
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
        const SymmetricTensor<2, 3> dS = (S_of(Cp) - S_of(Cm)) / (2. * h);
        for (unsigned int i = 0; i < 3; ++i)
          for (unsigned int j = i; j < 3; ++j)
            CC[i][j][k][l] = 2. * gradient_factor(v) * dS[i][j];
      }
    return CC;
  }

  /** Symmetric gradient of a scalar function of C by central differences. */
  SymmetricTensor<2, 3>
  fd_gradient(const std::function<double(const SymmetricTensor<2, 3> &)> &f,
              const SymmetricTensor<2, 3>                                &C,
              const double                                                h)
  {
    SymmetricTensor<2, 3> G;
    for (unsigned int v = 0; v < 6; ++v)
      {
        const unsigned int    k = voigt[v].first, l = voigt[v].second;
        SymmetricTensor<2, 3> Cp = C, Cm = C;
        Cp[k][l] += h;
        Cm[k][l] -= h;
        G[k][l] = gradient_factor(v) * (f(Cp) - f(Cm)) / (2. * h);
      }
    return G;
  }

  /** A history with several generations per direction, spread in IV_g and mass. */
  FibreFamilyHistory
  several_generations(const unsigned int n_generations)
  {
    FibreFamilyHistory h;
    for (unsigned int b = 0; b < n_microsphere_directions; ++b)
      for (unsigned int g = 0; g < n_generations; ++g)
        h.deposit(b, 0.1 + 0.05 * ((b + 3 * g) % 7), 0.88 + 0.041 * g + 0.0013 * b, 0.);
    return h;
  }

  /** Smallest |x_g - 1| over all generations at C: FD across the tension-only kink fails. */
  double
  distance_to_kink(const FibreFamily           &family,
                   const FibreFamilyHistory    &h,
                   const SymmetricTensor<2, 3> &C)
  {
    const SphereRule &rule = family.sphere_rule();
    const double      lp2  = std::pow(family.parameters().lambda_p, 2);
    double            d    = 1e300;
    for (unsigned int b = 0; b < rule.size(); ++b)
      for (const Generation &g : h.generations[b])
        d = std::min(d, std::abs(lp2 * internal::contract(C, rule.M[b]) / g.IV - 1.));
    return d;
  }

  /**
   * Ground substance + fibre families (frozen histories) + active stress. The ground
   * substance is left out for Sacado numbers: NeoHookean::add multiplies a Sacado expression
   * by a tensor, which deal.II 9.4 with this Trilinos (Sacado::Fad::Exp) does not compile.
   */
  struct ElasticPoint
  {
    NeoHookean                                              ground{mu_g, lambda_g};
    bool                                                    with_ground = true;
    std::vector<std::pair<FibreFamily, FibreFamilyHistory>> families;
    double                                                  T_a = 0.;

    template <typename Number>
    StressResponse<Number>
    operator()(const SymmetricTensor<2, 3, Number> &C) const
    {
      StressResponse<Number> r;
      if constexpr (std::is_same_v<Number, double>)
        if (with_ground)
          ground.add(C, r);
      for (const auto &f : families)
        f.first.add(C, f.second, r);
      add_active_stress(C, T_a, r);
      return r;
    }
  };

  FibreFamilyParameters
  quadratic_fibre(const double k1, const double lambda_p, const bool tension_only)
  {
    FibreFamilyParameters p;
    p.k1           = k1;
    p.k2           = 0.;
    p.lambda_p     = lambda_p;
    p.rho0         = 2.;
    p.tension_only = tension_only;
    return p;
  }
} // namespace



// ------------------------------------------------------------------------------------------
// (b) Stresses against closed forms
// ------------------------------------------------------------------------------------------

// Requirement: exprel(s) = (e^s - 1)/s is accurate to round-off on both sides of its series
// switch and at tiny s (it carries the k2 -> 0 limit); 4e-16 relative is 2 ulp.
TEST(FibreFamily, ExprelAccurate)
{
  for (const double s : {0.,
                         1e-300,
                         1e-20,
                         -1e-12,
                         1e-8,
                         1e-3,
                         -0.2,
                         0.4999,
                         0.5,
                         0.5001,
                         -0.4999,
                         -0.5001,
                         1.,
                         -3.,
                         7.})
    {
      const double exact = (s == 0.) ? 1. : std::expm1(s) / s;
      EXPECT_NEAR(internal::exprel(s), exact, 4e-16 * exact) << "s = " << s;
    }
}



// Requirement: ground (neo-Hookean) + one quadratic fibre generation (k2 = 0, no tension
// cut-off, so the fibre integrand is a degree-4 polynomial the rule integrates exactly) give
// W, S and CC equal to their closed forms in uniaxial, equibiaxial, strip biaxial (the
// sensitivity study's 1.25 : 1 with a contracted z) and simple-shear deformation: S^f = (m/rho0) k1
// a [a (tr C I + 2 C)/15 - I/3], a = lambda_p^2/IV_g; 1e-13 relative covers the round-off of the
// 45-direction sums.
TEST(FibreFamily, ClosedFormsUniaxialEquibiaxialStripShear)
{
  const double       m = 1.3, IV_g = 1.05, lambda_p = 1.02, k1 = 0.5;
  const double       a = lambda_p * lambda_p / IV_g;
  const FibreFamily  fibre(quadratic_fibre(k1, lambda_p, false));
  FibreFamilyHistory h;
  h.initialize_isotropic(m, IV_g);
  const NeoHookean ground(mu_g, lambda_g);
  const auto       I  = dealii::unit_symmetric_tensor<3>();
  const auto       II = dealii::identity_tensor<3>();

  const double                                               gamma = 0.3;
  const std::array<std::pair<const char *, Tensor<2, 3>>, 4> cases{
    {{"uniaxial", diag(1.2, 0.93, 0.93)},
     {"equibiaxial", diag(1.1, 1.1, 0.85)},
     {"strip biaxial", diag(1.25, 1., 0.82)},
     {"simple shear", make_F({{1., gamma, 0., 0., 1., 0., 0., 0., 1.}})}}};

  for (const auto &c : cases)
    {
      const SymmetricTensor<2, 3> C = right_cauchy_green(c.second);
      StressResponse<double>      r;
      ground.add(C, r);
      fibre.add(C, h, r);

      // Ground closed forms, written out component by component.
      SymmetricTensor<2, 3> S_g, C_inv;
      double                J = 1.;
      if (std::string(c.first) == "simple shear")
        {
          C_inv[0][0] = 1. + gamma * gamma;
          C_inv[0][1] = -gamma;
          C_inv[1][1] = 1.;
          C_inv[2][2] = 1.;
        }
      else
        for (unsigned int i = 0; i < 3; ++i)
          {
            J *= c.second[i][i];
            C_inv[i][i] = 1. / std::pow(c.second[i][i], 2);
          }
      const double lnJ = std::log(J);
      S_g              = mu_g * (I - C_inv) + lambda_g * lnJ * C_inv;
      const double W_g =
        0.5 * mu_g * (dealii::trace(C) - 3.) - mu_g * lnJ + 0.5 * lambda_g * lnJ * lnJ;
      const SymmetricTensor<4, 3> CC_g = lambda_g * dealii::outer_product(C_inv, C_inv) +
                                         2. * (mu_g - lambda_g * lnJ) * symmetric_product(C_inv);
      if (std::string(c.first) == "simple shear")
        {
          // sigma = mu (b - I): sigma_12 = mu gamma, sigma_11 = mu gamma^2, sigma_22 = 0.
          EXPECT_NEAR(S_g[0][1], mu_g * gamma, 1e-17);
          EXPECT_NEAR(S_g[0][0], -mu_g * gamma * gamma, 1e-17);
        }

      // Fibre closed forms: <IV> = tr C/3, <IV^2> = ((tr C)^2 + 2 C:C)/15.
      const double                trC       = dealii::trace(C);
      const double                S_f_scale = m / 2. * k1 * a;
      const SymmetricTensor<2, 3> S_f       = S_f_scale * (a * (trC * I + 2. * C) / 15. - I / 3.);
      const double                W_f =
        m / 2. * 0.25 * k1 * (a * a * (trC * trC + 2. * (C * C)) / 15. - 2. * a * trC / 3. + 1.);
      const SymmetricTensor<4, 3> CC_f =
        m / 2. * 2. * k1 * a * a * (dealii::outer_product(I, I) + 2. * II) / 15.;

      EXPECT_NEAR(r.W, W_g + W_f, 1e-13 * (W_g + W_f)) << c.first;
      EXPECT_LT(rel_diff(r.S, S_g + S_f), 1e-13) << c.first;
      EXPECT_LT(rel_diff(r.CC, CC_g + CC_f), 1e-13) << c.first;
    }
}



// Requirement: with tension only, in-plane equibiaxial stretch (F = diag(l, l, 1), l > 1)
// stretches every direction (IV >= 1), so the tension-only stress equals the quadratic closed
// form; and under isotropic stretch every direction has the same x, giving the exact closed
// form S = (m/rho0) 2 Wbar'(x) a I/3, CC = (m/rho0) 4 Wbar''(x) a^2 (I(x)I + 2 II)/15 for the
// full Fung law (k2 > 0), to 1e-13 relative, the round-off of the sums.
TEST(FibreFamily, TensionOnlyClosedForms)
{
  const auto I  = dealii::unit_symmetric_tensor<3>();
  const auto II = dealii::identity_tensor<3>();
  {
    const FibreFamily  fibre(quadratic_fibre(0.01, 1., true));
    FibreFamilyHistory h;
    h.initialize_isotropic(2., 1.);
    const SymmetricTensor<2, 3> C = right_cauchy_green(diag(1.1, 1.1, 1.));
    StressResponse<double>      r;
    fibre.add(C, h, r);
    const double                trC = dealii::trace(C);
    const SymmetricTensor<2, 3> S   = 0.01 * ((trC * I + 2. * C) / 15. - I / 3.);
    const double W = 0.25 * 0.01 * ((trC * trC + 2. * (C * C)) / 15. - 2. * trC / 3. + 1.);
    EXPECT_LT(rel_diff(r.S, S), 1e-13);
    EXPECT_NEAR(r.W, W, 1e-13 * W);
  }
  {
    const FibreFamilyParameters p = FibreFamilyParameters::collagen();
    const FibreFamily           fibre(p);
    const double                m = 0.7, IV_g = 1.02, l = 1.05;
    FibreFamilyHistory          h;
    h.initialize_isotropic(m, IV_g);
    StressResponse<double> r;
    fibre.add(right_cauchy_green(diag(l, l, l)), h, r);
    const double a = p.lambda_p * p.lambda_p / IV_g, x = a * l * l, y = x - 1.;
    const double dW  = 0.5 * p.k1 * y * std::exp(p.k2 * y * y);
    const double d2W = 0.5 * p.k1 * std::exp(p.k2 * y * y) * (1. + 2. * p.k2 * y * y);
    const double W   = p.k1 / (4. * p.k2) * std::expm1(p.k2 * y * y);
    EXPECT_LT(rel_diff(r.S, SymmetricTensor<2, 3>(m / p.rho0 * 2. * dW * a / 3. * I)), 1e-13);
    EXPECT_LT(rel_diff(r.CC,
                       SymmetricTensor<4, 3>(m / p.rho0 * 4. * d2W * a * a *
                                             (dealii::outer_product(I, I) + 2. * II) / 15.)),
              1e-13);
    EXPECT_NEAR(r.W, m / p.rho0 * W, 1e-13 * m / p.rho0 * W);
  }
}



// Requirement: tension-only fibres carry no energy, stress or tangent when every generation
// has IVbar <= 1 (isotropic compression; a generation deposited at a larger stretch than the
// current one); exact zero, as the cut-off is a branch.
TEST(FibreFamily, NoStressInCompression)
{
  for (const FibreFamilyParameters &p :
       {FibreFamilyParameters::fibrin(), FibreFamilyParameters::collagen()})
    {
      const FibreFamily  fibre(p);
      FibreFamilyHistory h;
      h.initialize_isotropic(1.5, 1.);
      h.deposit(7, 0.4, 1.3, 0.); // deposited stretched, now relaxed
      StressResponse<double> r;
      fibre.add(right_cauchy_green(diag(0.94, 0.95, 0.9)), h, r);
      EXPECT_EQ(r.W, 0.);
      EXPECT_EQ(r.S.norm(), 0.);
      EXPECT_EQ(r.CC.norm(), 0.);
    }
  // A single generation deposited at IV_g = 1.3 (lambda_p = 1): at C = I, IVbar = 1/1.3.
  const FibreFamily  fibre(FibreFamilyParameters::fibrin());
  FibreFamilyHistory h;
  h.initialize_isotropic(2., 1.3);
  StressResponse<double> r;
  fibre.add(dealii::unit_symmetric_tensor<3>(), h, r);
  EXPECT_EQ(r.S.norm(), 0.);
}



// Requirement: the Cauchy stress of ground + fibrin + collagen (several generations) + active
// stress is objective, sigma(QF) = Q sigma(F) Q^T; 1e-13 relative: C(QF) = C(F) to round-off.
TEST(FibreFamily, Objectivity)
{
  ElasticPoint       point;
  FibreFamilyHistory fibrin;
  fibrin.initialize_isotropic(2., 1.);
  point.families.emplace_back(FibreFamily(FibreFamilyParameters::fibrin()), fibrin);
  point.families.emplace_back(FibreFamily(FibreFamilyParameters::collagen()),
                              several_generations(4));
  point.T_a = 1.6e-4;

  const Tensor<2, 3> F       = make_F({{1.15, 0.1, 0.05, -0.05, 0.95, 0.08, 0.02, -0.1, 1.05}});
  const Tensor<2, 3> Q       = rotation(Tensor<1, 3>({1., -2., 0.5}), 0.7);
  const Tensor<2, 3> QF      = Q * F;
  const Tensor<2, 3> sigma   = cauchy(F, point(right_cauchy_green(F)).S);
  const Tensor<2, 3> sigma_Q = cauchy(QF, point(right_cauchy_green(QF)).S);
  EXPECT_LT(rel_diff(sigma_Q, Q * sigma * dealii::transpose(Q)), 1e-13);
  EXPECT_LT((Q * dealii::transpose(Q) - Tensor<2, 3>(dealii::unit_symmetric_tensor<3>())).norm(),
            1e-15);

  // The active part alone is T^a b.
  ElasticPoint active;
  active.ground        = NeoHookean(0., 0.);
  active.T_a           = 1.6e-4;
  const Tensor<2, 3> b = F * dealii::transpose(F);
  EXPECT_LT(rel_diff(cauchy(F, active(right_cauchy_green(F)).S), 1.6e-4 * b), 1e-14);
}



// Requirement: W, S and CC are continuous as k2 -> 0 and reach the exact quadratic limit
// (never dividing by k2): the change from k2 = 0 is first order, |f(k2) - f(0)| ~ c k2 with
// c = O((x-1)^2) <= 3, and vanishes to round-off for k2 = 1e-300.
TEST(FibreFamily, ContinuousAsK2ToZero)
{
  const FibreFamilyHistory    h = several_generations(3);
  const SymmetricTensor<2, 3> C =
    right_cauchy_green(make_F({{1.25, 0.1, 0., 0., 0.9, 0.05, 0.1, 0., 1.1}}));
  for (const bool tension_only : {true, false})
    {
      FibreFamilyParameters  p = quadratic_fibre(1.031, 1.04, tension_only);
      StressResponse<double> r0;
      FibreFamily(p).add(C, h, r0);
      double previous_ratio = 0.;
      for (const double k2 : {1e-2, 1e-4, 1e-6, 1e-8, 1e-10, 1e-12, 1e-300})
        {
          p.k2 = k2;
          StressResponse<double> r;
          FibreFamily(p).add(C, h, r);
          const double dW  = std::abs(r.W - r0.W) / r0.W;
          const double dS  = rel_diff(r.S, r0.S);
          const double dCC = rel_diff(r.CC, r0.CC);
          EXPECT_LT(std::max({dW, dS, dCC}), 3. * k2 + 1e-15) << "k2 = " << k2;
          if (k2 >= 1e-8 && k2 <= 1e-4)
            {
              // first-order (linear) approach: dS/k2 settles to a constant
              if (previous_ratio > 0.)
                {
                  EXPECT_NEAR(dS / k2, previous_ratio, 0.02 * previous_ratio);
                }
              previous_ratio = dS / k2;
            }
          if (k2 == 1e-300)
            {
              EXPECT_LT(dS, 1e-15);
              EXPECT_LT(dCC, 1e-15);
            }
        }
    }
}



// ------------------------------------------------------------------------------------------
// (c) Tangents
// ------------------------------------------------------------------------------------------

// Requirement: for ground + fibrin + collagen with several generations (both sides of the
// tension cut-off populated) + active stress, S = 2 dW/dC (elastic part) and CC = 2 dS/dC
// against central differences (h = 1e-6: truncation ~h^2, cancellation ~1e-10) and Sacado
// (exact to round-off), relative error < 1e-6 resp. 1e-12.
TEST(FibreFamily, TangentAgainstFiniteDifferencesAndSacado)
{
  for (const unsigned int n_gen : {1u, 3u, 6u})
    {
      ElasticPoint       point;
      FibreFamilyHistory fibrin;
      fibrin.initialize_isotropic(2., 1.);
      point.families.emplace_back(FibreFamily(FibreFamilyParameters::fibrin()), fibrin);
      point.families.emplace_back(FibreFamily(FibreFamilyParameters::collagen()),
                                  several_generations(n_gen));
      const Tensor<2, 3> F = make_F({{1.15, 0.1, 0.05, -0.05, 0.95, 0.08, 0.02, -0.1, 1.04}});
      const SymmetricTensor<2, 3> C = right_cauchy_green(F);
      // the FD stencil moves x by ~1e-6: stay 100x further from the tension-only kink
      for (const auto &f : point.families)
        ASSERT_GT(distance_to_kink(f.first, f.second, C), 1e-4) << "test state too near x = 1";

      const StressResponse<double> r = point(C);
      // the generations straddle the cut-off: some slack, some taut
      unsigned int n_slack = 0, n_taut = 0;
      for (const auto &f : point.families)
        for (unsigned int b = 0; b < n_microsphere_directions; ++b)
          for (const Generation &g : f.second.generations[b])
            (std::pow(f.first.parameters().lambda_p, 2) *
               internal::contract(C, microsphere_rule().M[b]) / g.IV >
             1.) ?
              ++n_taut :
              ++n_slack;
      EXPECT_GT(n_slack, 0u);
      EXPECT_GT(n_taut, 0u);

      for (const double T_a : {0., 1.6e-4})
        {
          point.T_a                       = T_a;
          const StressResponse<double> rr = point(C);
          const SymmetricTensor<4, 3>  CC_fd =
            fd_tangent([&](const SymmetricTensor<2, 3> &X) { return point(X).S; }, C, 1e-6);
          EXPECT_LT(rel_diff(rr.CC, CC_fd), 1e-6) << n_gen << " generations, T_a " << T_a;

          // Sacado on the fibres + active stress (see ElasticPoint).
          ElasticPoint fibres_only         = point;
          fibres_only.with_ground          = false;
          const StressResponse<double> rf  = fibres_only(C);
          const StressResponse<AD>     rad = fibres_only(ad_variables(C, 6));
          SymmetricTensor<4, 3>        CC_ad;
          SymmetricTensor<2, 3>        S_ad;
          for (unsigned int v = 0; v < 6; ++v)
            {
              const unsigned int k = voigt[v].first, l = voigt[v].second;
              for (unsigned int i = 0; i < 3; ++i)
                for (unsigned int j = i; j < 3; ++j)
                  CC_ad[i][j][k][l] = 2. * gradient_factor(v) * rad.S[i][j].dx(v);
              S_ad[k][l] = 2. * gradient_factor(v) * rad.W.dx(v);
            }
          EXPECT_LT(rel_diff(rf.CC, CC_ad), 1e-12);
          if (T_a == 0.)
            {
              EXPECT_LT(rel_diff(rf.S, S_ad), 1e-12);
              const SymmetricTensor<2, 3> S_fd =
                2. *
                fd_gradient([&](const SymmetricTensor<2, 3> &X) { return point(X).W; }, C, 1e-6);
              EXPECT_LT(rel_diff(rr.S, S_fd), 1e-6);
            }
        }
      (void)r;
    }
}



// Requirement: the per-direction kinetics derivatives (fibrin factor w.r.t. IV, c_pl;
// collagen rho_{n+1} w.r.t. IV, J, phi_s, c_fb) equal central differences for gamma = 0, 1, 2;
// relative step 1e-5, error < 1e-7 (truncation ~1e-10, cancellation ~1e-11).
TEST(Kinetics, DerivativesAgainstFiniteDifferences)
{
  for (const unsigned int gamma : {0u, 1u, 2u})
    {
      const FibrinKinetics   kf{2.0e-4, gamma};
      const CollagenKinetics kc{5.0, gamma, 285.};
      const double           IV = 1.1, c_pl = 2.5e-3, dt_f = 1.2e6;
      const double           rho_n = 0.6, J = 0.97, phi = 0.21, c_fb = 1e-8, dt_c = 1.0e5;

      auto fd = [](const std::function<double(double)> &f, const double x) {
        const double h = 1e-5 * std::abs(x);
        return (f(x + h) - f(x - h)) / (2. * h);
      };
      auto rel = [](const double a, const double b) {
        return std::abs(a - b) / std::max(std::abs(b), 1e-300);
      };

      const FibrinStep<double> s = fibrin_degradation_step(kf, IV, c_pl, dt_f);
      EXPECT_LT(std::abs(s.factor - std::exp(-2e-4 * std::pow(IV, gamma) * c_pl * dt_f)), 1e-15);
      if (gamma > 0)
        {
          EXPECT_LT(
            rel(s.dfactor_dIV,
                fd([&](double x) { return fibrin_degradation_step(kf, x, c_pl, dt_f).factor; },
                   IV)),
            1e-7);
        }
      else
        {
          EXPECT_EQ(s.dfactor_dIV, 0.);
        }
      EXPECT_LT(rel(s.dfactor_dc_pl,
                    fd([&](double x) { return fibrin_degradation_step(kf, IV, x, dt_f).factor; },
                       c_pl)),
                1e-7);

      const CollagenStep<double> c =
        collagen_deposition_step(kc, 2.0, rho_n, IV, J, phi, c_fb, dt_c);
      auto rho = [&](double iv, double j, double p, double cf) {
        return collagen_deposition_step(kc, 2.0, rho_n, iv, j, p, cf, dt_c).rho;
      };
      const double a = (J - phi) * 285. * 5.0 * std::pow(IV, gamma) * c_fb / 2.0;
      EXPECT_NEAR(c.rho, 2.0 - (2.0 - rho_n) * std::exp(-a * dt_c), 1e-15);
      EXPECT_NEAR(c.deposited, c.rho - rho_n, 1e-15);
      if (gamma > 0)
        {
          EXPECT_LT(rel(c.drho_dIV, fd([&](double x) { return rho(x, J, phi, c_fb); }, IV)), 1e-7);
        }
      else
        {
          EXPECT_EQ(c.drho_dIV, 0.);
        }
      EXPECT_LT(rel(c.drho_dJ, fd([&](double x) { return rho(IV, x, phi, c_fb); }, J)), 1e-7);
      EXPECT_LT(rel(c.drho_dphi_s, fd([&](double x) { return rho(IV, J, x, c_fb); }, phi)), 1e-7);
      EXPECT_LT(rel(c.drho_dc_fb, fd([&](double x) { return rho(IV, J, phi, x); }, c_fb)), 1e-7);
    }
}



namespace
{
  /** A reactive matrix state with degraded fibrin and a few collagen generations. */
  ReactiveFibrePointState
  reacted_state(const ReactiveFibreMatrix &matrix,
                const double               c_pl,
                const double               c_fb,
                const double               dt)
  {
    ReactiveFibrePointState state;
    matrix.initialize(state);
    for (unsigned int step = 0; step < 4; ++step)
      {
        const double                s = 0.03 * step;
        const SymmetricTensor<2, 3> C = right_cauchy_green(
          make_F({{1.0 + s, 0.1 * s, 0., 0.05 * s, 1. - 0.5 * s, 0.02, 0., 0.03 * s, 1.01}}));
        StressResponse<double>   r;
        ReactionResponse<double> out;
        matrix.evaluate(C, c_pl, c_fb, dt, state.old, r, out, &state.trial);
        matrix.commit(state);
      }
    return state;
  }

  void
  check_reactive_tangent(const ReactiveFibreParameters &prm, const std::string &label)
  {
    const ReactiveFibreMatrix matrix(prm);
    const double              tau_c =
      collagen_time_scale(prm.collagen_kinetics, prm.collagen.rho0, prm.phi_s0, 1e-8);
    const double c_pl = 2.5e-3, c_fb = 1e-8, dt = 0.4 * tau_c;
    // c_pl raised so that fibrin loses a visible fraction per step too
    const double                  c_pl_strong = 20. * c_pl;
    const ReactiveFibrePointState state       = reacted_state(matrix, c_pl_strong, c_fb, dt);
    const Tensor<2, 3> F = make_F({{1.13, 0.08, 0.04, -0.06, 0.93, 0.07, 0.03, -0.09, 1.06}});
    const SymmetricTensor<2, 3> C = right_cauchy_green(F);
    ASSERT_GT(distance_to_kink(matrix.fibrin(), state.old.fibrin, C), 1e-4);
    ASSERT_GT(distance_to_kink(matrix.collagen(), state.old.collagen, C), 1e-4);

    auto eval = [&](const SymmetricTensor<2, 3> &X, const double cp, const double cf) {
      std::pair<StressResponse<double>, ReactionResponse<double>> res;
      matrix.evaluate(X, cp, cf, dt, state.old, res.first, res.second);
      return res;
    };
    const auto  ref = eval(C, c_pl_strong, c_fb);
    const auto &r   = ref.first;
    const auto &o   = ref.second;

    // Sacado: 6 components of C, c_pl, c_fb.
    StressResponse<AD>   rad;
    ReactionResponse<AD> oad;
    matrix.evaluate(
      ad_variables(C, 8), AD(8, 6, c_pl_strong), AD(8, 7, c_fb), dt, state.old, rad, oad);
    SymmetricTensor<4, 3> CC_ad;
    SymmetricTensor<2, 3> dS_dcpl_ad, dS_dcfb_ad, dphi_dC_ad;
    for (unsigned int v = 0; v < 6; ++v)
      {
        const unsigned int k = voigt[v].first, l = voigt[v].second;
        for (unsigned int i = 0; i < 3; ++i)
          for (unsigned int j = i; j < 3; ++j)
            CC_ad[i][j][k][l] = 2. * gradient_factor(v) * rad.S[i][j].dx(v);
        dphi_dC_ad[k][l] = gradient_factor(v) * oad.phi_s.dx(v);
      }
    for (unsigned int i = 0; i < 3; ++i)
      for (unsigned int j = i; j < 3; ++j)
        {
          dS_dcpl_ad[i][j] = rad.S[i][j].dx(6);
          dS_dcfb_ad[i][j] = rad.S[i][j].dx(7);
        }
    EXPECT_LT(rel_diff(r.CC, CC_ad), 1e-12) << label;
    EXPECT_LT(rel_diff(o.dS_dc_pl, dS_dcpl_ad), 1e-12) << label;
    EXPECT_LT(rel_diff(o.dS_dc_fb, dS_dcfb_ad), 1e-12) << label;
    EXPECT_LT(rel_diff(o.dphi_s_dC, dphi_dC_ad), 1e-10) << label;
    EXPECT_NEAR(o.dphi_s_dc_pl, oad.phi_s.dx(6), 1e-10 * std::abs(oad.phi_s.dx(6))) << label;
    EXPECT_NEAR(o.dphi_s_dc_fb, oad.phi_s.dx(7), 1e-10 * std::abs(oad.phi_s.dx(7))) << label;
    EXPECT_NEAR(rad.S[0][0].val(), r.S[0][0], 1e-15 * std::abs(r.S[0][0]));

    // Central differences.
    const SymmetricTensor<4, 3> CC_fd =
      fd_tangent([&](const SymmetricTensor<2, 3> &X) { return eval(X, c_pl_strong, c_fb).first.S; },
                 C,
                 1e-6);
    EXPECT_LT(rel_diff(r.CC, CC_fd), 1e-6) << label;
    const SymmetricTensor<2, 3> dphi_fd = fd_gradient(
      [&](const SymmetricTensor<2, 3> &X) { return eval(X, c_pl_strong, c_fb).second.phi_s; },
      C,
      1e-6);
    EXPECT_LT(rel_diff(o.dphi_s_dC, dphi_fd), 1e-6) << label;
    // relative step 1e-4: S depends weakly on c, so a smaller step loses digits to cancellation
    const double                hp = 1e-4 * c_pl_strong, hf = 1e-4 * c_fb;
    const SymmetricTensor<2, 3> dS_dcpl_fd =
      (eval(C, c_pl_strong + hp, c_fb).first.S - eval(C, c_pl_strong - hp, c_fb).first.S) /
      (2. * hp);
    const SymmetricTensor<2, 3> dS_dcfb_fd =
      (eval(C, c_pl_strong, c_fb + hf).first.S - eval(C, c_pl_strong, c_fb - hf).first.S) /
      (2. * hf);
    EXPECT_LT(rel_diff(o.dS_dc_pl, dS_dcpl_fd), 1e-6) << label;
    EXPECT_LT(rel_diff(o.dS_dc_fb, dS_dcfb_fd), 1e-6) << label;

    // The reaction part of the tangent (all but the elastic tangent of the stored history) is
    // checked on its own, so that its errors cannot hide in the much larger elastic part.
    StressResponse<double> r_frozen;
    matrix.fibrin().add(C, state.old.fibrin, r_frozen);
    matrix.collagen().add(C, state.old.collagen, r_frozen);
    const SymmetricTensor<4, 3> dCC = r.CC - r_frozen.CC;
    EXPECT_LT(rel_diff(dCC, SymmetricTensor<4, 3>(CC_ad - r_frozen.CC)), 1e-10) << label;
    EXPECT_LT(rel_diff(dCC, SymmetricTensor<4, 3>(CC_fd - r_frozen.CC)), 1e-6) << label;
    double asym = 0.;
    for (unsigned int a = 0; a < 6; ++a)
      for (unsigned int b = 0; b < 6; ++b)
        asym =
          std::max(asym,
                   std::abs(r.CC.access_raw_entry(6 * a + b) - r.CC.access_raw_entry(6 * b + a)));
    EXPECT_GT(asym, 0.) << label;
    std::cout << "[ info ] " << label << ": |CC - CC_AD|/|CC| = " << rel_diff(r.CC, CC_ad)
              << ", |CC - CC_FD|/|CC| = " << rel_diff(r.CC, CC_fd)
              << ", reaction part |dCC|/|CC| = " << dCC.norm() / r.CC.norm() << ", its FD error "
              << rel_diff(dCC, SymmetricTensor<4, 3>(CC_fd - r_frozen.CC))
              << ", |dphi/dC| = " << o.dphi_s_dC.norm() << std::endl;
  }
} // namespace



// Requirement: the consistent tangent of the reactive fibre matrix (2 dS/dC through fibre
// stretch, end-of-step masses, the new generation's IV_g and the implicit phi_s) and dS/dc,
// dphi_s/dC, dphi_s/dc equal Sacado AD (to 1e-12, round-off of an exact method; 1e-10 for
// dphi, a difference of nearly equal terms) and central differences (1e-6), for gamma = 0, 1,
// 2, at the default rho_T and at a small rho_T that makes the phi_s coupling strong, with the
// end-of-step rates and with the trapezoidal rule (theta = 1/2, the t_n rates nonzero).
TEST(Kinetics, ReactiveTangentAgainstSacadoAndFiniteDifferences)
{
  for (const unsigned int gamma : {0u, 1u, 2u})
    for (const double rho_T : {1350., 8.})
      for (const double theta : {1., 0.5})
        {
          ReactiveFibreParameters prm;
          prm.fibrin_kinetics.gamma    = gamma;
          prm.collagen_kinetics.gamma  = gamma;
          prm.rho_T_f                  = rho_T;
          prm.rho_T_c                  = rho_T;
          prm.collagen.merge_tolerance = 0.;
          prm.theta                    = theta;
          check_reactive_tangent(prm,
                                 "gamma " + std::to_string(gamma) + ", rho_T " +
                                   std::to_string(rho_T) + ", theta " + std::to_string(theta));
        }
}



// Requirement: the local phi_s solve satisfies g(phi) = 0 to round-off (1e-15 for a 90-term
// sum at phi ~ 0.2), gives phi_s = phi_n exactly when rho_T = infinity, and reports J <= phi_s
// as a PhysicsError (the time stepper's cue to cut the step).
TEST(Kinetics, LocalSolveAndAdmissibility)
{
  ReactiveFibreParameters prm;
  prm.rho_T_c = 5.;
  const ReactiveFibreMatrix matrix(prm);
  ReactiveFibrePointState   state;
  matrix.initialize(state);
  const SymmetricTensor<2, 3> C  = right_cauchy_green(diag(1.1, 0.95, 1.0));
  const double                dt = 3e5;
  StressResponse<double>      r;
  ReactionResponse<double>    out;
  matrix.evaluate(C, 2.5e-3, 1e-8, dt, state.old, r, out, &state.trial);
  double g = out.phi_s - state.old.phi_s;
  for (unsigned int b = 0; b < n_microsphere_directions; ++b)
    g -= microsphere_rule().weights[b] *
         ((state.trial.rho_f[b] - state.old.fibrin.rho[b]) / prm.rho_T_f +
          (state.trial.rho_c[b] - state.old.collagen.rho[b]) / prm.rho_T_c);
  EXPECT_LT(std::abs(g), 1e-15);           // round-off of the 90-term sum at phi ~ 0.2
  EXPECT_GT(out.phi_s - prm.phi_s0, 1e-3); // the coupling is exercised

  ReactiveFibreParameters off = prm;
  off.rho_T_f = off.rho_T_c = std::numeric_limits<double>::infinity();
  ReactionResponse<double> out_off;
  StressResponse<double>   r_off;
  ReactiveFibreMatrix(off).evaluate(C, 2.5e-3, 1e-8, dt, state.old, r_off, out_off);
  EXPECT_EQ(out_off.phi_s, prm.phi_s0);
  EXPECT_EQ(out_off.dphi_s_dC.norm(), 0.);

  StressResponse<double> r2;
  EXPECT_THROW(matrix.evaluate(SymmetricTensor<2, 3>(0.1 * dealii::unit_symmetric_tensor<3>()),
                               2.5e-3,
                               1e-8,
                               dt,
                               state.old,
                               r2,
                               out),
               thrombosim::PhysicsError);
}



// ------------------------------------------------------------------------------------------
// (d) Accuracy of the reaction update
// ------------------------------------------------------------------------------------------

// Requirement: at fixed F the fibrin update is exact for any step size:
// rho^beta(T) = rho0 exp(-k0 IV^gamma c_pl T) per direction, to 1e-10 relative (the update
// is a product of exact exponentials; only round-off remains).
TEST(Kinetics, FibrinLysisExactForAnyStep)
{
  const SymmetricTensor<2, 3> C =
    right_cauchy_green(make_F({{1.2, 0.05, 0., 0., 0.9, 0.1, 0., 0., 1.05}}));
  for (const unsigned int gamma : {0u, 1u, 2u})
    for (const unsigned int n_steps : {1u, 7u, 100u})
      {
        ReactiveFibreParameters prm;
        prm.fibrin_kinetics.gamma = gamma;
        const ReactiveFibreMatrix matrix(prm);
        ReactiveFibrePointState   state;
        matrix.initialize(state);
        const double c_pl = 2.5e-3, T = 2. * fibrin_time_scale(prm.fibrin_kinetics, c_pl);
        for (unsigned int s = 0; s < n_steps; ++s)
          {
            StressResponse<double>   r;
            ReactionResponse<double> out;
            matrix.evaluate(C, c_pl, 0., T / n_steps, state.old, r, out, &state.trial);
            matrix.commit(state);
          }
        double max_err = 0.;
        for (unsigned int b = 0; b < n_microsphere_directions; ++b)
          {
            const double IV    = internal::contract(C, microsphere_rule().M[b]);
            const double exact = 2. * std::exp(-2e-4 * std::pow(IV, gamma) * c_pl * T);
            max_err    = std::max(max_err, std::abs(state.old.fibrin.rho[b] - exact) / exact);
            double sum = 0.;
            for (const Generation &g : state.old.fibrin.generations[b])
              sum += g.mass;
            EXPECT_NEAR(sum, state.old.fibrin.rho[b], 1e-15);
          }
        EXPECT_LT(max_err, 1e-10) << "gamma " << gamma << ", " << n_steps << " steps";
      }
}



// Requirement: with the volume effect off (rho_T = infinity) the collagen update is exact at
// fixed F for any step size: rho^beta(T) = rho0 (1 - exp(-a T)), a = (J - phi_s0) M k0 IV^gamma
// c_fb / rho0; 1e-10 relative (round-off only).
TEST(Kinetics, CollagenExactWithoutVolumeEffect)
{
  const Tensor<2, 3>          F = make_F({{1.2, 0.05, 0., 0., 0.9, 0.1, 0., 0., 1.05}});
  const SymmetricTensor<2, 3> C = right_cauchy_green(F);
  const double                J = dealii::determinant(F);
  for (const unsigned int gamma : {0u, 1u, 2u})
    for (const unsigned int n_steps : {1u, 7u, 100u})
      {
        ReactiveFibreParameters prm;
        prm.collagen_kinetics.gamma = gamma;
        prm.rho_T_f = prm.rho_T_c = std::numeric_limits<double>::infinity();
        const ReactiveFibreMatrix matrix(prm);
        ReactiveFibrePointState   state;
        matrix.initialize(state);
        const double c_fb = 1e-8;
        const double T    = 3. * collagen_time_scale(prm.collagen_kinetics, 2., 0.2, c_fb);
        for (unsigned int s = 0; s < n_steps; ++s)
          {
            StressResponse<double>   r;
            ReactionResponse<double> out;
            matrix.evaluate(C, 2.5e-3, c_fb, T / n_steps, state.old, r, out, &state.trial);
            matrix.commit(state);
          }
        double max_err = 0.;
        for (unsigned int b = 0; b < n_microsphere_directions; ++b)
          {
            const double IV    = internal::contract(C, microsphere_rule().M[b]);
            const double a     = (J - 0.2) * 285. * 5. * std::pow(IV, gamma) * c_fb / 2.;
            const double exact = 2. * (1. - std::exp(-a * T));
            max_err = std::max(max_err, std::abs(state.old.collagen.rho[b] - exact) / exact);
          }
        EXPECT_LT(max_err, 1e-10) << "gamma " << gamma << ", " << n_steps << " steps";
        EXPECT_EQ(state.old.phi_s, 0.2);
      }
}



// Requirement: the trapezoidal rule (theta = 1/2) integrates a rate coefficient that is linear
// in time exactly, whatever the step: at fixed F, volume effect off, c_pl and c_fb rising
// linearly from their initial values (set in initialize()), rho^f = rho0 exp(-int k) and
// rho^c = rho0 (1 - exp(-int a)) per direction to 1e-10 relative in 1, 7 and 100 steps. The
// end-of-step rule (theta = 1) is first order there: its error on 7 steps exceeds 1 % (so the
// test can tell the two apart) and halves with the step (ratio within 1.8-2.2, 20 vs 40 steps).
TEST(Kinetics, TrapezoidalExactForLinearCoefficients)
{
  const Tensor<2, 3>          F     = make_F({{1.2, 0.05, 0., 0., 0.9, 0.1, 0., 0., 1.05}});
  const SymmetricTensor<2, 3> C     = right_cauchy_green(F);
  const double                J     = dealii::determinant(F);
  const double                c_pl0 = 1e-3, c_pl1 = 2e-3, c_fb0 = 0., c_fb1 = 1e-8;
  auto run = [&](const double theta, const unsigned int gamma, const unsigned int n_steps) {
    ReactiveFibreParameters prm;
    prm.fibrin_kinetics.gamma   = gamma;
    prm.collagen_kinetics.gamma = gamma;
    prm.rho_T_f = prm.rho_T_c = std::numeric_limits<double>::infinity();
    prm.theta                 = theta;
    const ReactiveFibreMatrix matrix(prm);
    ReactiveFibrePointState   state;
    // initialize() gives the rates of the reference configuration (IV = 1, J = 1) ...
    matrix.initialize(state, c_pl0, 2. * c_fb1);
    EXPECT_DOUBLE_EQ(state.old.fibrin_rate[3], 2e-4 * c_pl0);
    EXPECT_DOUBLE_EQ(state.old.collagen_rate[3], 0.8 * 285. * 5. * 2. * c_fb1 / 2.);
    // ... and an evaluation at dt = 0 (a load stage before day 0) those of its state
    const double T = 2. * collagen_time_scale(prm.collagen_kinetics, 2., 0.2, c_fb1);
    {
      StressResponse<double>   r;
      ReactionResponse<double> out;
      matrix.evaluate(C, c_pl0, c_fb0, 0., state.old, r, out, &state.trial);
      matrix.commit(state);
    }
    for (unsigned int s = 1; s <= n_steps; ++s)
      {
        const double             t = T * s / n_steps;
        StressResponse<double>   r;
        ReactionResponse<double> out;
        matrix.evaluate(C,
                        c_pl0 + (c_pl1 - c_pl0) * t / T,
                        c_fb0 + (c_fb1 - c_fb0) * t / T,
                        T / n_steps,
                        state.old,
                        r,
                        out,
                        &state.trial);
        matrix.commit(state);
      }
    double err = 0.;
    for (unsigned int b = 0; b < n_microsphere_directions; ++b)
      {
        const double IVg  = std::pow(internal::contract(C, microsphere_rule().M[b]), gamma);
        const double kint = 2e-4 * IVg * 0.5 * (c_pl0 + c_pl1) * T;
        const double aint = (J - 0.2) * 285. * 5. * IVg * 0.5 * (c_fb0 + c_fb1) * T / 2.;
        const double rf = 2. * std::exp(-kint), rc = 2. * (1. - std::exp(-aint));
        err = std::max({err,
                        std::abs(state.old.fibrin.rho[b] - rf) / rf,
                        std::abs(state.old.collagen.rho[b] - rc) / rc});
      }
    return err;
  };
  for (const unsigned int gamma : {0u, 1u, 2u})
    {
      for (const unsigned int n_steps : {1u, 7u, 100u})
        EXPECT_LT(run(0.5, gamma, n_steps), 1e-10) << "gamma " << gamma << ", " << n_steps;
      EXPECT_GT(run(1., gamma, 7), 1e-2) << "gamma " << gamma;
      const double ratio = run(1., gamma, 20) / run(1., gamma, 40);
      EXPECT_GT(ratio, 1.8) << "gamma " << gamma;
      EXPECT_LT(ratio, 2.2) << "gamma " << gamma;
    }
}



namespace
{
  /** The coupled ODEs of MODEL.md section 4 at fixed F (fibrin, collagen, phi_s), by RK4. */
  std::vector<double>
  rk4_reference(const ReactiveFibreParameters &prm,
                const SymmetricTensor<2, 3>   &C,
                const double                   c_pl,
                const double                   c_fb,
                const double                   T,
                const unsigned int             n)
  {
    const SphereRule   &rule = microsphere_rule();
    const double        J    = std::sqrt(dealii::determinant(C));
    const unsigned int  nd   = n_microsphere_directions;
    std::vector<double> IVg(nd);
    for (unsigned int b = 0; b < nd; ++b)
      IVg[b] = std::pow(internal::contract(C, rule.M[b]), prm.collagen_kinetics.gamma);
    auto rate = [&](const std::vector<double> &y) {
      double phi = prm.phi_s0;
      for (unsigned int b = 0; b < nd; ++b)
        phi += rule.weights[b] * ((y[b] - prm.fibrin.rho0) / prm.rho_T_f + y[nd + b] / prm.rho_T_c);
      std::vector<double> f(2 * nd);
      for (unsigned int b = 0; b < nd; ++b)
        {
          f[b]      = -prm.fibrin_kinetics.k0 * IVg[b] * c_pl * y[b];
          f[nd + b] = (J - phi) * prm.collagen_kinetics.M * prm.collagen_kinetics.k0 * IVg[b] *
                      c_fb * (1. - y[nd + b] / prm.collagen.rho0);
        }
      return f;
    };
    std::vector<double> y(2 * nd, 0.);
    for (unsigned int b = 0; b < nd; ++b)
      y[b] = prm.fibrin.rho0;
    const double h = T / n;
    for (unsigned int s = 0; s < n; ++s)
      {
        auto axpy = [](const std::vector<double> &a, const double c, const std::vector<double> &x) {
          std::vector<double> r(a);
          for (unsigned int i = 0; i < r.size(); ++i)
            r[i] += c * x[i];
          return r;
        };
        const auto k1 = rate(y);
        const auto k2 = rate(axpy(y, h / 2., k1));
        const auto k3 = rate(axpy(y, h / 2., k2));
        const auto k4 = rate(axpy(y, h, k3));
        for (unsigned int i = 0; i < y.size(); ++i)
          y[i] += h / 6. * (k1[i] + 2. * k2[i] + 2. * k3[i] + k4[i]);
      }
    return y;
  }
} // namespace



// Requirement: with the default rho_T (phi_s grows with the deposited collagen) the collagen
// update is first order in dt against a tight RK4 solution of the coupled ODEs (20000 steps,
// error ~1e-16): the error halves with dt (observed order within 0.1 of 1) and stays small.
TEST(Kinetics, CollagenFirstOrderWithVolumeEffect)
{
  ReactiveFibreParameters     prm; // rho_T = 1350 ug/mm^3
  const SymmetricTensor<2, 3> C    = right_cauchy_green(diag(1.2, 0.95, 1.02));
  const double                c_pl = 2.5e-3, c_fb = 1e-8;
  const double                T   = 2. * collagen_time_scale(prm.collagen_kinetics, 2., 0.2, c_fb);
  const std::vector<double>   ref = rk4_reference(prm, C, c_pl, c_fb, T, 20000);
  const std::vector<double>   ref_coarse = rk4_reference(prm, C, c_pl, c_fb, T, 10000);

  std::vector<double> errors;
  for (const unsigned int n_steps : {10u, 20u, 40u, 80u, 160u})
    {
      const ReactiveFibreMatrix matrix(prm);
      ReactiveFibrePointState   state;
      matrix.initialize(state);
      for (unsigned int s = 0; s < n_steps; ++s)
        {
          StressResponse<double>   r;
          ReactionResponse<double> out;
          matrix.evaluate(C, c_pl, c_fb, T / n_steps, state.old, r, out, &state.trial);
          matrix.commit(state);
        }
      double err = 0.;
      for (unsigned int b = 0; b < n_microsphere_directions; ++b)
        {
          err = std::max(err, std::abs(state.old.collagen.rho[b] - ref[45 + b]) / ref[45 + b]);
          // fibrin does not depend on phi_s: exact for any step
          EXPECT_NEAR(state.old.fibrin.rho[b], ref[b], 1e-12 * ref[b]);
        }
      errors.push_back(err);
    }
  double rk4_err = 0.;
  for (unsigned int i = 0; i < ref.size(); ++i)
    rk4_err = std::max(rk4_err, std::abs(ref[i] - ref_coarse[i]) / std::abs(ref[i]));
  EXPECT_LT(rk4_err, 1e-13);
  std::cout << "[ info ] collagen relative error vs RK4, 10..160 steps over 2 tau_c:";
  for (unsigned int i = 0; i < errors.size(); ++i)
    std::cout << ' ' << errors[i];
  std::cout << "; RK4 self-check " << rk4_err << std::endl;
  for (unsigned int i = 0; i + 1 < errors.size(); ++i)
    {
      const double order = std::log2(errors[i] / errors[i + 1]);
      EXPECT_NEAR(order, 1., 0.1) << "between " << i << " and " << i + 1;
    }
  EXPECT_LT(errors[0], 1e-3);
  EXPECT_GT(errors.back(), 1e-10); // genuinely first order, not exact
}



// ------------------------------------------------------------------------------------------
// (e) Prestretch
// ------------------------------------------------------------------------------------------

// Requirement: collagen deposited at stretch lambda_1 and then held carries exactly the
// prestretch stress, J sigma = sum_beta w (Delta rho^beta/rho0) 2 lambda_p^2 Wbar'(lambda_p^2)
// n(x)n with n = FN/|FN|, whatever lambda_1; during the deposition step (trial state) and
// after commit; 1e-13 relative is round-off.
TEST(FibreFamily, PrestretchStressOfHeldGeneration)
{
  for (const double lambda_1 : {1.0, 1.2, 0.85})
    {
      ReactiveFibreParameters prm;
      prm.fibrin.k1 = 0.;                                                  // collagen alone
      prm.rho_T_f = prm.rho_T_c = std::numeric_limits<double>::infinity(); // phi_s = 0.2
      const ReactiveFibreMatrix matrix(prm);
      ReactiveFibrePointState   state;
      matrix.initialize(state);
      const Tensor<2, 3> F =
        make_F({{lambda_1, 0.1, 0., 0., 1. / std::sqrt(lambda_1), 0., 0.05, 0., 1.03}});
      const SymmetricTensor<2, 3> C = right_cauchy_green(F);
      const double                J = dealii::determinant(F);
      const double             dt = 0.7 * collagen_time_scale(prm.collagen_kinetics, 2., 0.2, 1e-8);
      StressResponse<double>   r;
      ReactionResponse<double> out;
      matrix.evaluate(C, 0., 1e-8, dt, state.old, r, out, &state.trial);

      const SphereRule &rule = microsphere_rule();
      const double      lp2 = 1.04 * 1.04, y = lp2 - 1.;
      const double      dW = 0.5 * 1.031 * y * std::exp(6.559 * y * y);
      Tensor<2, 3>      tau; // J sigma
      for (unsigned int b = 0; b < rule.size(); ++b)
        {
          const Tensor<1, 3> n  = F * rule.directions[b] / (F * rule.directions[b]).norm();
          const double       IV = internal::contract(C, rule.M[b]);
          const double       a  = (J - 0.2) * 285. * 5. * IV * 1e-8 / 2.;
          const double       m  = 2. * (1. - std::exp(-a * dt)); // closed-form deposit
          tau += rule.weights[b] * (m / 2.) * 2. * lp2 * dW * dealii::outer_product(n, n);
        }
      const Tensor<2, 3> tau_trial = J * cauchy(F, r.S);
      EXPECT_LT(rel_diff(tau_trial, tau), 1e-13) << "lambda_1 = " << lambda_1;

      matrix.commit(state);
      for (unsigned int hold = 0; hold < 3; ++hold)
        {
          StressResponse<double>   rh;
          ReactionResponse<double> oh;
          matrix.evaluate(C, 0., 0., dt, state.old, rh, oh, &state.trial);
          matrix.commit(state);
          EXPECT_LT(rel_diff(Tensor<2, 3>(J * cauchy(F, rh.S)), tau), 1e-13);
        }
      StressResponse<double> re;
      matrix.collagen().add(C, state.old.collagen, re);
      EXPECT_LT(rel_diff(Tensor<2, 3>(J * cauchy(F, re.S)), tau), 1e-13);
    }
}



// ------------------------------------------------------------------------------------------
// (f) History compression
// ------------------------------------------------------------------------------------------

// Requirement: merging keeps mass and uses the mass-weighted harmonic mean of IV_g; a relative
// difference at or above the tolerance starts a new generation, and tolerance 0 merges nothing
// (1e-15: round-off).
TEST(FibreFamily, MergeRule)
{
  FibreFamilyHistory h;
  h.deposit(0, 0.3, 1.1, 1e-3);
  h.deposit(0, 0.2, 1.1005, 1e-3); // within 1e-3 relative: merged
  ASSERT_EQ(h.generations[0].size(), 1u);
  EXPECT_NEAR(h.generations[0][0].mass, 0.5, 1e-15);
  EXPECT_NEAR(h.generations[0][0].IV, 0.5 / (0.3 / 1.1 + 0.2 / 1.1005), 1e-15);
  h.deposit(0, 0.1, h.generations[0][0].IV * (1. + 1.0001e-3), 1e-3); // just outside
  EXPECT_EQ(h.generations[0].size(), 2u);
  h.deposit(0, 0., 1.5, 1e-3); // no mass: nothing stored
  EXPECT_EQ(h.generations[0].size(), 2u);
  EXPECT_NEAR(h.rho[0], 0.6, 1e-15);

  FibreFamilyHistory k;
  k.deposit(3, 0.1, 1.2, 0.);
  k.deposit(3, 0.1, 1.2, 0.);
  EXPECT_EQ(k.generations[3].size(), 2u);
}



namespace
{
  /**
   * A homogeneous specimen in the paper's scenario A (MODEL.md section 7): strip biaxial
   * extension F = diag(1.25, 1, l), the z faces traction free (S_33 = 0, solved for l by
   * Newton with the consistent tangent). Ground + fibrin + collagen; collagen deposited at
   * prestretch compacts the specimen in z, so the deformation evolves with the history.
   */
  struct Specimen
  {
    NeoHookean              ground{mu_g, lambda_g};
    ReactiveFibreMatrix     matrix;
    ReactiveFibrePointState state;
    double                  l               = 1.;
    unsigned int            max_newton_iter = 0;

    explicit Specimen(const ReactiveFibreParameters &prm)
      : matrix(prm)
    {
      matrix.initialize(state);
    }

    StressResponse<double>
    evaluate(const double lat, const double c_pl, const double c_fb, const double dt)
    {
      const SymmetricTensor<2, 3> C = right_cauchy_green(diag(1.25, 1., lat));
      StressResponse<double>      r;
      ReactionResponse<double>    out;
      ground.add(C, r);
      matrix.evaluate(C, c_pl, c_fb, dt, state.old, r, out, &state.trial);
      return r;
    }

    StressResponse<double>
    step(const double c_pl, const double c_fb, const double dt)
    {
      for (unsigned int it = 0; it < 30; ++it)
        {
          const StressResponse<double> r = evaluate(l, c_pl, c_fb, dt);
          // dS_33/dl = dS_33/dC_33 2 l = CC_3333 l
          const double dl = -r.S[2][2] / (r.CC[2][2][2][2] * l);
          l += dl;
          max_newton_iter = std::max(max_newton_iter, it + 1);
          if (std::abs(dl) < 1e-15)
            break;
        }
      const StressResponse<double> r = evaluate(l, c_pl, c_fb, dt);
      matrix.commit(state);
      return r;
    }
  };
} // namespace



// Requirement (MODEL.md section 3): on a 500-step deposition history with evolving deformation
// (scenario A over 3 tau_c, z-stretch compacting by ~13 %) the default merge tolerance 1e-3
// changes stresses and densities by < 1e-4 relative while storing at least 10x fewer
// generations than tolerance 0 (the predicted stress change is ~13 delta^2 = 1.3e-5, so 1e-4
// leaves a margin), with Newton on S_33 = 0 converging in a few iterations on the way.
TEST(FibreFamily, HistoryCompression500Steps)
{
  ReactiveFibreParameters exact_prm;
  exact_prm.collagen.merge_tolerance = 0.;
  ReactiveFibreParameters merged_prm; // default 1e-3
  ASSERT_EQ(merged_prm.collagen.merge_tolerance, 1e-3);

  Specimen           exact(exact_prm), merged(merged_prm);
  const double       c_pl = 2.5e-3, c_fb = 1e-8;
  const double       tau_c   = collagen_time_scale(exact_prm.collagen_kinetics, 2., 0.2, c_fb);
  const unsigned int n_steps = 500;
  const double       dt      = 3. * tau_c / n_steps;

  // Load with reactions off, then hold while collagen is deposited.
  exact.step(c_pl, c_fb, 0.);
  merged.step(c_pl, c_fb, 0.);
  const double l_start = exact.l;
  double       max_dS = 0., max_dl = 0., max_drho = 0.;
  for (unsigned int s = 1; s <= n_steps; ++s)
    {
      const StressResponse<double> re = exact.step(c_pl, c_fb, dt);
      const StressResponse<double> rm = merged.step(c_pl, c_fb, dt);
      max_dS                          = std::max(max_dS, rel_diff(rm.S, re.S));
      max_dl                          = std::max(max_dl, std::abs(merged.l - exact.l) / exact.l);
      for (unsigned int b = 0; b < n_microsphere_directions; ++b)
        max_drho =
          std::max(max_drho,
                   std::abs(merged.state.old.collagen.rho[b] - exact.state.old.collagen.rho[b]) /
                     exact.state.old.collagen.rho[b]);
    }
  const HistoryMemory me = exact.state.memory(), mm = merged.state.memory();
  const double        ratio = double(me.n_generations) / double(mm.n_generations);
  std::cout << "[ info ] 500 steps over 3 tau_c: z-stretch " << l_start << " -> " << exact.l
            << ", collagen " << exact.state.old.collagen.total_density(microsphere_rule())
            << " ug/mm^3; stored generations " << me.n_generations << " vs " << mm.n_generations
            << " (ratio " << ratio << ", longest list " << mm.max_generations_per_direction
            << "); bytes per point " << me.bytes << " vs " << mm.bytes
            << "; max relative change: stress " << max_dS << ", z-stretch " << max_dl
            << ", density " << max_drho
            << "; Newton iterations <= " << std::max(exact.max_newton_iter, merged.max_newton_iter)
            << std::endl;

  EXPECT_LT(exact.l, 0.9 * l_start);                 // the deformation does evolve
  EXPECT_EQ(me.n_generations, 45u * (1u + n_steps)); // fibrin 1 + collagen 500 per direction
  EXPECT_GE(ratio, 10.);
  EXPECT_LT(max_dS, 1e-4);
  EXPECT_LT(max_drho, 1e-4);
  EXPECT_LT(max_dl, 1e-4);
  EXPECT_LE(std::max(exact.max_newton_iter, merged.max_newton_iter), 8u);
}



// Requirement: commit() after repeated trial evaluations equals commit() after one (Newton
// iterations only overwrite the trial block), and a state that is never committed is unchanged
// (a failed step); exact.
TEST(Kinetics, TrialAndCommit)
{
  const ReactiveFibreMatrix matrix{ReactiveFibreParameters()};
  ReactiveFibrePointState   a, b;
  matrix.initialize(a);
  matrix.initialize(b);
  const SymmetricTensor<2, 3> C1 = right_cauchy_green(diag(1.3, 0.9, 1.0));
  const SymmetricTensor<2, 3> C2 = right_cauchy_green(diag(1.1, 0.95, 1.0));
  StressResponse<double>      r;
  ReactionResponse<double>    out;
  matrix.evaluate(C1, 2.5e-3, 1e-8, 1e5, a.old, r, out, &a.trial); // a discarded iterate
  matrix.evaluate(C2, 2.5e-3, 1e-8, 1e5, a.old, r, out, &a.trial);
  matrix.evaluate(C2, 2.5e-3, 1e-8, 1e5, b.old, r, out, &b.trial);
  const ReactiveFibreHistory before = a.old;
  EXPECT_EQ(before.collagen.memory().n_generations, 0u);
  matrix.commit(a);
  matrix.commit(b);
  for (unsigned int d = 0; d < n_microsphere_directions; ++d)
    {
      EXPECT_EQ(a.old.collagen.rho[d], b.old.collagen.rho[d]);
      EXPECT_EQ(a.old.fibrin.rho[d], b.old.fibrin.rho[d]);
      ASSERT_EQ(a.old.collagen.generations[d].size(), 1u);
      EXPECT_EQ(a.old.collagen.generations[d][0].IV,
                internal::contract(C2, microsphere_rule().M[d]));
    }
  EXPECT_EQ(a.old.phi_s, b.old.phi_s);
  EXPECT_FALSE(a.trial.valid);
}
