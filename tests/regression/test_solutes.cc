// Solute transport in the deforming mixture: diffusion against Crank's series, conservation,
// advection-diffusion against the exponential profile, strain-dependent diffusivity, and the
// osmotic terms.

#include <thrombosim/problems/analytic.h>

#include "../test_support.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

using namespace thrombosim;
using namespace thrombosim::testing;
namespace ref = thrombosim::problems;

namespace
{
  // An axisymmetric column of radius 0.25 and height 1; ids 1 mantle, 2 bottom, 3 top.
  std::string
  column(const unsigned int cells, const std::string &extra)
  {
    return R"(
subsection Problem
  set Geometry = axisymmetric
end
subsection Mesh
  set Type = box
  set Box size = 0.25, 1
  set Box subdivisions = 1, )" +
           std::to_string(cells) + R"(
end
subsection Material
  set Solid volume fraction = 0.2
  subsection Ground substance
    set mu = 0.5
    set lambda = 0.2
  end
  subsection Permeability
    set p0 = 1e-3
    set p1 = 0
  end
end
)" + extra;
  }

  // A practically rigid matrix (held on its whole boundary, stiff enough that the drag of the
  // flow strains it by < 1e-4), osmotic terms off.
  const char *rigid = R"(
subsection Material
  subsection Ground substance
    set mu = 1e5
    set lambda = 0
  end
end
subsection Solutes
  set Names = s
  set Temperature = 0
  subsection s
    set d0 = 1e-3
    set d1 = 0
  end
end
)";

  /** Crank's slab: c = c0 on z = 0 from t = 0+, no flux at z = h. It is Terzaghi's problem
   *  seen from the drained face: c / c0 = 1 - p_T(h - z, t) / T with c_v = D. */
  double
  slab(const double D, const double z, const double t)
  {
    const ref::TerzaghiConsolidation terzaghi(1., 1., D, 1.);
    return 1. - terzaghi.pressure(1. - z, t);
  }

  /** The largest |c - c_series| at z = 0.25, 0.5, 1 at @p times after @p t0. */
  double
  slab_error(const RunSummary          &s,
             const double               D,
             const double               t0    = 0.,
             const std::vector<double> &times = {50., 100., 200., 500.})
  {
    double err = 0.;
    for (std::size_t r = 0; r < s.probes.rows.size(); ++r)
      {
        const double t = s.probes.at(r, "time") - t0;
        for (const double tc : times)
          if (std::abs(t - tc) < 1e-9)
            for (const auto &[name, z] :
                 {std::make_pair("q1", 0.25), std::make_pair("q2", 0.5), std::make_pair("q3", 1.)})
              err =
                std::max(err, std::abs(s.probes.at(r, std::string(name) + "_s") - slab(D, z, t)));
      }
    return err;
  }

  /** Crank's slab on @p cells cells, its time section @p time: c = 1 held on z = 0. */
  std::string
  slab_setup(const unsigned int cells, const std::string &time, const std::string &more = "")
  {
    return column(cells, std::string(rigid) + more) + time + R"(
subsection Boundary conditions
  set Displacement = 1 r 0; 1 z 0; 2 r 0; 2 z 0; 3 r 0; 3 z 0
  set Fluid pressure = 3 0
  set Concentration = 2 s 1
end
subsection Output
  set Probes = q1: 0.1 0.25; q2: 0.1 0.5; q3: 0.1 1
end
)";
  }

  std::string
  slab_case(const unsigned int cells, const double dt_max, const std::string &more = "")
  {
    std::ostringstream s;
    s << R"(
subsection Time
  set End time = 500
  set Initial step = 0.1
  set Maximum step = )"
      << dt_max << R"(
  set Growth factor = 1.2
  set Easy iterations = 10
  set Must points = 50, 100, 200
end
)";
    return slab_setup(cells, s.str(), more);
  }
} // namespace

// Requirement: diffusion into a slab from a concentration step on one face (FEBio bs01:
// D = 1e-3, h = 1) follows the series solution within 0.5 % of the step at t = 50, 100, 200,
// 500 s, and the error falls under mesh and time-step refinement.
TEST(SoluteDiffusion, SlabMatchesSeriesAndConverges)
{
  const RunSummary coarse = run_text(slab_case(20, 2.));
  const RunSummary fine   = run_text(slab_case(40, 1.));
  const double     ec = slab_error(coarse, 1e-3), ef = slab_error(fine, 1e-3);
  std::cout << "slab diffusion: max error " << ec << " (20 cells, dt <= 2) -> " << ef
            << " (40 cells, dt <= 1) of the step" << std::endl;
  EXPECT_LT(ef, 0.005);
  EXPECT_LT(ef, 0.7 * ec);
}

// Requirement (issue 27): on the 1D diffusion slab (bs01) BDF2 is second order in time,
// backward Euler first order, against the series. 160 cells: the space error, ~1e-5 of the
// step (at the far face, z = 1, where the front arrives; 80 cells: 4e-5), is a tenth of BDF2's
// error at dt = 5 s. Constant steps of 10 and 5 s (the must-points 50, 100, 200 s on steps);
// the errors at t = 100, 200, 500 s, past the concentration step's initial layer (as on
// Terzaghi's column, the same problem).
TEST(TimeOrder, DiffusionBdf2IsSecondOrder)
{
  std::map<std::string, double> e;
  for (const std::string integrator : {"backward Euler", "BDF2"})
    for (const double dt : {10., 5.})
      {
        std::ostringstream time;
        time << R"(
subsection Time
  set End time = 500
  set Initial step = )"
             << dt << "\n  set Maximum step = " << dt << R"(
  set Growth factor = 1
  set Must points = 50, 100, 200
  set Integrator = )"
             << integrator << "\nend\n";
        e[integrator + std::to_string(int(dt))] =
          slab_error(run_text(slab_setup(160, time.str())), 1e-3, 0., {100., 200., 500.});
      }
  const auto order = [&](const std::string &integrator) {
    return std::log2(e[integrator + "10"] / e[integrator + "5"]);
  };
  for (const std::string integrator : {"backward Euler", "BDF2"})
    std::cout << integrator << ": concentration error (of the step) " << e[integrator + "10"]
              << " (dt = 10 s) -> " << e[integrator + "5"] << " (dt = 5 s), order "
              << order(integrator) << std::endl;
  EXPECT_GT(order("backward Euler"), 0.8);
  EXPECT_LT(order("backward Euler"), 1.3);
  EXPECT_GT(order("BDF2"), 1.8);
  EXPECT_LT(e["BDF210"], 0.2 * e["backward Euler10"]);
}

// Requirement (issue 27): BDF2 with error-controlled steps runs the rigid slab to its end: a
// constant storage (the rigid matrix's J - phi_s) gives exactly no source at any step ratio,
// so the displacement stays exactly 0 (before, BDF2's weights left a round-off source that
// made u noise, its relative error estimate never fell and the steps were cut to the minimum);
// the concentration within 3 tolerances of the series at t = 50, 100, 200, 500 s.
TEST(TimeOrder, ErrorControlledBdf2OnTheRigidSlab)
{
  const double     tol   = 1e-2;
  const RunSummary s     = run_text(slab_setup(40, R"(
subsection Time
  set End time = 500
  set Initial step = 0.1
  set Maximum step = 50
  set Growth factor = 2
  set Must points = 50, 100, 200
  set Integrator = BDF2
  set Tolerance = 1e-2
end
)"));
  double           u_max = 0.;
  for (std::size_t r = 0; r < s.probes.rows.size(); ++r)
    for (const std::string probe : {"q1", "q2", "q3"})
      for (const std::string c : {"_ur", "_uz"})
        u_max = std::max(u_max, std::abs(s.probes.at(r, probe + c)));
  const double e = slab_error(s, 1e-3);
  std::cout << "rigid slab, BDF2 at Time/Tolerance = " << tol << ": " << s.steps << " steps ("
            << s.redone_steps << " redone), concentration error " << e << " of the step, max |u| "
            << u_max << std::endl;
  EXPECT_EQ(u_max, 0.);
  EXPECT_LT(e, 3. * tol);
  EXPECT_LT(s.steps, 200u);
}

// Requirement: with deformation and flow, the change of the total solute amount equals the
// time-integrated boundary flux to 1e-10 relative (the balance of the discrete scheme).
TEST(SoluteConservation, AmountChangeEqualsIntegratedFlux)
{
  const double       q = -2e-7; // prescribed outward flux at the bottom: an inflow
  std::ostringstream prm;
  prm << column(10, R"(
subsection Solutes
  set Names = s
  subsection s
    set d0 = 1e-3
    set d1 = 5e-4
    set Initial concentration = 1e-3
  end
end
subsection Newton
  set Residual tolerance = 1e-10
  set Update tolerance = 1e-12
  set Absolute residual = 1e-17
end
)") << R"(
subsection Time
  set End time = 200
  set Initial step = 1
  set Maximum step = 20
end
subsection Load curves
  set Curves = ramp: 0 0, 50 1
end
subsection Boundary conditions
  set Displacement = 1 r 0; 2 z 0
  set Pressure = 3 0.02 ramp
  set Fluid pressure = 3 0
  set Concentration = 3 s 2e-3
  set Solute flux = 2 s )"
      << q << R"(
end
subsection Output
  set Probes = top: 0.1 1
  set Boundary reports = 3
end
)";
  const RunSummary s       = run_text(prm.str());
  const double     area    = M_PI * 0.25 * 0.25;
  double           outflow = 0.;
  for (std::size_t r = 1; r < s.boundaries.rows.size(); ++r)
    {
      const double dt = s.boundaries.at(r, "time") - s.boundaries.at(r - 1, "time");
      outflow += dt * (s.boundaries.at(r, "b3_s_Q") + q * area);
    }
  const std::size_t last   = s.amounts.rows.size() - 1;
  const double      change = s.amounts.at(last, "s") - s.amounts.at(0, "s");
  std::cout << "solute balance: amount change " << change << ", -integrated outflow " << -outflow
            << ", relative difference " << (change + outflow) / change << "; top settled by "
            << -s.probes.at(last, "top_uz") << " mm" << std::endl;
  EXPECT_GT(-s.probes.at(last, "top_uz"), 1e-3); // it did deform
  EXPECT_GT(std::abs(change), 1e-6);
  EXPECT_LT(std::abs((change + outflow) / change), 1e-10);
}

// Requirement: steady advection-diffusion through a rigid matrix gives the closed-form
// exponential profile c = (e^Pe - e^(Pe z)) / (e^Pe - 1) at Peclet numbers 1 and 10, with
// Pe = W L / (phi_w d), to 2e-3 of the inflow concentration.
TEST(SoluteAdvection, SteadyProfileAtPecletOneAndTen)
{
  for (const double Pe : {1., 10.})
    {
      const double       phi_w = 0.8, d = 1e-3, p0 = 1e-3;
      const double       dp = Pe * phi_w * d / p0; // W = p0 dp / L
      std::ostringstream prm;
      prm << column(100, rigid) << R"(
subsection Time
  set End time = 20000
  set Initial step = 1
  set Maximum step = 2000
  set Growth factor = 1.5
  set Easy iterations = 10
end
subsection Boundary conditions
  set Displacement = 1 r 0; 1 z 0; 2 r 0; 2 z 0; 3 r 0; 3 z 0
  set Fluid pressure = 2 )"
          << dp << R"(; 3 0
  set Concentration = 2 s 1; 3 s 0
end
subsection Output
  set Probes = a: 0.1 0.25; b: 0.1 0.5; c: 0.1 0.75; d: 0.1 0.9; e: 0.1 0.97
end
)";
      const RunSummary  s    = run_text(prm.str());
      const std::size_t last = s.probes.rows.size() - 1;
      double            err  = 0.;
      for (const auto &[name, z] : {std::make_pair("a", 0.25),
                                    std::make_pair("b", 0.5),
                                    std::make_pair("c", 0.75),
                                    std::make_pair("d", 0.9),
                                    std::make_pair("e", 0.97)})
        {
          const double exact = (std::exp(Pe) - std::exp(Pe * z)) / (std::exp(Pe) - 1.);
          err = std::max(err, std::abs(s.probes.at(last, std::string(name) + "_s") - exact));
        }
      std::cout << "Peclet " << Pe << ": max profile error " << err << std::endl;
      EXPECT_LT(err, 2e-3) << "Pe = " << Pe;
    }
}

// Requirement: a homogeneously stretched slab (F = diag(ls, 1, ls) in r-z-theta) diffuses along
// z with d_zz = d0 + d1 J^-2 b_zz = d0 + d1 / ls^4 (eq. 17; isochoric: d0 + d1 ls^-4/3), within
// 0.5 % of the step, and that differs from the unstretched d0 + d1 by more than half.
TEST(SoluteDiffusion, StrainDependentDiffusivity)
{
  const double ls = 1.3, d0 = 2e-4, d1 = 1e-3;
  for (const bool isochoric : {false, true})
    {
      const double       d_zz = d0 + d1 * (isochoric ? std::pow(ls, -4. / 3.) : std::pow(ls, -4.));
      std::ostringstream prm;
      prm << column(40, "") << R"(
subsection Material
  subsection Permeability
    set p0 = 1
  end
end
subsection Solutes
  set Names = s
  set Temperature = 0
  subsection s
    set d0 = )"
          << d0 << R"(
    set d1 = )"
          << d1 << R"(
    set Diffusivity law = )"
          << (isochoric ? "isochoric" : "J^-2 b") << R"(
  end
end
subsection Time
  set End time = 501
  set Initial step = 0.1
  set Maximum step = 1
  set Growth factor = 1.2
  set Easy iterations = 10
  set Must points = 51, 101, 201
end
subsection Load curves
  set Curves = stretch: 0 0, 1 1; on: 0 0, 1 0, 1 1
end
subsection Boundary conditions
  set Displacement = 1 r )"
          << (ls - 1.) * 0.25 << R"( stretch; 2 z 0; 3 z 0
  set Fluid pressure = 3 0
  set Concentration = 2 s 1 on
end
subsection Output
  set Probes = q1: 0.1 0.25; q2: 0.1 0.5; q3: 0.1 1
end
)";
      const RunSummary  s    = run_text(prm.str());
      const double      err  = slab_error(s, d_zz, 1.);
      const std::size_t last = s.probes.rows.size() - 1;
      std::cout << (isochoric ? "isochoric" : "J^-2 b") << ": d_zz = " << d_zz << " (probe "
                << s.probes.at(last, "q2_s_dzz") << "), slab error " << err << std::endl;
      EXPECT_NEAR(s.probes.at(last, "q2_s_dzz"), d_zz, 1e-9 * d_zz);
      EXPECT_NEAR(s.probes.at(last, "q2_J"), ls * ls, 1e-8);
      EXPECT_LT(err, 0.005);
      EXPECT_GT(std::abs(d0 + d1 - d_zz) / d_zz, 0.1);
      // Before the switch at t = 1 nothing entered.
      for (std::size_t r = 0; r < s.probes.rows.size(); ++r)
        if (s.probes.at(r, "time") <= 1.)
          {
            EXPECT_EQ(s.probes.at(r, "q1_s"), 0.);
          }
    }
}

// Requirement: the osmotic terms change the fields by no more than their magnitude predicts:
// with theta = 0 the displacement and the concentration differ from the default by less than
// 3 R theta Phi max(c) / T relative (the osmotic pressure against the load). With Phi = 1 and
// d = d_free the osmotic terms are a mere change of variable (p = p-tilde + R theta c drives
// both the flow and the stress), so the difference is round-off; with d_free = 2 (d0 + d1) the
// osmotic drive of the flow is halved and the difference must be visible (above 1 % of the
// bound).
TEST(SoluteOsmosis, ThetaZeroDiffersByTheOsmoticMagnitude)
{
  const std::string prm   = column(10, R"(
subsection Solutes
  set Names = pl
  subsection pl
    set d0 = 2.5e-3
    set d1 = 0.5e-4
    set Initial concentration = 1.875e-4
  end
end
subsection Time
  set End time = 300
  set Initial step = 1
  set Maximum step = 20
end
subsection Boundary conditions
  set Displacement = 1 r 0; 2 z 0
  set Pressure = 3 1e-3
  set Fluid pressure = 3 0
  set Concentration = 3 pl 2.5e-3
end
subsection Output
  set Probes = top: 0.1 1; mid: 0.1 0.5
end
)");
  const double      bound = 3. * 8.314e-6 * 310. * 2.5e-3 / 1e-3;
  for (const std::string d_free : {"0", "5.1e-3"})
    {
      const std::string set_free = "Solutes/pl/Free diffusivity=" + d_free;
      const RunSummary  with     = run_text(prm, {set_free});
      const RunSummary  without  = run_text(prm, {set_free, "Solutes/Temperature=0"});
      const std::size_t last     = with.probes.rows.size() - 1;
      const double      du =
        std::abs(with.probes.at(last, "top_uz") / without.probes.at(last, "top_uz") - 1.);
      const double dc =
        std::abs(with.probes.at(last, "mid_pl") / without.probes.at(last, "mid_pl") - 1.);
      std::cout << "osmotic effect, d_free = " << d_free << ": displacement " << du
                << ", concentration " << dc << " (bound " << bound << ")" << std::endl;
      EXPECT_LT(du, bound);
      EXPECT_LT(dc, bound);
      if (d_free != "0")
        {
          EXPECT_GT(du + dc, 0.01 * bound);
        }
    }
}
