// The linear solvers (issue 14): the field-split AMG (Linear solver/Type = amg) gives the
// direct solver's answer on the whole thrombus model, and its Krylov iterations stay bounded
// as the mesh is refined.

#include <thrombosim/solvers/linear_solver.h>

#include "../test_support.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <regex>
#include <string>
#include <utility>
#include <vector>

namespace fs = std::filesystem;
using thrombosim::testing::read_csv_rows;
using thrombosim::testing::read_text;
using thrombosim::testing::run_cli;
using thrombosim::testing::scratch_directory;
using thrombosim::testing::source_dir;

namespace
{
  /**
   * The largest difference between two runs' table, relative to each column's largest value
   * (or to @p floor where that is smaller: columns that are round-off, zero in exact arithmetic).
   */
  double
  table_difference(const std::string &a, const std::string &b, const double floor = 0.)
  {
    const auto ra = read_csv_rows(a), rb = read_csv_rows(b);
    EXPECT_EQ(ra.size(), rb.size()) << a;
    double worst = 0.;
    for (std::size_t j = 0; !ra.empty() && j < ra[0].size(); ++j)
      {
        double scale = 0.;
        for (const auto &r : rb)
          scale = std::max(scale, std::abs(r[j]));
        scale = std::max(scale, floor);
        if (scale == 0.)
          continue;
        for (std::size_t i = 0; i < std::min(ra.size(), rb.size()); ++i)
          worst = std::max(worst, std::abs(ra[i][j] - rb[i][j]) / scale);
      }
    return worst;
  }

  /** Linear iterations per linear solve (per Newton iteration) of a run, from its log. */
  double
  iterations_per_solve(const fs::path &dir)
  {
    const std::string log = read_text((dir / "log.txt").string());
    std::smatch       m;
    EXPECT_TRUE(std::regex_search(
      log,
      m,
      std::regex("done: \\d+ steps, (\\d+) Newton iterations, \\d+ failed steps, (\\d+) "
                 "linear iterations")))
      << log.substr(log.size() > 400 ? log.size() - 400 : 0);
    return m.size() < 3 ? 0. : std::stod(m[2]) / std::stod(m[1]);
  }

  /**
   * Every linear solve of the run in @p dir iterated: one "linear solver: N iterations" line
   * per Newton iteration (each makes one solve; no step failed, whose solves the count would
   * miss), their sum the run's linear iterations, and auto never gave the iterative solver up.
   * A direct solve writes no such line: a fall-back to the direct solver after the first solve
   * leaves one line for all the Newton iterations.
   */
  void
  expect_every_solve_iterated(const fs::path &dir)
  {
    const auto c = thrombosim::testing::solve_counts((dir / "log.txt").string());
    EXPECT_EQ(c.failed_steps, 0) << dir;
    EXPECT_GT(c.newton, 0) << dir;
    EXPECT_EQ(c.iterative_solves, c.newton)
      << dir << ": solves that iterated, of the Newton iterations (one solve each)";
    EXPECT_EQ(c.iterations, c.total_iterations) << dir;
    EXPECT_FALSE(c.fell_back) << dir << ": auto gave the iterative solver up";
  }

  /** The options of the thrombus (3D quarter or axisymmetric) on its coarsest mesh, run to
   * @p end_time s. */
  std::string
  coarse_thrombus(const int end_time)
  {
    return " --set 'Mesh/Vessel/Thrombus radial cells=2' --set 'Mesh/Vessel/Wall radial cells=1'"
           " --set 'Mesh/Vessel/Thrombus axial cells=4' --set 'Mesh/Vessel/Wall axial cells=2'"
           " --set 'Time/End time=" +
           std::to_string(end_time) + "' --set Output/VTU=false";
  }

  /**
   * A compressible wall (K = 1 MPa, K/G = 10) for the 3D thrombus: auto considers amg for it
   * (not for the paper's K/G = 1e4).
   */
  const std::string soft_wall = " --set 'Material/Solid region/Bulk modulus=1'";

  /** Every probe and amount of run @p amg equals run "klu"'s (in @p d) to 1e-10 of each
   * column's largest value. */
  void
  expect_direct_answer(const fs::path &d, const std::string &amg)
  {
    for (const std::string table : {"probes.csv", "amounts.csv"})
      EXPECT_LT(table_difference((d / amg / table).string(), (d / "klu" / table).string()), 1e-10)
        << amg << " " << table;
  }
} // namespace

// Requirement: the iterative solver changes how the Newton steps are solved, not what is
// solved. The 3D quarter thrombus on its coarsest mesh (963 displacement unknowns: one ML
// level, no p-multigrid; beyond it the AMG does not converge on the thrombus, see
// AutomaticTakesDirectForANearlyIncompressibleWall) to day 8 (the wall's three-field
// element, p-tilde absent from the wall, plasmin and fibroblasts, fibre generations): every
// probe and amount with FGMRES + field-split AMG (each solve to 1e-10 relative residual)
// equals KLU's to 1e-10 of each column's largest value (measured 1.5e-13: Newton's last
// iterations are quadratic, so the linear tolerance barely reaches the result), with the AMG
// hierarchies kept from solve to solve (the default) and rebuilt for each; kept, they are
// built for fewer than half the solves.
TEST(LinearSolvers, FieldSplitAmgGivesTheDirectAnswer)
{
  const fs::path    d    = scratch_directory("solvers-amg");
  const std::string prm  = source_dir() + "/examples/thrombus/thrombus_3d.prm";
  const std::string sets = coarse_thrombus(691200);
  for (const std::string type : {"klu", "amg", "amg-fresh"})
    {
      const auto r =
        run_cli("run " + prm + " -o " + (d / type).string() + sets +
                  " --set 'Linear solver/Type=" + type.substr(0, 3) + "'" +
                  (type == "amg-fresh" ? " --set 'Linear solver/Amg reuse=false'" : ""),
                d);
      ASSERT_EQ(r.status, 0) << r.err;
    }
  for (const std::string amg : {"amg", "amg-fresh"})
    {
      expect_every_solve_iterated(d / amg);
      expect_direct_answer(d, amg);
      // amg was asked for: nothing about auto's choice is logged.
      EXPECT_EQ(read_text((d / amg / "log.txt").string()).find("Linear solver/Type = auto"),
                std::string::npos);
    }
  // Reuse: the hierarchies are built far less often than there are solves; without it, once
  // per solve (per Newton iteration).
  const auto setups = [&](const std::string &amg) {
    const std::string log = read_text((d / amg / "log.txt").string());
    std::smatch       m;
    EXPECT_TRUE(std::regex_search(
      log, m, std::regex("done: \\d+ steps, (\\d+) Newton iterations, .* (\\d+) AMG set-ups")))
      << amg;
    return m.size() < 3 ? std::pair<double, double>{0., 0.} :
                          std::pair<double, double>{std::stod(m[1]), std::stod(m[2])};
  };
  const auto [newton, reused]      = setups("amg");
  const auto [newton_fresh, fresh] = setups("amg-fresh");
  std::cout << "AMG set-ups: " << reused << " with reuse, " << fresh << " without, for " << newton
            << " and " << newton_fresh << " Newton iterations" << std::endl;
  EXPECT_EQ(fresh, newton_fresh);
  EXPECT_LT(reused, 0.5 * newton);
}

// Requirement: the same in 2D. The axisymmetric thrombus on its coarsest mesh (two displacement
// components per node, which the displacement AMG aggregates as one node), 3 days: every
// probe and amount with the field-split AMG equals KLU's to 1e-10 of each column's largest
// value (measured 2e-13).
TEST(LinearSolvers, FieldSplitAmgGivesTheDirectAnswerAxisymmetric)
{
  const fs::path    d    = scratch_directory("solvers-amg-2d");
  const std::string prm  = source_dir() + "/examples/thrombus/thrombus.prm";
  const std::string sets = coarse_thrombus(259200);
  for (const std::string type : {"klu", "amg"})
    {
      const auto r = run_cli("run " + prm + " -o " + (d / type).string() + sets +
                               " --set 'Linear solver/Type=" + type + "'",
                             d);
      ASSERT_EQ(r.status, 0) << r.err;
    }
  expect_every_solve_iterated(d / "amg");
  expect_direct_answer(d, "amg");
}

// Requirement: iteration counts stay bounded under mesh refinement. 3D consolidation
// (examples/terzaghi, Q2/Q1, one 10 s step: three Newton solves), FGMRES iterations per solve
// to 1e-10: with the displacements' p-multigrid (the default) at 10k and 69k unknowns, one
// cell shape refined twice, they grow by less than 10 % (measured 15.0 and 15.3; the scaling
// bench, 3 steps: 15.9 at 10k and 69k, 17.9 at 1M); with one AMG V-cycle on the Q2 block (Amg
// displacements = amg) at 10k and 42k, by less than 20 % (measured 18.3 and 18.7; 18.8 -> 24.8
// from 10k to 1M in the bench).
TEST(LinearSolvers, FieldSplitAmgIterationsStayBoundedUnderRefinement)
{
  const fs::path d     = scratch_directory("solvers-refinement");
  const auto     solve = [&](const std::string &mesh, const std::string &displacements) {
    const fs::path out = d / ("mesh-" + std::to_string(mesh[0]) + displacements);
    const auto     r =
      run_cli("run " + source_dir() + "/examples/terzaghi/terzaghi.prm -o " + out.string() +
                " --set 'Mesh/Box subdivisions=" + mesh +
                "' --set 'Time/End time=10' --set 'Time/Initial step=10' --set 'Time/Must points='"
                    " --set Output/Probes= --set Output/VTU=false --set 'Linear solver/Type=amg'"
                    " --set 'Linear solver/Amg displacements=" +
                displacements + "'",
              d);
    EXPECT_EQ(r.status, 0) << r.err;
    const double its = iterations_per_solve(out);
    std::cout << "  mesh " << mesh << ", " << displacements << ": " << its
              << " iterations per solve" << std::endl;
    return its;
  };
  const double pmg_coarse = solve("3, 3, 32", "p-multigrid"),
               pmg_fine   = solve("6, 6, 64", "p-multigrid");
  EXPECT_GT(pmg_coarse, 1.);
  EXPECT_LT(pmg_fine, 1.1 * pmg_coarse);
  const double amg_coarse = solve("3, 3, 32", "amg"), amg_fine = solve("5, 5, 54", "amg");
  EXPECT_GT(amg_coarse, 1.);
  EXPECT_LT(amg_fine, 1.2 * amg_coarse);
  // The p-multigrid takes fewer iterations than the V-cycle on the Q2 block.
  EXPECT_LT(pmg_coarse, amg_coarse);
}

// Requirement: the p-multigrid (its vertex space, the interpolation across the rank borders,
// its coarse AMG) gives the same answer on two ranks as on one and as KLU: 3D consolidation
// at 10k unknowns, one step, every probe to 1e-10 of its column's largest value (the lateral
// displacements, zero in the closed form, are round-off of 1e-19 mm: to 1e-10 of 1e-8 mm;
// measured 3e-12 and 6e-13 on the others).
TEST(LinearSolvers, PMultigridOnTwoRanksGivesTheDirectAnswer)
{
  const fs::path    d     = scratch_directory("solvers-pmg-np2");
  const std::string run   = "run " + source_dir() + "/examples/terzaghi/terzaghi.prm";
  const std::string sets  = " --set 'Mesh/Box subdivisions=3, 3, 32' --set 'Time/End time=10' "
                            "--set 'Time/Initial step=10' --set 'Time/Must points=' "
                            "--set Output/VTU=false --set 'Linear solver/Type=";
  const std::string clean = thrombosim::testing::clean_environment();
  for (const std::string type : {"klu", "amg"})
    {
      const auto r = run_cli(run + " -o " + (d / type).string() + sets + type + "'", d, clean);
      ASSERT_EQ(r.status, 0) << r.err;
    }
  const auto two =
    run_cli(run + " -o " + (d / "amg-np2").string() + sets + "amg'", d, clean + "mpirun -np 2 ");
  ASSERT_EQ(two.status, 0) << two.err;
  EXPECT_NE(read_text((d / "amg-np2" / "log.txt").string()).find("2 rank(s)"), std::string::npos);
  // The two ranks' hierarchy (MIS aggregates across the border) is as good as one rank's.
  EXPECT_LT(iterations_per_solve(d / "amg-np2"), 1.2 * iterations_per_solve(d / "amg"));
  for (const std::string amg : {"amg", "amg-np2"})
    {
      expect_every_solve_iterated(d / amg);
      EXPECT_LT(table_difference((d / amg / "probes.csv").string(),
                                 (d / "klu" / "probes.csv").string(),
                                 1e-8),
                1e-10)
        << amg;
    }
}

// Requirement: where the field-split AMG does not converge, Linear solver/Type = auto does
// not stop the run: it says so and solves with the direct solver from then on. The 3D coarse
// thrombus with a compressible wall (K = 1 MPa, K/G = 10, so that auto takes amg above the
// threshold) and FGMRES allowed 3 iterations, too few for its first system: auto falls back to
// the direct solver (KLU at this size), finishes the first day with no failed step, and every
// probe equals a KLU run's to 1e-10.
TEST(LinearSolvers, AutomaticFallsBackToDirectWhereAmgFails)
{
  const fs::path    d    = scratch_directory("solvers-fallback");
  const std::string run  = "run " + source_dir() + "/examples/thrombus/thrombus_3d.prm";
  const std::string sets = coarse_thrombus(86400) + soft_wall;
  const auto        fallback =
    run_cli(run + " -o " + (d / "auto").string() + sets +
              " --set 'Linear solver/Amg above=500' --set 'Linear solver/Max iterations=3'",
            d);
  ASSERT_EQ(fallback.status, 0) << fallback.err;
  const auto direct =
    run_cli(run + " -o " + (d / "klu").string() + sets + " --set 'Linear solver/Type=klu'", d);
  ASSERT_EQ(direct.status, 0) << direct.err;
  const std::string log = read_text((d / "auto" / "log.txt").string());
  EXPECT_NE(log.find("linear solver FGMRES + field-split AMG"), std::string::npos);
  EXPECT_NE(log.find("did not converge in 3 iterations"), std::string::npos) << log.substr(0, 2000);
  EXPECT_NE(log.find("Linear solver/Type = auto: KLU from here on"), std::string::npos);
  EXPECT_EQ(log.find("step failed"), std::string::npos);
  // The first solve failed (no iterations logged), every later one is direct.
  const auto c = thrombosim::testing::solve_counts((d / "auto" / "log.txt").string());
  EXPECT_TRUE(c.fell_back);
  EXPECT_EQ(c.iterative_solves, 0);
  EXPECT_GT(c.newton, 1);
  expect_direct_answer(d, "auto");
}

// Requirement: auto does not try the field-split AMG where it is known not to converge: a
// nearly incompressible solid region (K/G >= 100; the paper's wall has 1e4, where FGMRES does
// not converge in 2000 iterations on the default 3D thrombus mesh, doc/performance.md). The
// 3D coarse thrombus with the paper's wall and the amg threshold below its size: the log
// names the direct solver (KLU at this size) and why, no FGMRES solve is made, and every probe and
// amount equals KLU's to 1e-10.
TEST(LinearSolvers, AutomaticTakesDirectForANearlyIncompressibleWall)
{
  const fs::path    d    = scratch_directory("solvers-auto-wall");
  const std::string run  = "run " + source_dir() + "/examples/thrombus/thrombus_3d.prm";
  const std::string sets = coarse_thrombus(86400);
  for (const std::string type : {"auto", "klu"})
    {
      const auto r =
        run_cli(run + " -o " + (d / type).string() + sets + " --set 'Linear solver/Type=" + type +
                  "' --set 'Linear solver/Amg above=500'",
                d);
      ASSERT_EQ(r.status, 0) << r.err;
    }
  const std::string log = read_text((d / "auto" / "log.txt").string());
  EXPECT_NE(log.find("linear solver KLU\n"), std::string::npos) << log.substr(0, 500);
  EXPECT_NE(log.find("Linear solver/Type = auto: direct above Amg above too: the solid region "
                     "is nearly incompressible (K/G = 1.000e+04 >= 1.000e+02)"),
            std::string::npos)
    << log.substr(0, 500);
  EXPECT_EQ(log.find("linear iterations"), std::string::npos) << log; // no iterative solve
  expect_direct_answer(d, "auto");
}

// Requirement: Linear solver/Type = auto (the default) is direct below Amg above unknowns and
// amg above: KLU below 2000 on one rank, MUMPS up to the threshold or on more ranks, amg above
// it when the problem has a field layout (else MUMPS) and nothing is known against it (else
// MUMPS: AutomaticTakesDirectForANearlyIncompressibleWall). End to end: the 3D coarse thrombus
// case with a compressible wall and the threshold below its size logs the amg solver,
// iterates in every solve (no fall-back to the direct solver after the first), and gives
// KLU's answer.
TEST(LinearSolvers, AutomaticChoiceBySize)
{
  using thrombosim::LinearSolver;
  using Method = LinearSolver::Settings::Method;
  LinearSolver::Settings s; // automatic, KLU below 2000 unknowns
  EXPECT_EQ(LinearSolver::resolve(s, 4000000, 1, true), Method::mumps); // no amg threshold set
  s.amg_threshold = 40000; // as Linear solver/Amg above sets it
  EXPECT_EQ(LinearSolver::resolve(s, 1999, 1, true), Method::klu);
  EXPECT_EQ(LinearSolver::resolve(s, 1999, 2, true), Method::mumps);
  EXPECT_EQ(LinearSolver::resolve(s, 2001, 1, true), Method::mumps);
  EXPECT_EQ(LinearSolver::resolve(s, 40000, 1, true), Method::mumps);
  EXPECT_EQ(LinearSolver::resolve(s, 40001, 1, true), Method::amg);
  EXPECT_EQ(LinearSolver::resolve(s, 40001, 1, false), Method::mumps);
  s.amg_unsuited = "a nearly incompressible solid region";
  EXPECT_EQ(LinearSolver::resolve(s, 1000000, 1, true), Method::mumps);
  s.amg_unsuited.clear();
  s.method = Method::direct;
  EXPECT_EQ(LinearSolver::resolve(s, 1000000, 1, true), Method::mumps);
  s.method = Method::klu;
  EXPECT_EQ(LinearSolver::resolve(s, 1000000, 4, true), Method::klu);

  const fs::path    d        = scratch_directory("solvers-auto");
  const std::string prm      = source_dir() + "/examples/thrombus/thrombus_3d.prm";
  const std::string sets     = coarse_thrombus(86400) + soft_wall;
  const auto        auto_run = run_cli("run " + prm + " -o " + (d / "auto").string() + sets +
                                  " --set 'Linear solver/Amg above=500'",
                                d);
  ASSERT_EQ(auto_run.status, 0) << auto_run.err;
  const auto klu_run =
    run_cli("run " + prm + " -o " + (d / "klu").string() + sets + " --set 'Linear solver/Type=klu'",
            d);
  ASSERT_EQ(klu_run.status, 0) << klu_run.err;
  const std::string log = read_text((d / "auto" / "log.txt").string());
  EXPECT_NE(log.find("linear solver FGMRES + field-split AMG"), std::string::npos);
  EXPECT_NE(read_text((d / "klu" / "log.txt").string()).find("linear solver KLU"),
            std::string::npos);
  expect_every_solve_iterated(d / "auto");
  EXPECT_LT(table_difference((d / "auto" / "probes.csv").string(),
                             (d / "klu" / "probes.csv").string()),
            1e-10);
}

// Requirement: auto's threshold is per geometry: Amg above in 3D (40000), Amg above
// axisymmetric in r-z (1000000: MUMPS is the faster far longer in 2D, doc/performance.md).
// The axisymmetric vessel core (a compressible neo-Hookean wall, K/G = 4.7) for two seconds:
// with Amg above = 500 the log names the direct solver, with Amg above axisymmetric = 500
// FGMRES, which iterates in every solve and gives the direct answer to 1e-10.
TEST(LinearSolvers, AutomaticThresholdIsPerGeometry)
{
  const fs::path    d    = scratch_directory("solvers-auto-axi");
  const std::string run  = "run " + source_dir() + "/examples/vessel_core/vessel.prm";
  const std::string sets = " --set 'Time/End time=2' --set Output/VTU=false";
  for (const auto &[name, threshold] : {std::pair<std::string, std::string>{"klu", "Amg above"},
                                        {"auto", "Amg above axisymmetric"}})
    {
      const auto r = run_cli(run + " -o " + (d / name).string() + sets + " --set 'Linear solver/" +
                               threshold + "=500'",
                             d);
      ASSERT_EQ(r.status, 0) << r.err;
    }
  EXPECT_NE(read_text((d / "klu" / "log.txt").string()).find("linear solver KLU\n"),
            std::string::npos);
  EXPECT_NE(
    read_text((d / "auto" / "log.txt").string()).find("linear solver FGMRES + field-split AMG\n"),
    std::string::npos);
  expect_every_solve_iterated(d / "auto");
  expect_direct_answer(d, "auto");
}

// Requirement: a run says where its time went (RunSummary and the log's "time:" line, read
// by bench/bench_solvers.py): the assembly, the linear solves, the fibre-history commits and
// the outputs are timed apart, as disjoint parts of the run's wall time. On the deposition box
// case (fibres with generations, a solute, flow) each phase takes time, and together they are
// no more than the wall time and most of it (what is left is Newton's vector work).
TEST(RunProfile, PhasesArePartsOfTheWallTime)
{
  const thrombosim::RunSummary s =
    thrombosim::testing::run_text(thrombosim::testing::deposition_box_case(20, 2, 5));
  std::cout << "wall " << s.wall_seconds << " s: assembly " << s.assembly_seconds << ", solves "
            << s.solve_seconds << ", history " << s.history_seconds << ", output "
            << s.output_seconds << std::endl;
  EXPECT_GT(s.steps, 3u);
  EXPECT_GT(s.assembly_seconds, 0.);
  EXPECT_GT(s.solve_seconds, 0.);
  EXPECT_GT(s.history_seconds, 0.);
  EXPECT_GT(s.output_seconds, 0.);
  const double phases = s.assembly_seconds + s.solve_seconds + s.history_seconds + s.output_seconds;
  EXPECT_LE(phases, s.wall_seconds);
  EXPECT_GT(phases, 0.5 * s.wall_seconds);
}
