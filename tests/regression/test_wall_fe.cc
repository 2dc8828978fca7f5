// The venous wall in the FE problem (issue 11, "What it must show" item 1): the decoupled
// neo-Hookean wall with axial prestretch, assembled by the three-field kernel in solid-only
// cells, against the incompressible finite-strain tube (problems::PrestretchedNeoHookeanTube)
// through the program's own outputs (probes and the boundaries.csv reaction), the locking of
// the plain displacement element, the assembled Jacobian and Newton's convergence.

#include <thrombosim/problems/analytic.h>

#include "../test_cases.h"
#include "../test_support.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

using namespace thrombosim;
using namespace thrombosim::testing;
using thrombosim::problems::PrestretchedNeoHookeanTube;

namespace
{
  constexpr double A = 0.6, B = 0.7, G = 0.1, K = 1000., lambda_z = 1.7, p_b = 1.333e-3;

  /**
   * A slice of the thick-walled tube A < r < B (the prestretched configuration), solid only,
   * with u_z = 0 on z = 0 (the mid-plane) and z = L (the fixed end): plane strain in the
   * prestretched state. A follower pressure p on r = A, ramped over 4 equal steps.
   */
  std::string
  tube(const unsigned int radial_cells, const double p)
  {
    return R"(
subsection Problem
  set Geometry = axisymmetric
end
subsection Mesh
  set Type = annulus
  set Inner radius = 0.6
  set Outer radius = 0.7
  set Length = 0.05
  set Radial cells = )" +
           std::to_string(radial_cells) + R"(
  set Axial cells = 1
  set Solid regions = 0
end
subsection Material
  subsection Solid region
    set Law = decoupled neo-Hookean
    set Shear modulus = 0.1
    set Bulk modulus = 1000
    set Axial prestretch = 1.7
  end
end
subsection Newton
  set Residual tolerance = 1e-11
  set Update tolerance = 1e-11
  set Absolute residual = 1e-16
end
subsection Time
  set End time = 1
  set Initial step = 0.25
  set Maximum step = 0.25
  set Growth factor = 1
end
subsection Load curves
  set Curves = ramp: 0 0, 1 1
end
subsection Boundary conditions
  set Displacement = 2 z 0; 3 z 0
  set Pressure = 0 )" +
           std::to_string(p) + R"( ramp
end
subsection Output
  set Probes = inner: 0.6 0.025
  set Boundary reports = 3
end
)";
  }

  struct TubeErrors
  {
    double     u; // relative error of u_r(A)
    double     N; // relative error of the axial reaction on z = L
    RunSummary summary;
  };

  TubeErrors
  tube_errors(const unsigned int radial_cells, const double p, const std::vector<std::string> &o)
  {
    const PrestretchedNeoHookeanTube tube_exact(
      PrestretchedNeoHookeanTube::Parameters{A, B, lambda_z, G});
    TubeErrors e;
    e.summary              = run_text(tube(radial_cells, p), o);
    const std::size_t last = e.summary.probes.rows.size() - 1;
    const double      u_fe = e.summary.probes.at(last, "inner_ur");
    const double      N_fe = e.summary.boundaries.at(last, "b3_Fz");
    e.u = p > 0. ? std::abs(u_fe / tube_exact.radial_displacement(A, p) - 1.) : std::abs(u_fe) / A;
    e.N = std::abs(N_fe / tube_exact.axial_force(p) - 1.);
    return e;
  }

  /**
   * The asymptotic rate of Newton: per step the last pair of iterations whose residual is above
   * the round-off floor (1e-10 relative: the floor is ~1e-12, and a residual within 100x of it
   * is contaminated, as the constant of the quadratic rate is ~1e3 at K/G = 1e4) and below 1e-3.
   */
  unsigned int
  check_quadratic(const RunSummary &s, const std::string &what, double &worst)
  {
    unsigned int checked = 0;
    for (const NewtonHistory &h : s.newton)
      {
        double rk_last = 0., rk1_last = 0.;
        for (std::size_t k = 1; k + 1 < h.residual.size(); ++k)
          {
            double rk = 0., rk1 = 0.;
            for (std::size_t f = 0; f < h.residual[k].size(); ++f)
              {
                rk  = std::max(rk, h.residual[k][f]);
                rk1 = std::max(rk1, h.residual[k + 1][f]);
              }
            if (rk < 1e-3 && rk1 > 1e-10)
              {
                rk_last  = rk;
                rk1_last = rk1;
              }
          }
        if (rk_last == 0.)
          continue;
        ++checked;
        const double order = std::log(rk1_last) / std::log(rk_last);
        worst              = std::min(worst, order);
        EXPECT_GT(order, 1.7) << what << ", t = " << h.time << ": " << rk_last << " -> "
                              << rk1_last;
      }
    return checked;
  }
} // namespace

// Requirement: the prestretched (lambda_z = 1.7), nearly incompressible (K/G = 1e4) tube under
// the venous pressure matches the incompressible closed form within 0.5 % in u_r(A) and in the
// axial reaction at the fixed end (read from the boundary report), on every mesh, and
// converges under refinement. Against the closed form the error stops at the compressibility
// error of a K/G = 1e4 solid (J - 1 = 2e-4 at A, so ~1e-3 in u_r(A), 7e-5 in N), which the
// discretisation error of Q2/P1 undercuts already on one cell; the convergence is therefore
// shown against the finest three-field solution at the same K (8 cells), whose error must
// fall at least 4-fold per halving (Q2: order >= 2).
TEST(WallFE, PressurisedTubeMatchesClosedFormAndConverges)
{
  const TubeErrors ref   = tube_errors(8, p_b, {});
  const double     u_ref = ref.summary.probes.at(ref.summary.probes.rows.size() - 1, "inner_ur");
  double           prev  = 1.;
  for (const unsigned int n : {1u, 2u, 4u})
    {
      const TubeErrors e = tube_errors(n, p_b, {});
      const double     d =
        std::abs(e.summary.probes.at(e.summary.probes.rows.size() - 1, "inner_ur") / u_ref - 1.);
      std::cout << "  Q2/P1 three-field, " << n << " cell(s) through the wall: against the closed "
                << "form u_r(A) " << e.u << ", axial force " << e.N << "; u_r(A) against 8 cells "
                << d << std::endl;
      EXPECT_LT(e.u, 5e-3);
      EXPECT_LT(e.N, 5e-3);
      EXPECT_LT(d, prev / 4.);
      prev = d;
    }
}

// Requirement: the mean-dilatation pair Q1/P0 converges too (its error against the closed
// form falls below 0.5 % on 8 cells), while the plain displacement element at the same
// K/G = 1e4 locks: its error is many times the three-field one (measured numbers are printed
// and quoted in doc/theory.md; Q1 locks badly, Q2 mildly).
TEST(WallFE, DisplacementElementLocks)
{
  for (const unsigned int n : {2u, 4u, 8u})
    {
      const TubeErrors e = tube_errors(n, p_b, {"Finite element/Displacement degree=1"});
      std::cout << "  Q1/P0 three-field, " << n << " cells: u_r(A) error " << e.u
                << ", axial force error " << e.N << std::endl;
      if (n == 8)
        {
          EXPECT_LT(e.u, 5e-3);
        }
    }
  for (const unsigned int degree : {1u, 2u})
    {
      const unsigned int n     = degree == 1 ? 8 : 2;
      const std::string  d     = "Finite element/Displacement degree=" + std::to_string(degree);
      const TubeErrors   three = tube_errors(n, p_b, {d});
      const TubeErrors   plain =
        tube_errors(n, p_b, {d, "Material/Solid region/Formulation=displacement"});
      std::cout << "  Q" << degree << ", " << n << " cells, K/G = 1e4: u_r(A) error three-field "
                << three.u << ", displacement " << plain.u << "; axial force error " << three.N
                << ", " << plain.N << std::endl;
      EXPECT_LT(three.u, 5e-3);
      EXPECT_GT(plain.u, (degree == 1 ? 100. : 4.) * three.u);
    }
}

// Requirement: without pressure the prestretched tube with fixed ends carries the closed-form
// axial force N = pi G (lambda_z^2 - 1/lambda_z) (B^2 - A^2) to O(G/K) (the compressible tube
// is not exactly at rest at J = 1; it moves by O(G/K), |u_r(A)| < 1e-4 A).
TEST(WallFE, PrestretchedTubeAxialForce)
{
  const TubeErrors  e    = tube_errors(2, 0., {});
  const double      N    = M_PI * G * (lambda_z * lambda_z - 1. / lambda_z) * (B * B - A * A);
  const std::size_t last = e.summary.boundaries.rows.size() - 1;
  std::cout << "  p = 0: axial force " << e.summary.boundaries.at(last, "b3_Fz") << " closed form "
            << N << " (relative error " << e.N << "), |u_r(A)| / A = " << e.u << std::endl;
  EXPECT_LT(e.N, 10. * G / K);
  EXPECT_LT(e.u, 1e-4);
}

// Requirement: Newton with the assembled wall tangent converges quadratically on the tube at a
// finite deformation (p = 5e-3 MPa, u_r(A)/A = 25 %, 8 load steps): in every step the last
// iteration pair above the round-off floor has an order > 1.7. (The first iterations of a
// step are pre-asymptotic: the predictor's volumetric residual, K/G = 1e4 times the
// deviatoric one, dominates, and one iteration can reduce it by less than 2x.)
TEST(WallFE, NewtonConvergesQuadratically)
{
  const TubeErrors e = tube_errors(2, 5e-3, {"Time/Initial step=0.125", "Time/Maximum step=0.125"});
  double           worst = 2.;
  const unsigned int n   = check_quadratic(e.summary, "tube", worst);
  std::cout << "  p = 5e-3 MPa: " << e.summary.newton_iterations << " Newton iterations in "
            << e.summary.steps << " steps, " << n << " iteration pairs checked, lowest order "
            << worst << "; u_r(A) error " << e.u << std::endl;
  EXPECT_GT(n, 2u);
  EXPECT_EQ(e.summary.failed_steps, 0u);
}

namespace
{
  // A mixture core beside a solid wall with the decoupled, prestretched law (three-field),
  // axisymmetric, distorted cells, a solute; the wall's ends fixed axially.
  const std::string wall_and_mixture = cases::region_interface_with_solute() + R"(
subsection Material
  subsection Solid region
    set Law = decoupled neo-Hookean
    set Axial prestretch = 1.2
  end
end
subsection Boundary conditions
  set Displacement = 1 r 0; 2 z 0; 3 z 0
end
)";
} // namespace

// Requirement: the assembled Jacobian with wall cells (condensed three-field kernel, Q2/P1 and
// Q1/P0, prestretch) beside mixture cells equals central finite differences of the residual to
// 1e-6 relative per field block, as the other Jacobian tests (FD truncation and round-off are
// ~1e-9 at these steps). At K/G = 1e4 the wall dominates the u-u block, so K/G = 100 is checked
// too, where wall and mixture entries are of one size.
TEST(WallFE, JacobianAgainstFiniteDifferences)
{
  for (const std::string k : {"1000", "10"})
    for (const std::string degree : {"2", "1"})
      {
        std::string  report;
        const double e = jacobian_error_text(wall_and_mixture,
                                             {"Material/Solid region/Bulk modulus=" + k,
                                              "Finite element/Displacement degree=" + degree},
                                             2,
                                             0.05,
                                             &report);
        std::cout << "  wall (K = " << k << " MPa, Q" << degree
                  << ") beside mixture: max over blocks |K - K_FD| / max(|K|, |K_FD|) = " << e
                  << std::endl;
        EXPECT_LT(e, 1e-6) << "per block:\n" << report;
      }
}
