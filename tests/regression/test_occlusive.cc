// The occlusive venous thrombus (examples/thrombus, MODEL.md sections 7 and 8) on a coarse
// mesh with one-day steps: the stages equilibrate with the reactions off, and every statement
// of MODEL.md section 8 about the thrombus is checked on the computed fields. Where the model
// does not show a statement of the paper, the test asserts what it shows (doc/thrombus.md).
#include <thrombosim/base/exceptions.h>
#include <thrombosim/materials/microsphere.h>
#include <thrombosim/thrombosim.h>

#include "../test_support.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>

using namespace thrombosim;
using namespace thrombosim::testing;

namespace
{
  constexpr double day      = 86400.;
  constexpr double c_blood  = 2.5e-3;   // nmol/mm^3, Table 1
  constexpr double c_wall   = 1e-8;     // nmol/mm^3, Table 1
  constexpr double c0_pl    = 1.875e-4; // nmol/mm^3, Table 1
  constexpr double rho0     = 2.;       // ug/mm^3
  constexpr double p_b      = 1.333e-3; // MPa
  constexpr double RthetaPh = 8.314e-6 * 310.;

  std::vector<std::string>
  coarse()
  {
    return {"Mesh/Vessel/Thrombus radial cells=4",
            "Mesh/Vessel/Wall radial cells=1",
            "Mesh/Vessel/Thrombus axial cells=4",
            "Mesh/Vessel/Wall axial cells=2",
            "Time/Maximum step=86400",
            "Output/Probes=axis: 0 0; mid: 0.3 0; near_wall: 0.55 0; loc3: 0.57 0; "
            "blood: 0.3 2; end: 0.3 1.9"};
  }

  /** One run of the coarse thrombus, shared by the tests. */
  const RunSummary &
  thrombus()
  {
    static std::unique_ptr<RunSummary> s;
    if (!s)
      s = std::make_unique<RunSummary>(
        run(quiet_options(source_dir() + "/examples/thrombus/thrombus.prm", false, coarse())));
    return *s;
  }

  std::size_t
  row_at(const Table &t, const double time)
  {
    std::size_t best = 0;
    for (std::size_t i = 0; i < t.rows.size(); ++i)
      if (std::abs(t.rows[i][0] - time) < std::abs(t.rows[best][0] - time))
        best = i;
    EXPECT_NEAR(t.rows[best][0], time, 1e-6 * std::max(1., std::abs(time)));
    return best;
  }

  double
  probe(const double time, const std::string &column)
  {
    const Table &t = thrombus().probes;
    return t.at(row_at(t, time), column);
  }
} // namespace

// Requirement: each stage before day 0 equilibrates (the pore pressure decays to the bath's,
// p-tilde = -R theta Phi sum c* = 0 while no solute is in the bath, to 1e-6 of p_b from a peak
// above 1e-3 p_b), the perfusion sets c^pl = c0^pl at constant fluid pressure, and no reaction
// acts in the stages (rho_f stays rho_0 to round-off, no collagen).
TEST(OcclusiveThrombus, StagesEquilibrateWithoutReactions)
{
  const Table &t    = thrombus().probes;
  double       peak = 0.;
  for (const auto &r : t.rows)
    if (r[0] < -2100. + 1e-6)
      peak = std::max(peak, std::abs(r[t.column("axis_p")]));
  // The consolidation time is ~70 s and each stage lasts 2000 s: the pressure has gone.
  EXPECT_GT(peak, 1e-3 * p_b);
  for (const double end : {-2100., -100.})
    for (const char *c : {"axis_p", "mid_p", "near_wall_p", "end_p"})
      EXPECT_LT(std::abs(probe(end, c)), 1e-6 * p_b) << c << " at t = " << end;
  for (const char *pnt : {"axis", "near_wall", "end"})
    {
      const std::string p = pnt;
      // Set at constant fluid pressure; in its 100 s the pores exchange a little with the
      // bath, which holds no plasmin(ogen) yet (osmotic pressures ~ R theta c0 = 5e-7 MPa).
      EXPECT_NEAR(probe(0., p + "_pl") / c0_pl, 1., 1e-4);
      EXPECT_LE(std::abs(probe(0., p + "_p")), RthetaPh * c0_pl * (1. + 1e-9));
      // no lysis, no deposition before day 0
      EXPECT_NEAR(probe(0., p + "_rho_f"), rho0, 1e-13);
      EXPECT_NEAR(probe(0., p + "_rho_c"), 0., 1e-15);
      EXPECT_NEAR(probe(-100., p + "_pl"), 0., 1e-15);
    }
}

// Requirement (MODEL.md section 8): plasmin(ogen) from the blood fills the thrombus; the
// 3-h gradient is as small as the scale estimate L^2/d ~ 26 min says (the paper's visible
// gradient at 3 h is not reproduced with Table 1's d^pl; reported in doc/thrombus.md).
TEST(OcclusiveThrombus, PlasminFillsTheThrombus)
{
  const double deficit_3h = 1. - probe(0.125 * day, "axis_pl") / c_blood;
  std::cout << "plasmin(ogen) deficit at the centre after 3 h: " << deficit_3h << '\n';
  EXPECT_GE(deficit_3h, 0.);
  EXPECT_LT(deficit_3h, 1e-3);
  for (const char *c : {"axis_pl", "mid_pl", "near_wall_pl", "end_pl"})
    EXPECT_NEAR(probe(7. * day, c) / c_blood, 1., 1e-6) << c;
}

// Requirement (MODEL.md section 8): (myo)fibroblasts entering from the wall (c^fb = 1e-8 there
// from day 7: an input, like c^fb = 0 on the blood surfaces, so neither is asserted here) are
// at day 14 mostly near the wall, by day 28 substantially inside, by day 56 everywhere but near
// the blood surfaces: 0.1 mm inside the blood surface less than half the mid-plane's (measured
// 0.23 of it at day 56).
TEST(OcclusiveThrombus, FibroblastsInvadeFromTheWall)
{
  const double wall14 = probe(14. * day, "near_wall_fb"), axis14 = probe(14. * day, "axis_fb");
  EXPECT_GT(wall14, 5. * axis14);
  EXPECT_GT(probe(14. * day, "mid_fb"), axis14);
  EXPECT_GT(probe(28. * day, "axis_fb"), 0.4 * c_wall);
  EXPECT_GT(probe(56. * day, "axis_fb"), 0.8 * c_wall);
  EXPECT_LT(probe(56. * day, "end_fb"), 0.5 * probe(56. * day, "mid_fb"));
}

// Requirement (MODEL.md section 8): fibrin falls nearly homogeneously toward 0 at 56 days,
// at the rate of its time scale tau^f = 1/(k0^f c^pl) = 23 days at blood plasmin(ogen)
// (gamma = 1, so compaction (IV < 1) slows it a little).
TEST(OcclusiveThrombus, FibrinFallsHomogeneously)
{
  const double tau_f = 1. / (2.0e-4 * c_blood);
  for (const double d : {14., 28., 56.})
    {
      std::vector<double> v;
      for (const char *c : {"axis_rho_f", "mid_rho_f", "near_wall_rho_f", "end_rho_f"})
        v.push_back(probe(d * day, c));
      const double lo = *std::min_element(v.begin(), v.end());
      const double hi = *std::max_element(v.begin(), v.end());
      EXPECT_LT((hi - lo) / lo, 0.15) << "day " << d;
      // Never faster than at IV = 1 from day 0 with c^pl = c_blood throughout.
      EXPECT_GE(lo, rho0 * std::exp(-d * day / tau_f) * (1. - 1e-3)) << "day " << d;
    }
  EXPECT_LT(probe(56. * day, "mid_rho_f"), 0.15 * rho0);
}

// Requirement (MODEL.md section 8): collagen follows the fibroblasts: a radial gradient at 14
// days, mostly gone by 28 days and gone at 56. The model keeps part of it at 28 days (the paper:
// gone; doc/thrombus.md): the near-wall probe's excess over the axis falls below a fifth of its
// day-14 value (measured 0.12) but stays above 5 % of rho_0 (measured 9.9 % here, 8.2 % on the
// default mesh; the mesh study's difference at day 28 is 1.5 % of rho_0 at most); at 56 days it
// is below 1e-3 rho_0 (measured 1e-5). Halving the fibroblasts' d0 gives 0.64 at 28 days and
// 1.2e-3 rho_0 at 56; four times d0 leaves 0.2 % of rho_0 at 28 days.
TEST(OcclusiveThrombus, CollagenFollowsTheFibroblasts)
{
  const auto gradient = [](const double d) {
    return probe(d * day, "near_wall_rho_c") - probe(d * day, "axis_rho_c");
  };
  EXPECT_GT(probe(14. * day, "near_wall_rho_c"), 3. * probe(14. * day, "axis_rho_c"));
  std::cout << "collagen, near the wall minus the axis: " << gradient(14.) << " (day 14), "
            << gradient(28.) << " (day 28), " << gradient(56.) << " (day 56)\n";
  EXPECT_LT(gradient(28.), 0.2 * gradient(14.));
  EXPECT_GT(gradient(28.), 0.05 * rho0);
  EXPECT_LT(std::abs(gradient(56.)), 1e-3 * rho0);
  EXPECT_NEAR(probe(56. * day, "axis_rho_c"), rho0, 0.02 * rho0);
}

// Requirement (MODEL.md section 8): at 14 days near the wall collagen lies axially and
// circumferentially more than radially. In the axisymmetric embedding the microsphere's
// components are (r, z, theta).
TEST(OcclusiveThrombus, CollagenAnisotropyNearTheWall)
{
  const auto &rule = materials::microsphere_rule();
  const auto  axis = [&](const unsigned int a) {
    unsigned int best = 0;
    for (unsigned int b = 0; b < rule.directions.size(); ++b)
      if (std::abs(rule.directions[b][a]) > std::abs(rule.directions[best][a]))
        best = b;
    return best;
  };
  const Table *t = nullptr;
  for (const auto &[name, table] : thrombus().direction_tables)
    if (name == "probe_loc3_collagen.csv")
      t = &table;
  ASSERT_NE(t, nullptr);
  const auto  &row    = t->rows[row_at(*t, 14. * day)];
  const double radial = row[1 + axis(0)], axial = row[1 + axis(1)], hoop = row[1 + axis(2)];
  std::cout << "collagen at loc3, day 14: radial " << radial << ", axial " << axial
            << ", circumferential " << hoop << '\n';
  EXPECT_GT(axial, radial);
  EXPECT_GT(hoop, radial);
}

// Requirement (MODEL.md section 8): blood pressure and platelet contraction compact the ends
// early; fibrin loss softens the thrombus, a slight displacement rise by day 7; from day 14
// collagen deposition compacts the whole thrombus.
TEST(OcclusiveThrombus, Compaction)
{
  // At day 0 the thrombus end is compacted, the mid-plane hardly.
  EXPECT_LT(probe(0., "end_J"), 0.99);
  EXPECT_GT(probe(0., "axis_J"), probe(0., "end_J"));
  EXPECT_LT(probe(0., "blood_uz"), 0.);
  // The blood surface moves in further by day 7 as fibrin is lost: measured 2.0 % of its u_z,
  // 8e-5 with the lysis off (Thrombus/Fibrin/Rate constant = 0: what the stages leave to
  // settle); slight, against the 57 % more by day 14.
  const double rise = probe(7. * day, "blood_uz") / probe(0., "blood_uz") - 1.;
  std::cout << "blood surface u_z, day 0 to day 7: " << probe(0., "blood_uz") << " -> "
            << probe(7. * day, "blood_uz") << " mm (" << 100. * rise << " %)\n";
  EXPECT_GT(rise, 5e-3);
  EXPECT_LT(rise, 5e-2);
  // The volume falls from day 14 on, and by more than 5 % by day 56; the mid-plane compacts.
  const Table &a     = thrombus().amounts;
  const double v0    = a.at(row_at(a, 0.), "mixture_volume");
  double       v_old = a.at(row_at(a, 14. * day), "mixture_volume");
  EXPECT_LT(v_old, v0);
  for (const auto &r : a.rows)
    if (r[0] > 14. * day)
      {
        EXPECT_LE(r[a.column("mixture_volume")], v_old * (1. + 1e-9)) << "t = " << r[0];
        v_old = r[a.column("mixture_volume")];
      }
  EXPECT_LT(a.at(row_at(a, 56. * day), "mixture_volume"), 0.95 * v0);
  EXPECT_LT(probe(56. * day, "axis_J"), probe(7. * day, "axis_J") - 0.02);
}

// Requirement (issue 11 item 5, in small): the 3D quarter segment (thrombus_3d.prm) is the
// axisymmetric problem, its mechanics included. Both on 4 + 1 radial cells (uniform: the 3D
// core is 2 x 2 cells, the quarter circle 4 chords) and 2 + 1 axial cells, with the same steps,
// integrator and reaction rule (backward Euler from 60 s growing by 1.5, as both files had it
// when the tolerances were measured; thrombus.prm's default is BDF2 since issue 27), to day 8.
// Compared, after the stages (day 0) and at day 7: the thrombus's volume change; at r = 0, 0.3 and
// 0.55 mm on the mid-plane and at z = 1.5 mm the radial and axial displacement and J; c^pl at 3 h,
// rho_f at day 7, and the fibroblasts near the wall at day 8, a day after they enter. Each
// tolerance is 2-3 times the largest difference measured between the two on these meshes (the 3D
// chords hold 2.6 % less cross-section than the circle; doc/thrombus.md, "Axisymmetric and 3D
// quarter"): volume change 3.7e-5, u_z 6.9e-4 mm (3.5 % of u_z at r = 0.3), u_r 1.9e-4 mm,
// J 8.7e-4, c^pl 2.2e-7 c_blood, rho_f 9.8e-5, c^fb 1.8e-11 (0.2 % of the wall's). Breaking the 3D
// run alone (THROMBOSIM_BREAK_3D: the wall prestretch 1.7 -> 1, mu x 10, the half length 2 -> 1.6)
// moves the volume change by 2e-3, 3e-3 and 2e-4 and u_z at r = 0.3 by 4e-3 to 2e-2 mm.
TEST(OcclusiveThrombus, ThreeDQuarterIsTheAxisymmetricProblem)
{
  const std::vector<std::string> sets = {"Mesh/Vessel/Thrombus radial cells=4",
                                         "Mesh/Vessel/Grading=1",
                                         "Mesh/Vessel/Wall radial cells=1",
                                         "Mesh/Vessel/Thrombus axial cells=2",
                                         "Mesh/Vessel/Wall axial cells=1",
                                         "Time/Maximum step=43200",
                                         "Time/Integrator=backward Euler",
                                         "Time/Initial step=60",
                                         "Time/Growth factor=1.5",
                                         "Thrombus/Reaction integration=trapezoidal",
                                         "Time/End time=691200"};
  auto                           s2 = sets, s3 = sets;
  s2.push_back("Output/Probes=a: 0 0; b: 0.3 0; c: 0.55 0; d: 0 1.5; e: 0.3 1.5; f: 0.55 1.5");
  s3.push_back(
    "Output/Probes=a: 0 0 0; b: 0.3 0 0; c: 0.55 0 0; d: 0 0 1.5; e: 0.3 0 1.5; f: 0.55 0 1.5");
  // A test-only switch: an override of the 3D run alone, to watch this test fail.
  if (const char *b = std::getenv("THROMBOSIM_BREAK_3D"))
    s3.push_back(b);
  const RunSummary r2 =
    run(quiet_options(source_dir() + "/examples/thrombus/thrombus.prm", false, s2));
  const RunSummary r3 =
    run(quiet_options(source_dir() + "/examples/thrombus/thrombus_3d.prm", false, s3));
  const Table &p2 = r2.probes, &p3 = r3.probes, &a2 = r2.amounts, &a3 = r3.amounts;
  const auto   volume_change = [](const Table &a, const std::size_t i) {
    return a.at(i, "mixture_volume") / a.at(0, "mixture_volume") - 1.;
  };
  double worst_v = 0., worst_uz = 0., worst_ur = 0., worst_J = 0.;
  for (const double t : {0., 7. * day})
    {
      const std::size_t i2 = row_at(p2, t), i3 = row_at(p3, t);
      const double      dv =
        std::abs(volume_change(a2, row_at(a2, t)) - volume_change(a3, row_at(a3, t)));
      worst_v = std::max(worst_v, dv);
      EXPECT_LT(dv, 1e-4) << "volume change, day " << t / day;
      for (const std::string p : {"a", "b", "c", "d", "e", "f"})
        {
          const double dr = std::abs(p2.at(i2, p + "_ur") - p3.at(i3, p + "_ux"));
          const double dz = std::abs(p2.at(i2, p + "_uz") - p3.at(i3, p + "_uz"));
          const double dJ = std::abs(p2.at(i2, p + "_J") - p3.at(i3, p + "_J"));
          worst_ur        = std::max(worst_ur, dr);
          worst_uz        = std::max(worst_uz, dz);
          worst_J         = std::max(worst_J, dJ);
          EXPECT_LT(dr, 4e-4) << "u_r at " << p << ", day " << t / day;
          EXPECT_LT(dz, 1.5e-3) << "u_z at " << p << ", day " << t / day;
          EXPECT_LT(dJ, 2e-3) << "J at " << p << ", day " << t / day;
        }
    }
  double worst_pl = 0., worst_rho = 0.;
  for (const std::string p : {"a", "b", "c", "d", "e", "f"})
    {
      const std::size_t h2 = row_at(p2, day / 8.), h3 = row_at(p3, day / 8.);
      const std::size_t w2 = row_at(p2, 7. * day), w3 = row_at(p3, 7. * day);
      const double      dpl  = std::abs(p2.at(h2, p + "_pl") - p3.at(h3, p + "_pl"));
      const double      drho = std::abs(p2.at(w2, p + "_rho_f") - p3.at(w3, p + "_rho_f"));
      worst_pl               = std::max(worst_pl, dpl / c_blood);
      worst_rho              = std::max(worst_rho, drho);
      EXPECT_LT(dpl, 5e-7 * c_blood) << p << " at 3 h";
      EXPECT_LT(drho, 2e-4) << p << " at day 7";
    }
  // day 8: the fibroblasts near the wall, a day after they enter
  const std::size_t e2 = row_at(p2, 691200.), e3 = row_at(p3, 691200.);
  double            worst_fb = 0.;
  for (const std::string p : {"c", "f"})
    {
      EXPECT_GT(p2.at(e2, p + "_fb"), 0.5 * c_wall) << p;
      const double dfb = std::abs(p2.at(e2, p + "_fb") - p3.at(e3, p + "_fb"));
      worst_fb         = std::max(worst_fb, dfb);
      EXPECT_LT(dfb, 5e-3 * c_wall) << p << " at day 8";
    }
  std::cout << "3D quarter against axisymmetric, largest differences: volume change " << worst_v
            << ", u_r " << worst_ur << " mm, u_z " << worst_uz << " mm, J " << worst_J
            << ", c^pl at 3 h " << worst_pl << " of the blood's, rho_f at day 7 " << worst_rho
            << ", c^fb at day 8 " << worst_fb << '\n';
}
