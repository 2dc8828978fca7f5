// The thrombus in the finite-element problem: fibres on the microsphere with fibrin lysis and
// collagen deposition at every quadrature point, coupled to the mixture (MODEL.md sections 3
// and 4). Homogeneous one-element cases against the closed forms of the kinetics, balances of
// the solid and fluid volumes, and Newton's convergence with the reactions on.

#include <deal.II/base/multithread_info.h>

#include <thrombosim/materials/microsphere.h>

#include "../test_support.h"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>
#include <tuple>

using namespace thrombosim;
using namespace thrombosim::testing;

namespace
{
  /**
   * A unit cube, one Q2/Q1 cell: symmetry planes x = 0, y = 0, z = 0, x = 1 stretched to
   * @p stretch_x by t = 10 s, y = 1 held (strip), z = 1 traction free and free draining unless
   * @p fix_z. Plasmin(ogen) and fibroblasts held at @p c_pl, @p c_fb; reactions from t = 10 s.
   * The permeability is high (p1 = 1e3) so that the fluid pressure relaxes within a fraction of
   * a second and the cell stays homogeneous to round-off at the steps of the kinetics.
   */
  std::string
  cube(const double       stretch_x,
       const double       c_pl,
       const double       c_fb,
       const bool         fix_z,
       const std::string &extra = "")
  {
    std::ostringstream s;
    s << std::setprecision(17) << R"(
subsection Mesh
  set Type = box
  set Box size = 1, 1, 1
  set Box subdivisions = 1, 1, 1
end
subsection Material
  subsection Permeability
    set p1 = 1e3
  end
end
subsection Solutes
  set Names = pl, fb
  subsection pl
    set d0 = 2.5e-3
    set d1 = 0.5e-4
    set Initial concentration = )"
      << c_pl << R"(
    set Held fixed = true
  end
  subsection fb
    set d0 = 5e-8
    set Initial concentration = )"
      << c_fb << R"(
    set Held fixed = true
  end
end
subsection Thrombus
  set Fibres = true
  set Plasmin solute = pl
  set Fibroblast solute = fb
  set Reactions start = 10
end
subsection Newton
  set Residual tolerance = 1e-11
  set Update tolerance = 1e-12
  set Absolute residual = 1e-18
end
subsection Load curves
  set Curves = ramp: 0 0, 10 1
end
subsection Boundary conditions
  set Displacement = 0 x 0; 2 y 0; 4 z 0; 3 y 0; 1 x )"
      << stretch_x - 1. << " ramp" << (fix_z ? "; 5 z 0" : "") << R"(
  set Fluid pressure = 5 0
end
subsection Output
  set Probes = c: 0.5 0.5 0.5
  set Boundary reports = 5
end
)" << extra;
    return s.str();
  }

  const std::vector<std::string> no_volume_effect = {"Thrombus/Fibrin/True density=inf",
                                                     "Thrombus/Collagen/True density=inf"};

  std::vector<std::string>
  with(std::vector<std::string> a, const std::vector<std::string> &b)
  {
    a.insert(a.end(), b.begin(), b.end());
    return a;
  }

  /** The per-direction table of @p family at the probe. */
  const Table &
  directions(const RunSummary &s, const std::string &family)
  {
    for (const auto &[name, t] : s.direction_tables)
      if (name == "probe_c_" + family + ".csv")
        return t;
    throw std::runtime_error("no direction table for " + family);
  }
} // namespace

// Requirement (issue 4, test 4 in the FE problem): homogeneous fibrin lysis at strip biaxial
// stretch (1.25, 1) with z traction free. With gamma = 0 every direction decays as
// rho_0 exp(-k0 c (t - t0)) for any step; with gamma = 1, 2 each step multiplies it by
// exp(-k0 c IV^gamma dt), IV = C : N(x)N at the end of the step (F = diag(1.25, 1, J/1.25) at
// the probe, the centre quadrature point). Both to 1e-10 relative; the steps double from 1 s.
TEST(ThrombusFE, HomogeneousFibrinLysisPerDirection)
{
  const double                 k0 = 2.0e-4, c = 2.5e-3, t0 = 10.;
  const materials::SphereRule &rule = materials::microsphere_rule();
  for (const unsigned int gamma : {0u, 1u, 2u})
    {
      const RunSummary s = run_text(cube(1.25, c, 0., false),
                                    with(no_volume_effect,
                                         {"Thrombus/Fibrin/Gamma=" + std::to_string(gamma),
                                          "Time/End time=4e6",
                                          "Time/Initial step=1",
                                          "Time/Growth factor=2",
                                          "Time/Maximum step=2e5"}));
      const Table     &f = directions(s, "fibrin");
      ASSERT_EQ(f.rows.size(), s.probes.rows.size());
      double worst = 0., lost = 0.;
      for (std::size_t r = 1; r < f.rows.size(); ++r)
        {
          const double t = f.rows[r][0], t_prev = f.rows[r - 1][0];
          const double dt = std::max(0., t - std::max(t_prev, t0));
          const double lz = s.probes.at(r, "c_J") / 1.25;
          for (unsigned int b = 0; b < rule.size(); ++b)
            {
              const auto  &N  = rule.directions[b];
              const double IV = 1.25 * 1.25 * N[0] * N[0] + N[1] * N[1] + lz * lz * N[2] * N[2];
              const double expected =
                gamma == 0 ? 2. * std::exp(-k0 * c * std::max(0., t - t0)) :
                             f.rows[r - 1][1 + b] * std::exp(-k0 * c * std::pow(IV, gamma) * dt);
              worst = std::max(worst, std::abs(f.rows[r][1 + b] / expected - 1.));
            }
          lost = 1. - s.probes.at(r, "c_rho_f") / 2.;
        }
      std::cout << "gamma = " << gamma << ": " << s.steps << " steps, fibrin lost " << lost
                << ", max relative error per direction " << worst << std::endl;
      EXPECT_GT(lost, 0.8); // t / tau^f = 2: 1 - e^-2 = 0.86 at gamma = 0
      EXPECT_LT(worst, 1e-10);
    }
}

// Requirement (issue 4, test 5 in the FE problem): collagen deposition at a fixed deformation
// F = diag(1.25, 1, 1) without the volume effect: each direction follows
// rho_0 (1 - exp(-a t)), a = (J - phi_s0) M k0 IV^gamma c^fb / rho_0, to 1e-10 for two step
// sequences.
TEST(ThrombusFE, HomogeneousCollagenDepositionPerDirection)
{
  const double c_fb = 1e-8, k0 = 5., M = 285., rho0 = 2., J = 1.25, phi0 = 0.2, t0 = 10.;
  const materials::SphereRule &rule = materials::microsphere_rule();
  for (const auto &[step, growth] : {std::make_pair("5000", "1"), std::make_pair("10", "1.5")})
    {
      const RunSummary s     = run_text(cube(1.25, 0., c_fb, true),
                                    with(no_volume_effect,
                                         {"Time/End time=6e5",
                                              std::string("Time/Initial step=") + step,
                                              std::string("Time/Growth factor=") + growth,
                                              "Time/Maximum step=5e4"}));
      const Table     &d     = directions(s, "collagen");
      double           worst = 0.;
      for (std::size_t r = 1; r < d.rows.size(); ++r)
        for (unsigned int b = 0; b < rule.size(); ++b)
          {
            const auto  &N        = rule.directions[b];
            const double IV       = 1.25 * 1.25 * N[0] * N[0] + N[1] * N[1] + N[2] * N[2];
            const double a        = (J - phi0) * M * k0 * IV * c_fb / rho0;
            const double expected = rho0 * -std::expm1(-a * std::max(0., d.rows[r][0] - t0));
            if (expected > 0.)
              worst = std::max(worst, std::abs(d.rows[r][1 + b] / expected - 1.));
          }
      const double final_rho = s.probes.at(s.probes.rows.size() - 1, "c_rho_c");
      std::cout << "growth " << growth << ": " << s.steps << " steps, final collagen " << final_rho
                << ", max relative error per direction " << worst << std::endl;
      EXPECT_GT(final_rho, 1.5);
      EXPECT_LT(worst, 1e-10);
    }
}

// Requirement: the volume effect of the reactions closes. The solid volume int phi_s dV
// changes by int (drho_f / rho_T^f + drho_c / rho_T^c) dV, and the fluid volume
// int (J - phi_s) dV by minus the time-integrated outflow through the draining face, while
// fibrin is lost and collagen is deposited together (true densities lowered to 20 and 30
// ug/mm^3 so that the volume changes are large). Both to 1e-9 relative.
TEST(ThrombusFE, SolidAndFluidVolumesBalance)
{
  const RunSummary  s      = run_text(cube(1.25, 2.5e-3, 1e-8, false),
                                {"Thrombus/Fibrin/True density=20",
                                       "Thrombus/Collagen/True density=30",
                                       "Material/Permeability/p1=0.91",
                                       "Time/End time=1e6",
                                       "Time/Initial step=1",
                                       "Time/Growth factor=1.5",
                                       "Time/Maximum step=5e4"});
  const std::size_t n      = s.amounts.rows.size() - 1;
  auto              change = [&](const char *c) { return s.amounts.at(n, c) - s.amounts.at(0, c); };
  const double      solid  = change("solid_volume");
  const double      expected_solid = change("fibrin") / 20. + change("collagen") / 30.;
  double            outflow        = 0.;
  for (std::size_t r = 1; r < s.boundaries.rows.size(); ++r)
    outflow +=
      (s.boundaries.at(r, "time") - s.boundaries.at(r - 1, "time")) * s.boundaries.at(r, "b5_Q");
  const double fluid = change("fluid_volume");
  std::cout << "solid volume change " << solid << " (from the masses " << expected_solid
            << "), fluid volume change " << fluid << ", integrated outflow " << outflow
            << ", mixture volume change " << change("mixture_volume") << std::endl;
  EXPECT_GT(std::abs(solid), 1e-3);
  EXPECT_GT(std::abs(fluid), 1e-3);
  EXPECT_LT(std::abs(solid / expected_solid - 1.), 1e-9);
  EXPECT_LT(std::abs((fluid + outflow) / fluid), 1e-9);
  EXPECT_LT(std::abs(change("mixture_volume") - solid - fluid), 1e-12);
}

namespace
{
  /** Newton's residual histories: every pair of iterations in the quadratic range. */
  unsigned int
  check_quadratic(const RunSummary &s, const std::string &what)
  {
    unsigned int checked = 0;
    for (const NewtonHistory &h : s.newton)
      for (std::size_t k = 1; k + 1 < h.residual.size(); ++k)
        {
          double rk = 0., rk1 = 0.;
          for (std::size_t f = 0; f < h.residual[k].size(); ++f)
            {
              rk  = std::max(rk, h.residual[k][f]);
              rk1 = std::max(rk1, h.residual[k + 1][f]);
            }
          if (rk < 1e-2 && rk > 1e-6 && rk1 > 1e-14)
            {
              ++checked;
              EXPECT_GT(std::log(rk1) / std::log(rk), 1.7)
                << what << ", t = " << h.time << " iteration " << k << ": " << rk << " -> " << rk1;
            }
        }
    return checked;
  }
} // namespace

// Requirement (issue 4, test 8): a full FE run with reactions converges quadratically, on one
// element (homogeneous solutes) and on a small mesh where plasmin(ogen) and fibroblasts enter
// through z = 0 and the rates are raised so that fibres change within a step (every coupling
// of the reactions to u, p and c is active).
TEST(ThrombusFE, NewtonConvergesQuadraticallyWithReactions)
{
  const RunSummary   one   = run_text(cube(1.25, 2.5e-3, 1e-8, false),
                                  {"Thrombus/Fibrin/Rate constant=0.2",
                                       "Thrombus/Collagen/Rate constant=500",
                                       "Thrombus/Fibrin/True density=20",
                                       "Thrombus/Collagen/True density=30",
                                       "Material/Permeability/p1=0.91",
                                       "Time/End time=3000",
                                       "Time/Initial step=100",
                                       "Time/Maximum step=100",
                                       "Time/Growth factor=1"});
  const unsigned int n1    = check_quadratic(one, "one element");
  const std::string  mesh  = R"(
subsection Mesh
  set Type = box
  set Box size = 1, 1, 1
  set Box subdivisions = 2, 2, 2
  set Distortion = 0.15
end
subsection Solutes
  set Names = pl, fb
  subsection pl
    set d0 = 2.5e-3
    set d1 = 0.5e-4
  end
  subsection fb
    set d0 = 5e-4
  end
end
subsection Thrombus
  set Fibres = true
  set Plasmin solute = pl
  set Fibroblast solute = fb
  set Reactions start = 10
  subsection Fibrin
    set Rate constant = 0.2
    set Gamma = 2
    set True density = 20
  end
  subsection Collagen
    set Rate constant = 500
    set True density = 30
  end
end
subsection Time
  set End time = 1000
  set Initial step = 50
  set Maximum step = 50
  set Growth factor = 1
end
subsection Load curves
  set Curves = ramp: 0 0, 10 1
end
subsection Boundary conditions
  set Displacement = 0 x 0; 2 y 0; 4 z 0; 3 y 0; 1 x 0.25 ramp
  set Fluid pressure = 5 0
  set Concentration = 4 pl 2.5e-3; 4 fb 1e-8
end
)";
  const RunSummary   small = run_text(mesh);
  const unsigned int n2    = check_quadratic(small, "2x2x2 mesh");
  const std::size_t  last  = small.amounts.rows.size() - 1;
  const double fibrin_lost = 1. - small.amounts.at(last, "fibrin") / small.amounts.at(0, "fibrin");
  const double collagen    = small.amounts.at(last, "collagen");
  std::cout << "quadratic convergence checked on " << n1 << " (one element) and " << n2
            << " (2x2x2) iteration pairs; " << small.newton_iterations << " iterations in "
            << small.steps << " steps; the small mesh lost " << fibrin_lost
            << " of its fibrin and gained " << collagen << " ug of collagen" << std::endl;
  EXPECT_GT(fibrin_lost, 0.05); // the reactions did act
  EXPECT_GT(collagen, 0.05);
  EXPECT_GT(n1, 2u);
  EXPECT_GT(n2, 2u);
  EXPECT_EQ(small.failed_steps, 0u);
}

// Requirement (issue 14, threaded assembly): the cells are assembled by several threads
// (deal.II's WorkStream, one scratch per thread) and added to the matrix and residual in cell
// order, so that two threads give the one-thread run bit for bit: every probe, amount and
// boundary value, and every Newton residual. A distorted 4 x 4 x 2 mesh with fibres reacting
// and solutes entering (32 cells: several chunks of WorkStream's 8 cells).
TEST(ThrombusFE, TwoThreadsGiveTheOneThreadAnswer)
{
  const std::string text = R"(
subsection Mesh
  set Type = box
  set Box size = 1, 1, 0.5
  set Box subdivisions = 4, 4, 2
  set Distortion = 0.15
end
subsection Solutes
  set Names = pl, fb
  subsection pl
    set d0 = 2.5e-3
    set d1 = 0.5e-4
  end
  subsection fb
    set d0 = 5e-4
  end
end
subsection Thrombus
  set Fibres = true
  set Plasmin solute = pl
  set Fibroblast solute = fb
  set Reactions start = 10
  subsection Fibrin
    set Rate constant = 0.2
    set True density = 20
  end
  subsection Collagen
    set Rate constant = 500
    set True density = 30
  end
end
subsection Time
  set End time = 200
  set Initial step = 50
  set Maximum step = 50
  set Growth factor = 1
end
subsection Load curves
  set Curves = ramp: 0 0, 10 1
end
subsection Boundary conditions
  set Displacement = 0 x 0; 2 y 0; 4 z 0; 3 y 0; 1 x 0.2 ramp
  set Fluid pressure = 5 0
  set Concentration = 4 pl 2.5e-3; 4 fb 1e-8
end
subsection Output
  set Probes = a: 0.3 0.4 0.2; b: 0.9 0.1 0.45
  set Boundary reports = 1
end
)";
  dealii::MultithreadInfo::set_thread_limit(1);
  const RunSummary one = run_text(text);
  dealii::MultithreadInfo::set_thread_limit(2);
  ASSERT_EQ(dealii::MultithreadInfo::n_threads(), 2u);
  const RunSummary two = run_text(text);
  dealii::MultithreadInfo::set_thread_limit(1);
  for (const auto &[a, b, name] : {std::make_tuple(&one.probes, &two.probes, "probes"),
                                   std::make_tuple(&one.amounts, &two.amounts, "amounts"),
                                   std::make_tuple(&one.boundaries, &two.boundaries, "boundaries")})
    {
      ASSERT_EQ(a->rows.size(), b->rows.size()) << name;
      for (std::size_t r = 0; r < a->rows.size(); ++r)
        for (std::size_t c = 0; c < a->rows[r].size(); ++c)
          EXPECT_EQ(a->rows[r][c], b->rows[r][c]) << name << " row " << r << " column " << c;
    }
  ASSERT_EQ(one.newton.size(), two.newton.size());
  for (std::size_t k = 0; k < one.newton.size(); ++k)
    {
      EXPECT_EQ(one.newton[k].residual, two.newton[k].residual) << "step " << k;
      EXPECT_EQ(one.newton[k].update, two.newton[k].update) << "step " << k;
    }
  EXPECT_GT(one.amounts.at(one.amounts.rows.size() - 1, "collagen"), 0.); // reactions acted
}
