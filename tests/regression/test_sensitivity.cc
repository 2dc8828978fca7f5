// The paper's sensitivity study (section 3.4, MODEL.md sections 7 and 8) on the parameter files
// of examples/sensitivity: every qualitative statement of MODEL.md section 8 about it, asserted
// on computed data, and scenario A on the finite-element mesh against the material-point
// driver. Reduced where the statement allows it (shorter runs, coarser steps, fewer cells).

#include <thrombosim/materials/microsphere.h>
#include <thrombosim/problems/material_point.h>

#include "../test_support.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <iostream>
#include <string>
#include <vector>

using namespace thrombosim;
using namespace thrombosim::testing;

namespace
{
  std::string
  example(const std::string &name)
  {
    return source_dir() + "/examples/sensitivity/" + name;
  }

  PointSummary
  point(const std::string &file, const std::vector<std::string> &overrides)
  {
    return run_material_point(quiet_options(example(file), false, overrides));
  }

  RunSummary
  fe(const std::string &file, const std::vector<std::string> &overrides)
  {
    return run(quiet_options(example(file), false, overrides));
  }

  /** The column of the microsphere direction closest to axis @p a (the rule contains e_a). */
  std::string
  axis_column(const unsigned int a)
  {
    const materials::SphereRule &rule = materials::microsphere_rule();
    for (unsigned int b = 0; b < rule.size(); ++b)
      if (std::abs(std::abs(rule.directions[b][a]) - 1.) < 1e-12)
        return (b < 9 ? "d0" : "d") + std::to_string(b + 1);
    throw std::runtime_error("no axis direction in the rule");
  }

  /** Linear interpolation of column @p c of @p t at time-like column @p x = @p x0. */
  double
  at(const Table &t, const std::string &x, const double x0, const std::string &c)
  {
    for (std::size_t r = 1; r < t.rows.size(); ++r)
      if (t.at(r, x) >= x0)
        {
          const double xa = t.at(r - 1, x), xb = t.at(r, x);
          const double s = (x0 - xa) / (xb - xa);
          return (1. - s) * t.at(r - 1, c) + s * t.at(r, c);
        }
    throw std::runtime_error("time beyond the table");
  }

  /** First time (column @p x) after @p after at which a - b changes sign, or -1. */
  double
  crossing(const Table &a, const Table &b, const std::string &x, const std::string &c, double after)
  {
    double prev = 0.;
    for (std::size_t r = 0; r < a.rows.size() && r < b.rows.size(); ++r)
      {
        if (a.at(r, x) <= after)
          continue;
        const double d = a.at(r, c) - b.at(r, c);
        if (prev != 0. && d * prev < 0.)
          {
            const double s = prev / (prev - d);
            return a.at(r - 1, x) + s * (a.at(r, x) - a.at(r - 1, x));
          }
        prev = d;
      }
    return -1.;
  }
} // namespace

// MODEL.md section 8: "larger gamma speeds degradation and deposition in stretched directions
// (IV > 1) and, for the totals, early on; in compressed directions (IV < 1) larger gamma slows
// them, so the totals for different gamma cross later (fibrin: gamma = 1 vs 0 at ~3.15 tau^f;
// collagen at ~1.7 tau^c)". Scenario A, material point (homogeneous), gamma = 0, 1, 2.
TEST(Sensitivity, GammaOrderingAndCrossings)
{
  const std::string x = axis_column(0), z = axis_column(2);
  for (const bool fibrin : {true, false})
    {
      const std::string file  = fibrin ? "A_fibrin.prm" : "A_collagen.prm";
      const std::string gamma = fibrin ? "Thrombus/Fibrin/Gamma=" : "Thrombus/Collagen/Gamma=";
      const std::string tau   = fibrin ? "t_over_tau_f" : "t_over_tau_c";
      const std::string rho   = fibrin ? "rho_f" : "rho_c";
      std::vector<PointSummary> s;
      for (const unsigned int g : {0u, 1u, 2u})
        s.push_back(point(file, {gamma + std::to_string(g)}));
      const Table &d0 = fibrin ? s[0].fibrin : s[0].collagen;
      const Table &d1 = fibrin ? s[1].fibrin : s[1].collagen;
      const Table &d2 = fibrin ? s[2].fibrin : s[2].collagen;
      // Faster = lower fibrin, higher collagen.
      const double sign    = fibrin ? -1. : 1.;
      unsigned int checked = 0;
      for (std::size_t r = 2; r < d0.rows.size(); ++r)
        {
          // Stretched direction x (IV = 1.25^2): larger gamma faster, at every time.
          EXPECT_GT(sign * (d1.at(r, x) - d0.at(r, x)), 0.) << file << " row " << r;
          EXPECT_GT(sign * (d2.at(r, x) - d1.at(r, x)), 0.) << file << " row " << r;
          // Compressed direction z (IV = lambda_z^2 < 1): larger gamma slower.
          EXPECT_LT(sign * (d1.at(r, z) - d0.at(r, z)), 0.) << file << " row " << r;
          EXPECT_LT(sign * (d2.at(r, z) - d1.at(r, z)), 0.) << file << " row " << r;
          ++checked;
        }
      EXPECT_GT(checked, 50u);
      // Totals early on (t = 0.25 tau): larger gamma faster.
      const double early[3] = {at(s[0].point, tau, 0.25, rho),
                               at(s[1].point, tau, 0.25, rho),
                               at(s[2].point, tau, 0.25, rho)};
      EXPECT_GT(sign * (early[1] - early[0]), 0.) << file;
      EXPECT_GT(sign * (early[2] - early[1]), 0.) << file;
      // ... and the totals cross later.
      const double c10 = crossing(s[1].point, s[0].point, tau, rho, 0.05);
      const double c21 = crossing(s[2].point, s[1].point, tau, rho, 0.05);
      std::cout << (fibrin ? "fibrin" : "collagen") << ": totals at t/tau = 0.25: " << early[0]
                << ", " << early[1] << ", " << early[2]
                << " (gamma 0, 1, 2); gamma 1 crosses 0 at t/tau = " << c10 << " (paper "
                << (fibrin ? 3.15 : 1.7) << "), gamma 2 crosses 1 at " << c21 << std::endl;
      EXPECT_GT(c10, 0.5) << file;
      EXPECT_GT(c21, 0.5) << file;
    }
}

// MODEL.md section 8: "At gamma = 1 both are fastest in the first principal stretch direction
// and slowest in the third." Principal stretches x (1.25) > y (1) > z (lambda_z < 1).
TEST(Sensitivity, DirectionOrderingFollowsPrincipalStretches)
{
  const std::string  x = axis_column(0), y = axis_column(1), z = axis_column(2);
  const PointSummary f = point("A_fibrin.prm", {});
  const PointSummary c = point("A_collagen.prm", {});
  for (std::size_t r = 2; r < f.fibrin.rows.size(); ++r)
    {
      EXPECT_LT(f.fibrin.at(r, x), f.fibrin.at(r, y)) << r; // x degrades fastest
      EXPECT_LT(f.fibrin.at(r, y), f.fibrin.at(r, z)) << r;
      EXPECT_LT(f.point.at(r, "lambda_z"), 1.) << r; // z is the third principal direction
    }
  for (std::size_t r = 2; r < c.collagen.rows.size(); ++r)
    {
      EXPECT_GT(c.collagen.at(r, x), c.collagen.at(r, y)) << r; // x deposits fastest
      EXPECT_GT(c.collagen.at(r, y), c.collagen.at(r, z)) << r;
      EXPECT_LT(c.point.at(r, "lambda_z"), 1.) << r;
    }
  const std::size_t n = f.fibrin.rows.size() / 5;
  std::cout << "fibrin at t/tau^f = " << f.point.at(n, "t_over_tau_f") << ": x "
            << f.fibrin.at(n, x) << ", y " << f.fibrin.at(n, y) << ", z " << f.fibrin.at(n, z)
            << "; collagen at t/tau^c = " << c.point.at(n, "t_over_tau_c") << ": x "
            << c.collagen.at(n, x) << ", y " << c.collagen.at(n, y) << ", z " << c.collagen.at(n, z)
            << std::endl;
}

// MODEL.md section 8: "degradation lowers stress; deposition raises it overall (end above
// start, more so with larger lambda_p^c), though not monotonically in time (a peak, then a
// slight decline as the cube compacts in z)".
TEST(Sensitivity, StressUnderDegradationAndDeposition)
{
  for (const unsigned int g : {0u, 1u, 2u})
    {
      const PointSummary s = point("A_fibrin.prm", {"Thrombus/Fibrin/Gamma=" + std::to_string(g)});
      const Table       &t = s.point;
      // From the end of the ramp (row 1, t = 10 s) the stress only falls.
      for (std::size_t r = 2; r < t.rows.size(); ++r)
        EXPECT_LT(t.at(r, "sigma_xx"), t.at(r - 1, "sigma_xx")) << "gamma " << g << " row " << r;
      std::cout << "degradation, gamma " << g << ": sigma_xx " << t.at(1, "sigma_xx") << " -> "
                << t.at(t.rows.size() - 1, "sigma_xx") << " MPa" << std::endl;
    }
  double previous_end = -1.;
  for (const char *lp : {"1.00", "1.02", "1.04", "1.06"})
    {
      const PointSummary s =
        point("A_collagen.prm", {std::string("Thrombus/Collagen/Prestretch=") + lp});
      const Table      &t    = s.point;
      const std::size_t n    = t.rows.size() - 1;
      std::size_t       peak = 1;
      for (std::size_t r = 1; r <= n; ++r)
        if (t.at(r, "sigma_xx") > t.at(peak, "sigma_xx"))
          peak = r;
      std::cout << "deposition, lambda_p^c = " << lp << ": sigma_xx " << t.at(1, "sigma_xx")
                << " -> peak " << t.at(peak, "sigma_xx")
                << " at t/tau^c = " << t.at(peak, "t_over_tau_c") << " -> end "
                << t.at(n, "sigma_xx") << " MPa" << std::endl;
      if (std::string(lp) == "1.00")
        {
          // Deposited stress-free into a held configuration: nothing changes (closed form).
          for (std::size_t r = 2; r <= n; ++r)
            EXPECT_NEAR(t.at(r, "sigma_xx"), t.at(1, "sigma_xx"), 1e-12 * t.at(1, "sigma_xx"));
          previous_end = t.at(n, "sigma_xx");
          continue;
        }
      EXPECT_GT(t.at(n, "sigma_xx"), t.at(1, "sigma_xx")) << lp; // end above start
      EXPECT_GT(t.at(n, "sigma_xx"), previous_end) << lp;        // more with larger lambda_p
      previous_end = t.at(n, "sigma_xx");
      // A peak inside the run, then a decline. With lambda_p = 1.06 the peak comes later
      // than the 5.7 tau^c of the run: run it longer.
      if (std::string(lp) == "1.06")
        {
          const PointSummary l =
            point("A_collagen.prm",
                  {std::string("Thrombus/Collagen/Prestretch=") + lp, "Time/End time=3e6"});
          const Table      &u = l.point;
          const std::size_t m = u.rows.size() - 1;
          peak                = 1;
          for (std::size_t r = 1; r <= m; ++r)
            if (u.at(r, "sigma_xx") > u.at(peak, "sigma_xx"))
              peak = r;
          std::cout << "  over 17 tau^c: peak " << u.at(peak, "sigma_xx")
                    << " at t/tau^c = " << u.at(peak, "t_over_tau_c") << ", end "
                    << u.at(m, "sigma_xx") << std::endl;
          EXPECT_LT(peak, m) << lp;
          EXPECT_LT(u.at(m, "sigma_xx"), u.at(peak, "sigma_xx")) << lp;
          continue;
        }
      EXPECT_LT(peak, n) << lp;
      EXPECT_GT(peak, 1u) << lp;
      EXPECT_LT(t.at(n, "sigma_xx"), t.at(peak, "sigma_xx")) << lp;
    }
}

// MODEL.md section 5 and 8: in scenario A (lambda_x, lambda_y prescribed) d_zz = d0 + d1 J^-2
// b_zz = d0 + d1 / (lambda_x lambda_y)^2 does not change as collagen compacts the cube in z;
// under the isochoric law d = d0 I + d1 J^-2/3 b it falls. Scenario C (strip biaxial
// pressure): d_zz of the printed law rises as fibrin is lost, more with a larger pressure.
// Computed in the finite-element problem (probe column pl_dzz), on the one-element mesh.
TEST(Sensitivity, PlasminDiffusivityUnderCompactionAndPressure)
{
  const std::vector<std::string> reduced = {"Mesh/Box subdivisions=1, 1, 1",
                                            "Time/End time=4e5",
                                            "Time/Initial step=2e4",
                                            "Time/Maximum step=2e4"};
  auto                           with    = [&](std::vector<std::string> extra) {
    extra.insert(extra.begin(), reduced.begin(), reduced.end());
    return extra;
  };
  const RunSummary  printed  = fe("A_collagen.prm", with({}));
  const RunSummary  iso      = fe("A_collagen.prm", with({"Solutes/pl/Diffusivity law=isochoric"}));
  const std::size_t n        = printed.probes.rows.size() - 1;
  const double      d_start  = printed.probes.at(1, "centre_pl_dzz");
  double            d_spread = 0.;
  for (std::size_t r = 1; r <= n; ++r)
    d_spread = std::max(d_spread, std::abs(printed.probes.at(r, "centre_pl_dzz") - d_start));
  const double lz_start = 1. + 2. * printed.probes.at(1, "centre_uz");
  const double lz_end   = 1. + 2. * printed.probes.at(n, "centre_uz");
  std::cout << "scenario A, collagen: lambda_z " << lz_start << " -> " << lz_end
            << "; printed law d_zz " << d_start << " (max change " << d_spread
            << "); isochoric d_zz " << iso.probes.at(1, "centre_pl_dzz") << " -> "
            << iso.probes.at(n, "centre_pl_dzz") << std::endl;
  EXPECT_LT(lz_end, lz_start - 1e-3); // the cube compacts in z
  EXPECT_LT(d_spread, 1e-12 * d_start);
  for (std::size_t r = 2; r <= n; ++r)
    EXPECT_LT(iso.probes.at(r, "centre_pl_dzz"), iso.probes.at(r - 1, "centre_pl_dzz")) << r;

  const std::vector<std::string> reduced_c     = {"Mesh/Box subdivisions=1, 1, 1",
                                                  "Time/End time=4e6",
                                                  "Time/Initial step=2e5",
                                                  "Time/Maximum step=2e5"};
  double                         previous_rise = 0.;
  for (const char *P : {"5e-4", "1e-3", "2e-3"})
    {
      std::vector<std::string> o = reduced_c;
      o.push_back(std::string("Boundary conditions/Pressure=1 ") + P + " ramp");
      const RunSummary  s = fe("C_pressure.prm", o);
      const Table      &t = s.probes;
      const std::size_t m = t.rows.size() - 1;
      for (std::size_t r = 2; r <= m; ++r)
        EXPECT_GT(t.at(r, "centre_pl_dzz"), t.at(r - 1, "centre_pl_dzz")) << P << " row " << r;
      const double rise = t.at(m, "centre_pl_dzz") - t.at(1, "centre_pl_dzz");
      std::cout << "scenario C, P = " << P << " MPa: d_zz " << t.at(1, "centre_pl_dzz") << " -> "
                << t.at(m, "centre_pl_dzz") << " mm^2/s, lambda_z "
                << 1. + 2. * t.at(1, "centre_uz") << " -> " << 1. + 2. * t.at(m, "centre_uz")
                << std::endl;
      EXPECT_GT(rise, previous_rise) << P;
      previous_rise = rise;
    }
}

// MODEL.md section 8: "transport through z = 0 delays degradation and deposition at z = 1"
// (scenario B, the finite-element problem on a column of cells).
TEST(Sensitivity, TransportDelaysTheFarFace)
{
  const RunSummary f =
    fe("B_fibrin.prm",
       {"Mesh/Box subdivisions=1, 1, 8", "Time/End time=2e6", "Time/Maximum step=1e5"});
  const RunSummary c =
    fe("B_collagen.prm",
       {"Mesh/Box subdivisions=1, 1, 8", "Time/End time=4e5", "Time/Maximum step=2e4"});
  for (std::size_t r = 2; r < f.probes.rows.size(); ++r)
    {
      EXPECT_LT(f.probes.at(r, "z0_rho_f"), f.probes.at(r, "z05_rho_f")) << r;
      EXPECT_LT(f.probes.at(r, "z05_rho_f"), f.probes.at(r, "z1_rho_f")) << r;
    }
  for (std::size_t r = 2; r < c.probes.rows.size(); ++r)
    {
      EXPECT_GT(c.probes.at(r, "z0_rho_c"), c.probes.at(r, "z025_rho_c")) << r;
      EXPECT_GE(c.probes.at(r, "z025_rho_c"), c.probes.at(r, "z1_rho_c")) << r;
    }
  const std::size_t nf = f.probes.rows.size() - 1, nc = c.probes.rows.size() - 1;
  std::cout << "scenario B at t = " << f.probes.at(nf, "time") << " s: fibrin z=0 "
            << f.probes.at(nf, "z0_rho_f") << ", z=1 " << f.probes.at(nf, "z1_rho_f")
            << "; at t = " << c.probes.at(nc, "time") << " s: collagen z=0 "
            << c.probes.at(nc, "z0_rho_c") << ", z=0.25 " << c.probes.at(nc, "z025_rho_c")
            << ", z=1 " << c.probes.at(nc, "z1_rho_c") << std::endl;
}

// Issue 5, test 2: scenario A on the finite-element mesh (2 x 2 x 2 cells, fluid flow, free
// draining through z = 1) equals the material-point driver (homogeneous and drained) to 1e-5
// relative at the same time steps: densities, phi_s, lambda_z and sigma_xx (from the reaction
// on x = 1 over the current face area lambda_y lambda_z).
// Two physical differences remain, and the test separates them from the discretisation:
// - the first step is the 10 s stretch ramp, shorter than the consolidation time
//   t_c = L^2/(k H) ~ 15 s, so the mesh is not drained there (lambda_z differs by ~1e-2, as it
//   must); backward Euler damps that transient by 1/(1 + dt/t_c) per step. The comparison
//   starts at the third step (the second is printed).
// - while the fibres change, the mesh drains with a lag ~ t_c/tau: collagen compacts the cube
//   fastest at the start, where lambda_z lags the drained value by ~1e-5 with Table 1's
//   p1 = 0.91. That lag is proportional to 1/p1: the collagen case is compared at p1 = 91
//   (1e-5 asserted) and the ratio of the lags at p1 = 0.91 and 91 is asserted to be ~100.
TEST(Sensitivity, FiniteElementsEqualMaterialPointInScenarioA)
{
  auto compare = [](const std::string &file, const std::vector<std::string> &o) {
    const RunSummary   m = fe(file, o);
    const PointSummary p = point(file, o);
    EXPECT_EQ(m.probes.rows.size(), p.point.rows.size()) << file;
    std::array<double, 5> worst{};
    double                scale_sigma = 0., second_step = 0.;
    for (std::size_t r = 1; r < p.point.rows.size(); ++r)
      scale_sigma = std::max(scale_sigma, std::abs(p.point.at(r, "sigma_xx")));
    for (std::size_t r = 2; r < p.point.rows.size() && r < m.probes.rows.size(); ++r)
      {
        EXPECT_NEAR(m.probes.at(r, "time"), p.point.at(r, "time"), 1e-9 * p.point.at(r, "time"));
        const double lz     = 1. + 2. * m.probes.at(r, "centre_uz");
        const double sx     = m.boundaries.at(r, "b1_Fx") / lz; // face 1 x 1, lambda_y = 1
        const double rel[5] = {
          std::abs(m.probes.at(r, "centre_rho_f") - p.point.at(r, "rho_f")) / 2.,
          std::abs(m.probes.at(r, "centre_rho_c") - p.point.at(r, "rho_c")) / 2.,
          std::abs(m.probes.at(r, "centre_phi_s") / p.point.at(r, "phi_s") - 1.),
          std::abs(lz / p.point.at(r, "lambda_z") - 1.),
          std::abs(sx - p.point.at(r, "sigma_xx")) / scale_sigma};
        for (unsigned int k = 0; k < 5; ++k)
          if (r == 2)
            second_step = std::max(second_step, rel[k]);
          else
            worst[k] = std::max(worst[k], rel[k]);
      }
    std::cout << file << (o.size() > 1 ? " (" + o[1] + ")" : std::string()) << ": " << p.steps
              << " steps; max relative differences FE vs point: rho_f " << worst[0] << ", rho_c "
              << worst[1] << ", phi_s " << worst[2] << ", lambda_z " << worst[3] << ", sigma_xx "
              << worst[4] << " (second step, relaxing from the ramp: " << second_step << ")"
              << std::endl;
    return worst;
  };
  const auto f = compare("A_fibrin.prm", {"Time/End time=2e6"});
  for (unsigned int k = 0; k < 5; ++k)
    EXPECT_LT(f[k], 1e-5) << "fibrin, quantity " << k;
  const auto c_table = compare("A_collagen.prm", {"Time/End time=2e5"});
  const auto c_fast =
    compare("A_collagen.prm", {"Time/End time=2e5", "Material/Permeability/p1=91"});
  for (unsigned int k = 0; k < 5; ++k)
    EXPECT_LT(c_fast[k], 1e-5) << "collagen, quantity " << k;
  const double ratio = c_table[3] / c_fast[3];
  std::cout << "drainage lag of lambda_z at p1 = 0.91 over p1 = 91: " << ratio << std::endl;
  EXPECT_GT(ratio, 50.);
  EXPECT_LT(ratio, 200.);
}
