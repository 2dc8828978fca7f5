// The material-point driver (thrombosim point): fibrin lysis and collagen deposition against
// the closed forms of MODEL.md section 4, the traction-free condition and the stress against an
// independent evaluation (section 3), the prestretch of held deposits, the time steps of the
// finite-element run, and the command line.

#include <deal.II/base/symmetric_tensor.h>
#include <deal.II/base/tensor.h>

#include <thrombosim/materials/fibre_family.h>
#include <thrombosim/materials/microsphere.h>
#include <thrombosim/materials/neo_hookean.h>
#include <thrombosim/problems/material_point.h>

#include "../test_support.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

using namespace thrombosim;
using namespace thrombosim::testing;
using dealii::SymmetricTensor;
using dealii::Tensor;
namespace fs = std::filesystem;

namespace
{
  constexpr unsigned int n_dir = materials::n_microsphere_directions;

  // Table 1 values (MODEL.md section 6) that the closed forms below use.
  const double mu_g = 0.0038, lambda_g = 0.058, phi_s0 = 0.2;
  const double k0_f = 2.0e-4, c_pl = 2.5e-3; // tau^f = 2e6 s
  const double k0_c = 5.0, M_c = 285., rho0 = 2., c_fb = 1e-8;
  const double k1_c = 1.031, k2_c = 6.559, lp_c = 1.04;

  /** The thrombus material of Table 1 with fibres, and a drained point in strip biaxial. */
  const char *thrombus_point = R"(
subsection Material
  set Solid volume fraction = 0.2
  subsection Ground substance
    set mu = 0.0038
    set lambda = 0.058
  end
end
subsection Thrombus
  set Fibres = true
  set Plasmin concentration = 2.5e-3
  set Fibroblast concentration = 0
  subsection Fibrin
    set True density = inf
  end
  subsection Collagen
    set True density = inf
  end
end
subsection Point
  set Axis x = stretch 1.25
  set Axis y = stretch 1
  set Axis z = stress 0
end
subsection Time
  set End time = 4e6
  set Initial step = 1e5
  set Maximum step = 4e5
  set Growth factor = 1.5
end
)";


  const materials::SphereRule &
  rule()
  {
    return materials::microsphere_rule();
  }

  /** The deformation gradient of output row @p n: diag(lambda_x, lambda_y, lambda_z). */
  Tensor<2, 3>
  diagonal_F(const Table &t, const std::size_t n)
  {
    Tensor<2, 3> F;
    F[0][0] = t.at(n, "lambda_x");
    F[1][1] = t.at(n, "lambda_y");
    F[2][2] = t.at(n, "lambda_z");
    return F;
  }

  /** IV = C : N(x)N = |F N|^2 of direction @p b. */
  double
  squared_stretch(const Tensor<2, 3> &F, const unsigned int b)
  {
    return (F * rule().directions[b]).norm_square();
  }

  /** Wbar'(x) of eq. 10 for collagen, tension only: k1/2 (x - 1) exp(k2 (x - 1)^2). */
  double
  dW_collagen(const double x)
  {
    return x <= 1. ? 0. : 0.5 * k1_c * (x - 1.) * std::exp(k2_c * (x - 1.) * (x - 1.));
  }

  /** Diagonal of the ground substance's S at a diagonal F (neo-Hookean, eq. 8). */
  std::array<double, 3>
  ground_S_diagonal(const Tensor<2, 3> &F)
  {
    const double          lnJ = std::log(F[0][0] * F[1][1] * F[2][2]);
    std::array<double, 3> S;
    for (unsigned int a = 0; a < 3; ++a)
      S[a] = mu_g * (1. - 1. / (F[a][a] * F[a][a])) + lambda_g * lnJ / (F[a][a] * F[a][a]);
    return S;
  }

  double
  max_abs_sigma(const Table &t, const std::size_t n)
  {
    double m = 0.;
    for (const std::string c :
         {"sigma_xx", "sigma_yy", "sigma_zz", "sigma_xy", "sigma_xz", "sigma_yz"})
      m = std::max(m, std::abs(t.at(n, c)));
    return m;
  }
} // namespace



// (a) Requirement: under strip biaxial extension with homogeneous plasmin and no volume effect,
// each direction follows the exact step update rho_{n+1} = rho_n exp(-k0 c IV_{n+1}^gamma dt)
// with IV from the driver's own stretches (gamma = 0, 1, 2); for gamma = 0 this is the closed
// form rho0 exp(-k0 c t) for any step size; for gamma >= 1, where lambda_z drifts as fibrin is
// lost, ln(rho/rho0) lies between -k0 c t IV_max^gamma and -k0 c t IV_min^gamma.
TEST(MaterialPoint, FibrinLysisStripBiaxial)
{
  for (const unsigned int gamma : {0u, 1u, 2u})
    for (const bool coarse : {false, true})
      {
        if (coarse && gamma != 0)
          continue;
        std::vector<std::string> o{"Thrombus/Fibrin/Gamma=" + std::to_string(gamma)};
        if (coarse) // four uniform steps of half a tau^f
          for (const std::string s :
               {"Time/Initial step=1e6", "Time/Maximum step=1e6", "Time/Growth factor=1"})
            o.push_back(s);
        const PointSummary s  = run_point_text(thrombus_point, o);
        const Table       &pt = s.point;
        ASSERT_GE(s.steps, coarse ? 4u : 10u);
        ASSERT_EQ(s.fibrin.rows.size(), s.steps + 1);
        EXPECT_DOUBLE_EQ(pt.at(s.steps, "time"), 4e6);

        // The recursion, accumulated from rho0 (round-off only: 1e-10 is generous).
        std::array<double, n_dir> rho_ref, IV_min, IV_max;
        rho_ref.fill(2.);
        IV_min.fill(std::numeric_limits<double>::infinity());
        IV_max.fill(0.);
        double err_recursion = 0., err_closed = 0., err_bracket = 0., err_frozen = 0.;
        double lz_min = 10., lz_max = 0.;
        for (std::size_t n = 1; n < pt.rows.size(); ++n)
          {
            const double       t  = pt.at(n, "time");
            const double       dt = t - pt.at(n - 1, "time");
            const Tensor<2, 3> F  = diagonal_F(pt, n);
            lz_min                = std::min(lz_min, F[2][2]);
            lz_max                = std::max(lz_max, F[2][2]);
            EXPECT_EQ(pt.at(n, "c_pl"), c_pl);
            EXPECT_EQ(pt.at(n, "phi_s"), phi_s0); // rho_T = inf
            for (unsigned int b = 0; b < n_dir; ++b)
              {
                const double IV  = squared_stretch(F, b);
                const double rho = s.fibrin.rows[n][1 + b];
                IV_min[b]        = std::min(IV_min[b], IV);
                IV_max[b]        = std::max(IV_max[b], IV);
                rho_ref[b] *= std::exp(-k0_f * c_pl * std::pow(IV, gamma) * dt);
                err_recursion = std::max(err_recursion, std::abs(rho / rho_ref[b] - 1.));
                if (gamma == 0)
                  err_closed =
                    std::max(err_closed, std::abs(rho / (2. * std::exp(-k0_f * c_pl * t)) - 1.));
                // The bracket, with a round-off margin of 1e-12 in the logarithm.
                const double L      = std::log(rho / 2.) / (k0_f * c_pl * t);
                const double margin = 1e-12 * std::pow(IV_max[b], gamma);
                err_bracket         = std::max({err_bracket,
                                                -std::pow(IV_max[b], gamma) - L - margin,
                                                L + std::pow(IV_min[b], gamma) - margin,
                                                0.});
                // How far the closed form with the current IV is off (reported only).
                err_frozen =
                  std::max(err_frozen,
                           std::abs(std::log(rho / 2.) + k0_f * c_pl * std::pow(IV, gamma) * t));
                // The instantaneous rate -k0 IV^gamma c rho at the end-of-step state, to
                // round-off of the largest rate possible here (rho <= 2, IV^gamma < 2.5).
                EXPECT_NEAR(s.fibrin_rate.rows[n][1 + b],
                            -k0_f * std::pow(IV, gamma) * c_pl * rho,
                            1e-13 * k0_f * c_pl * 2. * 2.5);
                EXPECT_EQ(s.collagen.rows[n][1 + b], 0.);
              }
            EXPECT_NEAR(pt.at(n, "t_over_tau_f"), t * k0_f * c_pl, 1e-15 * t * k0_f * c_pl);
          }
        std::cout << "gamma = " << gamma << (coarse ? " (4 steps)" : "") << ": " << s.steps
                  << " steps, recursion error " << err_recursion << ", closed form error "
                  << err_closed << ", |ln(rho/rho_frozen-IV closed form)| " << err_frozen
                  << ", lambda_z in [" << lz_min << ", " << lz_max
                  << "], rho_f(2 tau) = " << pt.at(s.steps, "rho_f") << std::endl;
        EXPECT_LT(err_recursion, 1e-10);
        EXPECT_LT(err_closed, 1e-10);
        EXPECT_EQ(err_bracket, 0.);
        // lambda_z does move (the fibrin carries part of the z equilibrium), but little.
        if (gamma > 0)
          {
            EXPECT_GT(lz_max - lz_min, 1e-5);
            EXPECT_LT(lz_max - lz_min, 1e-2);
          }
      }
}



// Requirement: the plasmin concentration is the named solute's initial concentration times
// the Point/Plasmin curve at the end of each step, and lysis follows the step update with it.
TEST(MaterialPoint, ConcentrationFromSoluteAndCurve)
{
  const std::string  text = std::string(thrombus_point) + R"(
subsection Solutes
  set Names = plasmin
  subsection plasmin
    set Initial concentration = 5e-3
    set d0 = 1e-3
  end
end
subsection Thrombus
  set Plasmin solute = plasmin
end
subsection Point
  set Plasmin curve = pl
end
subsection Load curves
  set Curves = pl: 0 1, 1e6 0.5, 3e6 0.25
end
)";
  const PointSummary s    = run_point_text(text);
  const Table       &pt   = s.point;
  // The curve's points are must-points.
  for (const double m : {1e6, 3e6})
    EXPECT_TRUE(
      std::any_of(pt.rows.begin(), pt.rows.end(), [&](const auto &r) { return r[0] == m; }))
      << m;
  std::array<double, n_dir> rho_ref;
  rho_ref.fill(2.);
  double err = 0.;
  for (std::size_t n = 1; n < pt.rows.size(); ++n)
    {
      const double t = pt.at(n, "time"), dt = t - pt.at(n - 1, "time");
      const double f = t <= 1e6 ? 1. - 0.5 * t / 1e6 :
                       t <= 3e6 ? 0.5 - 0.25 * (t - 1e6) / 2e6 :
                                  0.25;
      EXPECT_NEAR(pt.at(n, "c_pl"), 5e-3 * f, 1e-17);
      // The normalised time uses the base concentration (MODEL.md section 4).
      EXPECT_NEAR(pt.at(n, "t_over_tau_f"), t * k0_f * 5e-3, 1e-15 * t * k0_f * 5e-3);
      const Tensor<2, 3> F = diagonal_F(pt, n);
      for (unsigned int b = 0; b < n_dir; ++b)
        {
          rho_ref[b] *= std::exp(-k0_f * 5e-3 * f * squared_stretch(F, b) * dt);
          err = std::max(err, std::abs(s.fibrin.rows[n][1 + b] / rho_ref[b] - 1.));
        }
    }
  EXPECT_LT(err, 1e-10);
}



// (b) Requirement: at a fixed prescribed F without volume effect, collagen follows
// rho^beta = rho0 (1 - exp(-a_beta t)), a_beta = (J - phi_s0) M k0 IV^gamma c / rho0, with rate
// a_beta rho0 exp(-a_beta t), for two step sizes (the update is exact for any step); identical
// deposits merge into one generation per direction.
TEST(MaterialPoint, CollagenDepositionAtFixedF)
{
  const std::string text = std::string(thrombus_point) + R"(
subsection Thrombus
  set Plasmin concentration = 0
  set Fibroblast concentration = 1e-8
end
subsection Point
  set Deformation gradient = 1.1, 0.05, 0, 0, 0.95, 0.02, 0.03, 0, 1.02
end
subsection Time
  set End time = 5e5
  set Initial step = 5e3
  set Maximum step = 5e4
end
)";
  Tensor<2, 3>      F;
  F[0][0] = 1.1, F[0][1] = 0.05, F[1][1] = 0.95, F[1][2] = 0.02, F[2][0] = 0.03, F[2][2] = 1.02;
  const double J     = dealii::determinant(F);
  const double tau_c = rho0 / ((1. - phi_s0) * M_c * k0_c * c_fb);
  for (const unsigned int gamma : {1u, 2u})
    for (const bool coarse : {false, true})
      {
        std::vector<std::string> o{"Thrombus/Collagen/Gamma=" + std::to_string(gamma)};
        if (coarse)
          for (const std::string s :
               {"Time/Initial step=1e5", "Time/Maximum step=1e5", "Time/Growth factor=1"})
            o.push_back(s);
        const PointSummary s   = run_point_text(text, o);
        const Table       &pt  = s.point;
        double             err = 0., err_rate = 0.;
        for (std::size_t n = 0; n < pt.rows.size(); ++n)
          {
            const double t = pt.at(n, "time");
            EXPECT_NEAR(pt.at(n, "J"), J, 1e-15);
            EXPECT_EQ(pt.at(n, "phi_s"), phi_s0);
            EXPECT_NEAR(pt.at(n, "rho_f"), 2., 1e-14); // 2 sum w^beta: round-off of 45 terms
            EXPECT_NEAR(pt.at(n, "t_over_tau_c"), t / tau_c, 1e-15 * t / tau_c);
            double rho_c = 0.;
            for (unsigned int b = 0; b < n_dir; ++b)
              {
                const double a =
                  (J - phi_s0) * M_c * k0_c * std::pow(squared_stretch(F, b), gamma) * c_fb / rho0;
                const double rho = s.collagen.rows[n][1 + b];
                rho_c += rule().weights[b] * rho;
                if (n > 0)
                  {
                    err      = std::max(err, std::abs(rho / (-rho0 * std::expm1(-a * t)) - 1.));
                    err_rate = std::max(err_rate,
                                        std::abs(s.collagen_rate.rows[n][1 + b] /
                                                   (a * rho0 * std::exp(-a * t)) -
                                                 1.));
                  }
                else
                  EXPECT_EQ(rho, 0.);
                EXPECT_EQ(s.fibrin_rate.rows[n][1 + b], 0.);
              }
            EXPECT_NEAR(pt.at(n, "rho_c"), rho_c, 1e-15);
            EXPECT_EQ(pt.at(n, "generations"), n > 0 ? double(n_dir) : 0.);
          }
        std::cout << "gamma = " << gamma << ", " << s.steps << " steps: deposition error " << err
                  << ", rate error " << err_rate << ", rho_c(end) = " << pt.rows.back()[17]
                  << std::endl;
        EXPECT_LT(err, 1e-10);
        EXPECT_LT(err_rate, 1e-10);
        EXPECT_EQ(s.max_generations, 1u);
      }
}



// (c) Requirement: the strip-biaxial mode is traction free in z (sigma_zz = 0 to 1e-10 of the
// largest stress), and the stress columns equal an independent evaluation at the output F of
// ground substance + fibrin (from the per-direction densities) + the active stress T^a b. A
// uniaxial stress (all three axes stress-controlled, one ramped) is met too, with
// lambda_y = lambda_z by the symmetry of the material.
TEST(MaterialPoint, StressMatchesIndependentEvaluation)
{
  // Finite true densities (phi_s changes) and active stress: the full material.
  const std::vector<std::string> o{"Thrombus/Fibrin/True density=1350",
                                   "Thrombus/Collagen/True density=1350",
                                   "Thrombus/Active stress=1.6e-4"};
  const PointSummary             s  = run_point_text(thrombus_point, o);
  const Table                   &pt = s.point;

  const materials::NeoHookean  ground(mu_g, lambda_g);
  const materials::FibreFamily fibrin(materials::FibreFamilyParameters::fibrin());
  double                       err_zz = 0., err_sigma = 0., err_S = 0.;
  for (std::size_t n = 0; n < pt.rows.size(); ++n)
    {
      const Tensor<2, 3>            F = diagonal_F(pt, n);
      const double                  J = dealii::determinant(F);
      const SymmetricTensor<2, 3>   C = dealii::symmetrize(dealii::transpose(F) * F);
      materials::FibreFamilyHistory h;
      for (unsigned int b = 0; b < n_dir; ++b)
        h.generations[b] = {materials::Generation{s.fibrin.rows[n][1 + b], 1.}};
      materials::StressResponse<double> r;
      ground.add(C, r);
      fibrin.add(C, h, r);
      // sigma^a = T^a b, written directly (not through the library's S^a).
      const Tensor<2, 3> sigma =
        (1. / J) * F * Tensor<2, 3>(r.S) * dealii::transpose(F) + 1.6e-4 * F * dealii::transpose(F);
      const double scale = max_abs_sigma(pt, n);
      EXPECT_NEAR(pt.at(n, "J"), J, 1e-15);
      err_zz                  = std::max(err_zz, std::abs(pt.at(n, "sigma_zz")) / scale);
      const char *names[3][3] = {{"sigma_xx", "sigma_xy", "sigma_xz"},
                                 {"sigma_xy", "sigma_yy", "sigma_yz"},
                                 {"sigma_xz", "sigma_yz", "sigma_zz"}};
      for (unsigned int i = 0; i < 3; ++i)
        for (unsigned int j = 0; j < 3; ++j)
          err_sigma = std::max(err_sigma, std::abs(pt.at(n, names[i][j]) - sigma[i][j]) / scale);
      // S = J F^-1 sigma F^-T: diagonal F.
      for (unsigned int a = 0; a < 3; ++a)
        err_S = std::max(err_S,
                         std::abs(pt.at(n, std::string("S_") + "xyz"[a] + "xyz"[a]) -
                                  J * sigma[a][a] / (F[a][a] * F[a][a])) /
                           scale);
    }
  std::cout << "strip biaxial: |sigma_zz|/max|sigma| = " << err_zz << ", sigma error " << err_sigma
            << ", S error " << err_S << std::endl;
  EXPECT_LT(err_zz, 1e-10);
  // The driver evaluates the trial state (rho_n times the step factor), the same numbers as
  // the committed densities used here; the two evaluations differ by round-off only.
  EXPECT_LT(err_sigma, 1e-12);
  EXPECT_LT(err_S, 1e-12);
  // phi_s follows the lost fibrin: phi_s0 + (rho_f - rho_f0) / rho_T^f.
  EXPECT_NEAR(pt.rows.back()[pt.column("phi_s")],
              phi_s0 + (pt.at(s.steps, "rho_f") - 2.) / 1350.,
              1e-14);

  // Uniaxial Cauchy stress along x, ramped, with the other two axes traction free.
  const std::string  uniaxial = std::string(thrombus_point) + R"(
subsection Point
  set Axis x = stress 2e-3 ramp
  set Axis y = stress 0
  set Axis z = stress 0
end
subsection Load curves
  set Curves = ramp: 0 0, 1e6 1
end
)";
  const PointSummary u        = run_point_text(uniaxial, o);
  double             err_u = 0., err_sym = 0.;
  for (std::size_t n = 0; n < u.point.rows.size(); ++n)
    {
      const double t = u.point.at(n, "time"), f = std::min(t / 1e6, 1.);
      // At t = 0 every stress is zero at the solution: the active tension sets the scale.
      const double scale = std::max(max_abs_sigma(u.point, n), 1.6e-4);
      err_u              = std::max({err_u,
                                     std::abs(u.point.at(n, "sigma_xx") - 2e-3 * f) / scale,
                                     std::abs(u.point.at(n, "sigma_yy")) / scale,
                                     std::abs(u.point.at(n, "sigma_zz")) / scale});
      err_sym =
        std::max(err_sym, std::abs(u.point.at(n, "lambda_y") / u.point.at(n, "lambda_z") - 1.));
    }
  std::cout << "uniaxial: stress error " << err_u << ", |lambda_y/lambda_z - 1| = " << err_sym
            << ", lambda_x(end) = " << u.point.rows.back()[3] << std::endl;
  EXPECT_GT(u.point.rows.back()[3], 1.05); // it did stretch
  EXPECT_LT(err_u, 1e-10);
  EXPECT_LT(err_sym, 1e-12);
}



// (e) Requirement: collagen deposited while the point is held at a stretch carries the
// prestretch stress, per direction (rho^beta/rho0) 2 lambda_p^2 Wbar'(lambda_p^2) / IV_g, and,
// after the stretch is changed with deposition off, each direction's stress is that of its
// generation at lambda_p^2 IV / IV_g (closed forms, eq. 10; Active stress 0, no fibrin stress).
TEST(MaterialPoint, HeldDepositionCarriesPrestretchStress)
{
  const double       t1 = 2e5, t2 = 3e5;
  const std::string  text = std::string(thrombus_point) + R"(
subsection Thrombus
  set Plasmin concentration = 0
  set Fibroblast concentration = 1e-8
  subsection Fibrin
    set k1 = 0
  end
end
subsection Point
  # lambda_x = 1.1 up to t1, 1.2 from t2 on; fibroblasts act up to t1.
  set Axis x = stretch 1.2 hold
  set Axis y = stretch 1
  set Axis z = stretch 0.95
  set Fibroblast curve = on
end
subsection Load curves
  set Curves = hold: 0 0.5, 2e5 0.5, 3e5 1; on: 0 1, 2e5 1, 2e5 0
end
subsection Time
  set End time = 4e5
  set Initial step = 2e4
  set Maximum step = 2e4
  set Growth factor = 1
end
)";
  const PointSummary s    = run_point_text(text);
  const Table       &pt   = s.point;
  Tensor<2, 3>       F1;
  F1[0][0] = 1.1, F1[1][1] = 1., F1[2][2] = 0.95;
  const double J1 = dealii::determinant(F1), lp2 = lp_c * lp_c;

  double err = 0., err_rho = 0.;
  bool   changed = false;
  for (std::size_t n = 1; n < pt.rows.size(); ++n)
    {
      const double       t = pt.at(n, "time");
      const Tensor<2, 3> F = diagonal_F(pt, n);
      changed              = changed || t > t2 - 1.;
      std::array<double, 3> S_c{};
      for (unsigned int b = 0; b < n_dir; ++b)
        {
          const double IV_g = squared_stretch(F1, b);
          const double a    = (J1 - phi_s0) * M_c * k0_c * IV_g * c_fb / rho0;
          const double rho  = -rho0 * std::expm1(-a * std::min(t, t1));
          err_rho           = std::max(err_rho, std::abs(s.collagen.rows[n][1 + b] / rho - 1.));
          // Held (t <= t1): x = lambda_p^2 exactly; afterwards lambda_p^2 IV / IV_g.
          const double x = t <= t1 ? lp2 : lp2 * squared_stretch(F, b) / IV_g;
          const double k = rule().weights[b] * rho / rho0 * 2. * dW_collagen(x) * lp2 / IV_g;
          for (unsigned int i = 0; i < 3; ++i)
            S_c[i] += k * rule().directions[b][i] * rule().directions[b][i];
        }
      const std::array<double, 3> S_g = ground_S_diagonal(F);
      const double scale = std::max({std::abs(S_c[0]), std::abs(S_c[1]), std::abs(S_c[2])});
      for (unsigned int i = 0; i < 3; ++i)
        err =
          std::max(err,
                   std::abs(pt.at(n, std::string("S_") + "xyz"[i] + "xyz"[i]) - S_g[i] - S_c[i]) /
                     scale);
      // One generation per direction: every deposit was made at the same IV and merged.
      EXPECT_EQ(pt.at(n, "generations"), double(n_dir));
    }
  EXPECT_TRUE(changed);
  EXPECT_NEAR(pt.rows.back()[3], 1.2, 1e-15);
  std::cout << "held deposition: stress error " << err << ", density error " << err_rho
            << ", S_xx(end) = " << pt.rows.back()[13] << std::endl;
  EXPECT_LT(err, 1e-10);
  EXPECT_LT(err_rho, 1e-10);
}



// Requirement: with deposition continuing while the stretch changes (z traction free, merge
// tolerance 0), the collagen stress is the sum over the generations recovered from the
// tables, each deposited at the IV of its step: sum_g (m_g/rho0) 2 Wbar'(lambda_p^2 IV/IV_g)
// lambda_p^2 / IV_g per direction.
TEST(MaterialPoint, DepositionUnderChangingStretch)
{
  const std::string  text = std::string(thrombus_point) + R"(
subsection Thrombus
  set Plasmin concentration = 0
  set Fibroblast concentration = 1e-8
  set Generation merge tolerance = 0
  subsection Fibrin
    set k1 = 0
  end
end
subsection Point
  set Axis x = stretch 1.2 ramp
end
subsection Load curves
  set Curves = ramp: 0 0, 4e5 1
end
subsection Time
  set End time = 4e5
  set Initial step = 2e4
  set Maximum step = 2e4
  set Growth factor = 1
end
)";
  const PointSummary s    = run_point_text(text);
  const Table       &pt   = s.point;
  const double       lp2  = lp_c * lp_c;
  // The generations of each direction: (mass, IV_g) of each step.
  std::vector<std::array<std::pair<double, double>, n_dir>> gens;
  double                                                    err = 0., err_zz = 0.;
  for (std::size_t n = 1; n < pt.rows.size(); ++n)
    {
      const Tensor<2, 3> F = diagonal_F(pt, n);
      gens.emplace_back();
      for (unsigned int b = 0; b < n_dir; ++b)
        gens.back()[b] = {s.collagen.rows[n][1 + b] - s.collagen.rows[n - 1][1 + b],
                          squared_stretch(F, b)};
      std::array<double, 3> S_c{};
      for (unsigned int b = 0; b < n_dir; ++b)
        {
          double k = 0.;
          for (const auto &g : gens)
            k += g[b].first / rho0 * 2. * dW_collagen(lp2 * squared_stretch(F, b) / g[b].second) *
                 lp2 / g[b].second;
          for (unsigned int i = 0; i < 3; ++i)
            S_c[i] += rule().weights[b] * k * rule().directions[b][i] * rule().directions[b][i];
        }
      const std::array<double, 3> S_g = ground_S_diagonal(F);
      const double scale = std::max({std::abs(S_c[0]), std::abs(S_c[1]), std::abs(S_c[2])});
      for (unsigned int i = 0; i < 3; ++i)
        err =
          std::max(err,
                   std::abs(pt.at(n, std::string("S_") + "xyz"[i] + "xyz"[i]) - S_g[i] - S_c[i]) /
                     scale);
      err_zz = std::max(err_zz, std::abs(pt.at(n, "sigma_zz")) / max_abs_sigma(pt, n));
      EXPECT_EQ(pt.at(n, "generations"), double(n * n_dir));
    }
  std::cout << "deposition under changing stretch: " << s.steps << " steps, stress error " << err
            << ", |sigma_zz|/max|sigma| = " << err_zz << std::endl;
  EXPECT_LT(err, 1e-10);
  EXPECT_LT(err_zz, 1e-10);
  EXPECT_EQ(s.max_generations, s.steps);
}



// Requirement: the driver takes the time steps of a finite-element run of the same Time and
// Load curves sections (must-points, reset and a step that cannot grow: Growth factor 1).
TEST(MaterialPoint, SameStepsAsFiniteElementRun)
{
  const std::string  text = R"(
subsection Mesh
  set Type = box
  set Box size = 1, 1, 1
  set Box subdivisions = 1, 1, 1
end
subsection Material
  subsection Permeability
    set p0 = 1e-3
    set p1 = 0
  end
end
subsection Time
  set End time = 2
  set Initial step = 0.3
  set Maximum step = 0.3
  set Growth factor = 1
  set Must points = 0.5
end
subsection Load curves
  set Curves = c: 0 0, 0.7 1, 1.3 1
end
subsection Boundary conditions
  set Displacement = 0 x 0; 1 x 0; 2 y 0; 3 y 0; 4 z 0
  set Pressure = 5 1e-4 c
  set Fluid pressure = 5 0
end
subsection Point
  set Axis z = stress -1e-4 c
end
)";
  const RunSummary   fe   = run_text(text);
  const PointSummary p    = run_point_text(text);
  ASSERT_EQ(fe.probes.rows.size(), p.point.rows.size());
  for (std::size_t n = 0; n < p.point.rows.size(); ++n)
    EXPECT_EQ(fe.probes.rows[n][0], p.point.rows[n][0]) << n;
  EXPECT_GT(p.point.rows.back()[5], 0.99); // lambda_z: compressed by the pressure
  EXPECT_LT(p.point.rows.back()[5], 1.);
}



// Requirement: the example examples/point/strip_biaxial.prm runs to 3 tau^f after its loading
// second, stays traction free in z, and its fibrin density lies in the bracket of the
// per-direction closed forms with IV frozen at the start (t = 1 s) and at the end of the
// reactions (lambda_z grows monotonically as fibrin is lost, so IV stays between the two).
TEST(MaterialPoint, ExampleRuns)
{
  const PointSummary s =
    run_material_point(quiet_options(source_dir() + "/examples/point/strip_biaxial.prm", false));
  const Table      &pt = s.point;
  const std::size_t n  = pt.rows.size() - 1;
  EXPECT_NEAR(pt.at(n, "t_over_tau_f"), 3., 1e-6);
  std::size_t start = 0;
  while (start < n && pt.at(start, "time") != 1.)
    ++start;
  ASSERT_LT(start, n); // the end of the loading ramp is a must-point
  EXPECT_EQ(pt.at(start, "rho_f"), pt.at(0, "rho_f"));
  double lo = 0., hi = 0.;
  for (unsigned int b = 0; b < n_dir; ++b)
    {
      const double IV_a = squared_stretch(diagonal_F(pt, start), b);
      const double IV_b = squared_stretch(diagonal_F(pt, n), b);
      const double x    = k0_f * c_pl * (pt.at(n, "time") - 1.);
      lo += rule().weights[b] * 2. * std::exp(-x * std::max(IV_a, IV_b));
      hi += rule().weights[b] * 2. * std::exp(-x * std::min(IV_a, IV_b));
    }
  EXPECT_LT(std::abs(pt.at(n, "sigma_zz")), 1e-10 * max_abs_sigma(pt, n));
  EXPECT_GE(pt.at(n, "rho_f"), lo);
  EXPECT_LE(pt.at(n, "rho_f"), hi);
}



// ------------------------------------------------------------------------------------------
// (d) The command line
// ------------------------------------------------------------------------------------------

namespace
{
  fs::path
  scratch(const std::string &name)
  {
    return thrombosim::testing::scratch_directory("point-" + name);
  }

  using Result = thrombosim::testing::CliResult;
  using thrombosim::testing::run_cli;

  std::vector<std::string>
  lines(const std::string &text)
  {
    std::vector<std::string> l;
    std::istringstream       in(text);
    for (std::string s; std::getline(in, s);)
      l.push_back(s);
    return l;
  }

  std::vector<std::string>
  cells(const std::string &line)
  {
    std::vector<std::string> c;
    std::stringstream        in(line);
    for (std::string s; std::getline(in, s, ',');)
      c.push_back(s);
    return c;
  }

  void
  expect_one_line_error(const Result &r, const std::vector<std::string> &words)
  {
    EXPECT_EQ(r.status, 1);
    EXPECT_EQ(lines(r.err).size(), 1u) << r.err;
    for (const auto &w : words)
      EXPECT_NE(r.err.find(w), std::string::npos) << "missing '" << w << "' in: " << r.err;
  }
} // namespace

// Requirement: `thrombosim point` writes point.csv and the four per-direction tables (whose
// comment lines give the microsphere directions of the columns, to 12 digits) and
// parameters.prm, and prints a summary; a malformed Point/Axis entry and an unknown curve each
// exit 1 with one line naming the parameter; a shear modulus of 0 runs.
TEST(MaterialPoint, CommandLine)
{
  const fs::path d = scratch("cli");
  {
    std::ofstream f(d / "case.prm");
    f << thrombus_point << "subsection Time\n  set End time = 1e6\n  set Maximum step = 2e5\nend\n";
  }
  const std::string prm = (d / "case.prm").string();
  const Result      r   = run_cli("point " + prm + " -o " + (d / "out").string(), d);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("thrombosim point:"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(d / "out" / "parameters.prm"));

  const auto point = read_csv_rows((d / "out" / "point.csv").string());
  ASSERT_GT(point.size(), 2u);
  EXPECT_EQ(cells(lines(read_text((d / "out" / "point.csv").string()))[0]).size(), 23u);
  EXPECT_DOUBLE_EQ(point.back()[0], 1e6);
  for (const std::string name : {"fibrin", "collagen", "fibrin_rate", "collagen_rate"})
    {
      const auto l = lines(read_text((d / "out" / ("point_" + name + ".csv")).string()));
      ASSERT_EQ(l.size(), 4 + point.size()) << name;
      double err = 0.;
      for (unsigned int i = 0; i < 3; ++i)
        {
          const auto c = cells(l[i]);
          ASSERT_EQ(c.size(), 1 + n_dir) << l[i];
          EXPECT_EQ(c[0], std::string("# n") + "xyz"[i]);
          for (unsigned int b = 0; b < n_dir; ++b)
            err = std::max(err, std::abs(std::stod(c[1 + b]) - rule().directions[b][i]));
        }
      EXPECT_LT(err, 1e-12) << name; // 12 significant digits of numbers below 1
      const auto header = cells(l[3]);
      ASSERT_EQ(header.size(), 1 + n_dir);
      EXPECT_EQ(header[0], "time");
      EXPECT_EQ(header[1], "d01");
      EXPECT_EQ(header[n_dir], "d45");
      EXPECT_EQ(cells(l.back()).size(), 1 + n_dir);
    }

  expect_one_line_error(run_cli("point " + prm + " --set \"Point/Axis x=strech 1.2\"", d),
                        {"Point/Axis x", "strech"});
  expect_one_line_error(run_cli("point " + prm + " --set \"Point/Axis y=stretch 1.1 nosuch\"", d),
                        {"Point/Axis y", "nosuch"});
  expect_one_line_error(run_cli("point " + prm + " --set \"Point/Plasmin curve=nocurve\"", d),
                        {"Point/Plasmin curve", "nocurve"});
  // mu = 0 is inside its range (issue 25): lambda and the fibres stretched along x determine
  // the two stress-free stretches, and the run ends normally.
  const Result zero =
    run_cli("point " + prm + " --set \"Point/Axis y=stress 0\"" +
              " --set \"Material/Ground substance/mu=0\" -o " + (d / "zero").string(),
            d);
  EXPECT_EQ(zero.status, 0) << zero.err;
  EXPECT_GT(read_csv_rows((d / "zero" / "point.csv").string()).size(), 2u);
}
