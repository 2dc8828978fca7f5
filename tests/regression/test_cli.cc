// The command line: bad input gives one clear message and a non-zero exit; Gmsh meshes are
// read with their boundary ids; two MPI ranks give the answer of one.

#include "../test_support.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

using namespace thrombosim::testing;
namespace fs = std::filesystem;

namespace
{
  using Result = thrombosim::testing::CliResult;
  using thrombosim::testing::run_cli;

  fs::path
  scratch(const std::string &name)
  {
    return thrombosim::testing::scratch_directory(name);
  }

  void
  write(const fs::path &p, const std::string &text)
  {
    std::ofstream(p) << text;
  }

  const char *small_case = R"(
subsection Mesh
  set Type = box
  set Box size = 1, 1, 1
  set Box subdivisions = 1, 1, 2
end
subsection Material
  subsection Ground substance
    set mu = 0.5
    set lambda = 0.2
  end
  subsection Permeability
    set p0 = 1e-3
    set p1 = 0
  end
end
subsection Time
  set End time = 2
  set Initial step = 0.5
end
subsection Boundary conditions
  set Displacement = 0 x 0; 1 x 0; 2 y 0; 3 y 0; 4 z 0
  set Pressure = 5 1e-3
  set Fluid pressure = 5 0
end
)";

  unsigned int
  count_lines(const std::string &s)
  {
    unsigned int n = 0;
    for (const char c : s)
      n += c == '\n';
    return n;
  }

  /** Asserts a failed run with exactly one message line that contains every word given. */
  void
  expect_one_clear_error(const Result &r, const std::vector<std::string> &words)
  {
    EXPECT_NE(r.status, 0);
    EXPECT_EQ(count_lines(r.err), 1u) << r.err;
    EXPECT_NE(r.err.find("error:"), std::string::npos) << r.err;
    for (const auto &w : words)
      EXPECT_NE(r.err.find(w), std::string::npos) << "missing '" << w << "' in: " << r.err;
  }
  /**
   * The largest difference of two tables of the same shape, per column relative to the
   * column's largest value, floored at 1e-6 of the table's largest value: a column that is
   * zero up to round-off (a reaction on a free direction) has no relative precision of its own.
   */
  double
  worst_column_difference(const std::vector<std::vector<double>> &a,
                          const std::vector<std::vector<double>> &b)
  {
    std::vector<double> scale(a[0].size(), 0.);
    double              overall = 0.;
    for (const auto &r : a)
      for (std::size_t c = 1; c < r.size(); ++c)
        {
          scale[c] = std::max(scale[c], std::abs(r[c]));
          overall  = std::max(overall, std::abs(r[c]));
        }
    for (double &sc : scale)
      sc = std::max(sc, 1e-6 * overall);
    double worst = 0.;
    for (std::size_t i = 0; i < a.size(); ++i)
      for (std::size_t c = 0; c < a[i].size(); ++c)
        if (scale[c] > 1e-30)
          worst = std::max(worst, std::abs(a[i][c] - b[i][c]) / scale[c]);
    return worst;
  }
} // namespace

// Requirement: an unknown parameter is named, with the file and line, and the run fails.
TEST(BadInput, UnknownParameter)
{
  const fs::path d = scratch("unknown");
  write(d / "case.prm", std::string(small_case) + "subsection Time\n  set Ends time = 3\nend\n");
  expect_one_clear_error(run_cli("run " + (d / "case.prm").string(), d), {"Ends time", "case.prm"});
}

// Requirement: a value out of range names the parameter, the value and what is allowed.
TEST(BadInput, OutOfRangeValue)
{
  const fs::path d = scratch("range");
  write(d / "case.prm",
        std::string(small_case) + "subsection Material\n  set Solid volume fraction = 1.5\nend\n");
  expect_one_clear_error(run_cli("run " + (d / "case.prm").string(), d),
                         {"Solid volume fraction", "1.5"});
  // The same through --set.
  write(d / "ok.prm", small_case);
  expect_one_clear_error(
    run_cli("run " + (d / "ok.prm").string() + " --set \"Material/Ground substance/mu=-1\"", d),
    {"mu", "-1"});
}

// Requirement: a registered law's parameters are checked like the others: a Holmes-Mow
// exponent out of its range is named with its subsection, and a law no registry holds is
// refused with the laws there are.
TEST(BadInput, TransportLawParameters)
{
  const fs::path d = scratch("law-range");
  write(d / "ok.prm", small_case);
  expect_one_clear_error(run_cli("check " + (d / "ok.prm").string() +
                                   " --set \"Material/Permeability/Law=Holmes-Mow\" --set "
                                   "\"Material/Permeability/Holmes-Mow/kappa=-1\"",
                                 d),
                         {"Holmes-Mow", "kappa", "-1"});
  expect_one_clear_error(run_cli("check " + (d / "ok.prm").string() +
                                   " --set \"Material/Permeability/Law=Carman-Kozeny\"",
                                 d),
                         {"Law", "Carman-Kozeny", "J^-2 b", "isochoric", "Holmes-Mow"});
}

// Requirement: a true density is a positive number or inf (the visitor's
// positive_or_infinity, base/parameter_visitor.h); anything else is refused by name.
TEST(BadInput, TrueDensity)
{
  const fs::path d = scratch("true-density");
  write(d / "ok.prm", small_case);
  for (const std::string bad : {"0", "-3", "abc", "1350x", "nan"})
    expect_one_clear_error(run_cli("check " + (d / "ok.prm").string() +
                                     " --set \"Thrombus/Collagen/True density=" + bad + "\"",
                                   d),
                           {"Thrombus/Collagen/True density", bad, "positive number or inf"});
  for (const std::string good : {"inf", "1.35e3", "infinity"})
    EXPECT_EQ(run_cli("check " + (d / "ok.prm").string() +
                        " --set \"Thrombus/Fibrin/True density=" + good + "\"",
                      d)
                .status,
              0)
      << good;
}

// Requirement: a missing parameter file and a missing mesh file are reported by name.
TEST(BadInput, MissingFiles)
{
  const fs::path d = scratch("missing");
  expect_one_clear_error(run_cli("run " + (d / "nothere.prm").string(), d), {"nothere.prm"});
  write(d / "case.prm",
        std::string(small_case) +
          "subsection Mesh\n  set Type = gmsh\n  set File = /no/such/mesh.msh\nend\n");
  expect_one_clear_error(run_cli("check " + (d / "case.prm").string(), d), {"/no/such/mesh.msh"});
}

// Requirement: a malformed mesh file is reported, naming the file.
TEST(BadInput, MalformedMesh)
{
  const fs::path d = scratch("malformed");
  write(d / "bad.msh", "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n3\n1 0 0\n");
  write(d / "case.prm",
        std::string(small_case) + "subsection Mesh\n  set Type = gmsh\n  set File = " +
          (d / "bad.msh").string() + "\nend\n");
  expect_one_clear_error(run_cli("check " + (d / "case.prm").string(), d), {"bad.msh"});
  // A count of -1 (2^32 - 1 to the reader) or one the file cannot hold is refused before
  // the reader allocates for it (the sanitizer build died of it: found by the fuzz corpus).
  for (const std::string count : {"-1", "99999999999"})
    {
      write(d / "bad.msh",
            "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n" + count +
              "\n1 0 0 0\n2 1 0 0\n$EndNodes\n");
      expect_one_clear_error(run_cli("check " + (d / "case.prm").string(), d),
                             {"bad.msh", "line 5", "Nodes", count});
    }
}

// Requirement: a boundary condition on a boundary id the mesh does not have is named.
TEST(BadInput, MissingBoundary)
{
  const fs::path d = scratch("boundary");
  write(d / "case.prm",
        std::string(small_case) +
          "subsection Boundary conditions\n  set Fluid pressure = 9 0\nend\n");
  expect_one_clear_error(run_cli("check " + (d / "case.prm").string(), d),
                         {"Fluid pressure", "boundary id 9"});
}

// Requirement: malformed list entries and unknown load curves are reported.
TEST(BadInput, MalformedEntries)
{
  const fs::path d = scratch("entries");
  write(d / "a.prm",
        std::string(small_case) +
          "subsection Boundary conditions\n  set Displacement = 0 w 0\nend\n");
  expect_one_clear_error(run_cli("check " + (d / "a.prm").string(), d), {"component 'w'"});
  write(d / "b.prm",
        std::string(small_case) +
          "subsection Boundary conditions\n  set Pressure = 5 1 nocurve\nend\n");
  expect_one_clear_error(run_cli("check " + (d / "b.prm").string(), d), {"nocurve"});
}

// Requirement: `thrombosim parameters` lists every parameter with default, pattern and help;
// `check` accepts a valid file; a run writes its parameters, a log, probes and a PVD series.
TEST(CommandLine, ParametersCheckAndOutputs)
{
  const fs::path d = scratch("cli");
  Result         p = run_cli("parameters", d);
  EXPECT_EQ(p.status, 0);
  const std::string ref = read_text((d / "stdout.txt").string());
  for (const std::string w : {"Solid volume fraction", "Permeability", "Must points", "[MPa]"})
    EXPECT_NE(ref.find(w), std::string::npos) << w;
  write(d / "case.prm",
        std::string(small_case) +
          "subsection Output\n  set Probes = top: 0.5 0.5 1\n  set Boundary reports = 4\nend\n");
  EXPECT_EQ(run_cli("check " + (d / "case.prm").string(), d).status, 0);
  const Result r = run_cli("run " + (d / "case.prm").string() + " -o " + (d / "out").string(), d);
  ASSERT_EQ(r.status, 0) << r.err;
  for (const std::string f : {"parameters.prm",
                              "log.txt",
                              "probes.csv",
                              "boundaries.csv",
                              "solution.pvd",
                              "solution-00000.pvtu",
                              "solution-00000.0000.vtu"})
    EXPECT_TRUE(fs::exists(d / "out" / f)) << f;
  // Every record of the PVD series names a file that exists, and there is more than one.
  const std::string pvd     = read_text((d / "out" / "solution.pvd").string());
  unsigned int      records = 0;
  for (std::size_t pos = pvd.find("file=\""); pos != std::string::npos;
       pos             = pvd.find("file=\"", pos + 1))
    {
                  const std::size_t b = pos + 6, e = pvd.find('"', b);
                  EXPECT_TRUE(fs::exists(d / "out" / pvd.substr(b, e - b))) << pvd.substr(b, e - b);
                  ++records;
    }
  EXPECT_GE(records, 2u);
  // No partial file is left behind: everything was renamed into place.
  for (const auto &e : fs::directory_iterator(d / "out"))
    EXPECT_EQ(e.path().extension(),
              e.path().extension() == ".tmp" ? ".none" : e.path().extension());
  // The bottom reaction balances the applied load: F_z = -p A = -1e-3 N (equilibrium).
  const auto rows = read_csv_rows((d / "out" / "boundaries.csv").string());
  ASSERT_FALSE(rows.empty());
  const std::vector<double> &v = rows.back();
  ASSERT_EQ(v.size(), 5u);
  EXPECT_NEAR(v[3], 1e-3, 1e-12); // b4_Fz: the support pushes up with the applied p A = 1e-3 N
                                  // (laterally confined, so the loaded area stays 1 mm^2)
}

// Requirement: a Gmsh mesh is read with its physical tags as boundary ids, and gives the same
// answer as the identical built-in mesh.
TEST(CommandLine, GmshMeshMatchesBuiltIn)
{
  const fs::path d = scratch("gmsh");
  write(d / "column.msh", column_msh);
  const std::string common = R"(
subsection Problem
  set Geometry = axisymmetric
end
subsection Material
  subsection Ground substance
    set mu = 0.5
    set lambda = 0
  end
  subsection Permeability
    set p0 = 1e-3
    set p1 = 0
  end
end
subsection Time
  set End time = 20
  set Initial step = 1
  set Maximum step = 5
end
subsection Boundary conditions
  set Displacement = 1 r 0; 2 z 0
  set Pressure = 3 1e-3
  set Fluid pressure = 3 0
end
subsection Output
  set Probes = top: 0.1 1
end
)";
  const auto        gmsh   = run_text(common + "subsection Mesh\n  set Type = gmsh\n  set File = " +
                             (d / "column.msh").string() + "\nend\n");
  const auto box = run_text(common + "subsection Mesh\n  set Type = box\n  set Box size = 0.25, 1\n"
                                     "  set Box subdivisions = 1, 2\nend\n");
  ASSERT_EQ(gmsh.probes.rows.size(), box.probes.rows.size());
  const std::size_t last = box.probes.rows.size() - 1;
  EXPECT_LT(box.probes.at(last, "top_uz"), -1e-5); // the load did compress the column
  EXPECT_NEAR(gmsh.probes.at(last, "top_uz"), box.probes.at(last, "top_uz"), 1e-12);
  EXPECT_NEAR(gmsh.probes.at(last, "top_p"), box.probes.at(last, "top_p"), 1e-12);
}

// Requirement: two MPI ranks give the one-rank answer to solver tolerance (1e-9 relative to
// each column's magnitude; the direct solver's round-off depends on the dof numbering), with a
// solute, deformation, flow, a solid-only region and the thrombus with fast lysis and
// deposition (per-direction densities at the probes compared too); both write their VTU series.
TEST(Parallel, TwoRanksMatchOne)
{
  const fs::path d = scratch("mpi");
  write(d / "case.prm", thrombosim::testing::deposition_box_case(20, 2, 5));
  // This test process has initialised MPI itself, and its environment would make a child
  // mpirun believe it is one of its ranks: start both runs from a clean environment.
  // OpenMPI refuses root unless told (CI runs as root).
  const std::string clean = thrombosim::testing::clean_environment();
  const Result      one =
    run_cli("run " + (d / "case.prm").string() + " -o " + (d / "np1").string(), d, clean);
  ASSERT_EQ(one.status, 0) << one.err;
  const Result two = run_cli("run " + (d / "case.prm").string() + " -o " + (d / "np2").string(),
                             d,
                             clean + "mpirun -np 2 ");
  ASSERT_EQ(two.status, 0) << two.err;
  EXPECT_NE(read_text((d / "np2" / "log.txt").string()).find("2 rank(s)"), std::string::npos);
  EXPECT_TRUE(fs::exists(d / "np2" / "solution-00000.0001.vtu"));
  EXPECT_TRUE(fs::exists(d / "np2" / "solution.pvd"));
  // The thrombus fields are in the ParaView output.
  const std::string pvtu = read_text((d / "np2" / "solution-00000.pvtu").string());
  for (const char *field : {"rho_f", "rho_c", "phi_s", "fibrin_stretch", "collagen_stretch"})
    EXPECT_NE(pvtu.find(std::string("Name=\"") + field + "\""), std::string::npos) << field;
  for (const std::string f : {"probes.csv",
                              "boundaries.csv",
                              "amounts.csv",
                              "probe_a_fibrin.csv",
                              "probe_b_collagen.csv"})
    {
      const auto a = read_csv_rows((d / "np1" / f).string());
      const auto b = read_csv_rows((d / "np2" / f).string());
      ASSERT_EQ(a.size(), b.size()) << f;
      ASSERT_GT(a.size(), 3u);
      const double worst = worst_column_difference(a, b);
      std::cout << f << ": largest np=1 vs np=2 difference " << worst << " of column scale"
                << std::endl;
      EXPECT_LT(worst, 1e-9) << f;
    }
}

// Requirement: the built-in meshes have the volume of their geometry: exact for the box and
// the axisymmetric annulus (2 pi r weighting), within the chord error of straight-sided cells
// for the 3D quarter annulus and quarter cylinder (8 segments per quarter: (1 - sin x / x) with
// x = pi/16 is 6.4e-3, at two refinements 4.0e-4).
TEST(Meshes, VolumesOfBuiltInGeometries)
{
  auto volume = [](const std::string &prm) {
    thrombosim::RunOptions o;
    o.input      = prm;
    o.is_text    = true;
    o.check_only = true;
    o.quiet      = true;
    o.overrides  = {"Output/Directory="};
    return thrombosim::run(o).reference_volume;
  };
  EXPECT_NEAR(volume("subsection Mesh\n set Box size = 1, 2, 3\n set Box subdivisions = 1, 2, "
                     "3\nend\n"),
              6.,
              1e-12);
  EXPECT_NEAR(volume("subsection Problem\n set Geometry = axisymmetric\nend\nsubsection Mesh\n set "
                     "Type = annulus\n set Inner radius = 0.5\n set Outer radius = 1\n set Length "
                     "= 2\nend\n"),
              M_PI * (1. - 0.25) * 2.,
              1e-12);
  const double quarter_ring = M_PI * (1. - 0.25) * 2. / 4.;
  const double v_ring       = volume("subsection Mesh\n set Type = quarter annulus\n set Inner "
                                     "radius = 0.5\n set Outer radius = 1\n set Length = 2\nend\n");
  EXPECT_LT(v_ring, quarter_ring);
  EXPECT_NEAR(v_ring / quarter_ring, 1., 7e-3);
  const double quarter_disc = M_PI * 2. / 4.;
  const double v_cyl = volume("subsection Mesh\n set Type = quarter cylinder\n set Outer radius = "
                              "1\n set Length = 2\n set Global refinements = 2\nend\n");
  EXPECT_NEAR(v_cyl / quarter_disc, 1., 2e-3);
}

// Requirement: the iterative linear solver (GMRES + ILU) gives the direct solver's answer to
// its tolerance, and it is what solves: every Newton iteration's solve iterates (a solve by the
// direct solver logs no iterations). Each linear solve to 1e-12 of |rhs|: the settlement, the
// bottom pore pressure and J - 1 at every output time equal KLU's to 1e-10 of their largest
// value (100 times the linear tolerance; measured 6.6e-13, 7.2e-14, 7.3e-14).
TEST(LinearSolver, IterativeMatchesDirect)
{
  const std::string prm   = R"(
subsection Problem
  set Geometry = axisymmetric
end
subsection Mesh
  set Box size = 0.25, 1
  set Box subdivisions = 1, 8
end
subsection Material
  subsection Permeability
    set p0 = 1e-3
    set p1 = 0
  end
end
subsection Time
  set End time = 20
  set Initial step = 1
  set Maximum step = 5
end
subsection Boundary conditions
  set Displacement = 1 r 0; 2 z 0
  set Pressure = 3 1e-4
  set Fluid pressure = 3 0
end
subsection Output
  set VTU = false
  set Probes = top: 0.1 1; bottom: 0.1 0
end
)";
  const fs::path    d     = scratch("iterative-vs-direct");
  const auto        solve = [&](const std::string &name, const std::vector<std::string> &sets) {
    thrombosim::RunOptions o = quiet_options(prm, true, sets);
    o.output_directory       = (d / name).string();
    return thrombosim::run(o);
  };
  const auto direct = solve("direct", {});
  const auto iterative =
    solve("iterative", {"Linear solver/Type=iterative", "Linear solver/Tolerance=1e-12"});
  const auto c = solve_counts((d / "iterative" / "log.txt").string());
  EXPECT_EQ(c.failed_steps, 0);
  EXPECT_GT(c.newton, 0);
  EXPECT_EQ(c.iterative_solves, c.newton) << "solves that iterated, of the Newton iterations";
  EXPECT_EQ(c.iterations, c.total_iterations);
  EXPECT_EQ(solve_counts((d / "direct" / "log.txt").string()).iterative_solves, 0);
  // The non-zero probe values: the settlement, the pore pressure at the impermeable bottom,
  // J - 1 at the top (u_z at the bottom and p at the drained top are boundary values, u_r is
  // zero: the column is laterally confined; J - 1 at the bottom, 6e-8, is below what J holds
  // of it: 2e-16 / 6e-8 = 4e-9).
  const auto &a = iterative.probes, &b = direct.probes;
  ASSERT_EQ(a.rows.size(), b.rows.size());
  ASSERT_GT(b.rows.size(), 3u);
  double worst = 0.;
  for (const auto &[column, offset] :
       std::vector<std::pair<std::string, double>>{{"top_uz", 0.}, {"bottom_p", 0.}, {"top_J", 1.}})
    {
      double scale = 0., diff = 0.;
      for (std::size_t i = 0; i < b.rows.size(); ++i)
        {
          scale = std::max(scale, std::abs(b.at(i, column) - offset));
          diff  = std::max(diff, std::abs(a.at(i, column) - b.at(i, column)));
        }
      std::cout << "  " << column << (offset != 0. ? " - 1" : "") << ": largest " << scale
                << ", iterative - direct " << diff << std::endl;
      ASSERT_GT(scale, 0.) << column;
      worst = std::max(worst, diff / scale);
    }
  std::cout << "iterative vs direct: " << worst << " of the largest value" << std::endl;
  EXPECT_LT(worst, 1e-10);
}

// ---- Issue 9: the input side. Each test fails on e03b3f3. ----

namespace
{
  /** The run_cli() of a case that might crash or hang on bad input: 120 s at most. */
  Result
  run_cli_limited(const std::string &args, const fs::path &dir, const std::string &prefix = "")
  {
    return run_cli(args, dir, prefix + "timeout -s KILL 120 ");
  }

  /** A one-line error and exit status 1 (bad input), naming every word given. */
  void
  expect_input_error(const Result &r, const std::vector<std::string> &words)
  {
    EXPECT_EQ(r.status, 1) << r.err;
    expect_one_clear_error(r, words);
  }

  /** The material point of examples/point (fibrin lysis under strip biaxial stretch). */
  std::string
  point_case()
  {
    return source_dir() + "/examples/point/strip_biaxial.prm";
  }
} // namespace

// Requirement: --help, -h and --version print the usage or the version and exit 0; -o without
// a value says that it needs a directory; `parameters` refuses an argument it does not know.
TEST(CommandLine, HelpVersionAndMisusedOptions)
{
  const fs::path d = scratch("help");
  for (const std::string a : {"--help", "-h"})
    {
      const Result r = run_cli(a, d);
      EXPECT_EQ(r.status, 0) << a << ": " << r.err;
      EXPECT_NE(read_text((d / "stdout.txt").string()).find("usage:"), std::string::npos) << a;
    }
  const Result v = run_cli("--version", d);
  EXPECT_EQ(v.status, 0) << v.err;
  EXPECT_EQ(read_text((d / "stdout.txt").string()).rfind("thrombosim ", 0), 0u);
  write(d / "case.prm", small_case);
  const std::string prm = (d / "case.prm").string();
  expect_input_error(run_cli("run " + prm + " -o", d), {"-o needs a directory"});
  expect_input_error(run_cli("point " + prm + " -o", d), {"-o needs a directory"});
  expect_input_error(run_cli("parameters --bogus", d), {"--bogus", "--markdown"});
  expect_input_error(run_cli("run " + prm + " --set \"Output/Directory=\"", d),
                     {"Output/Directory", "must not be empty"});
  for (const std::string bad : {"0", "-2", "x", "2000", ""})
    expect_input_error(run_cli("run " + prm + " --threads " + bad, d), {"--threads", "1 to 1024"});
  // --threads N sets the assembly's threads; the run's first line says how many.
  const Result t = run_cli("run " + prm + " --threads 2 -o " + (d / "threads").string(), d);
  EXPECT_EQ(t.status, 0) << t.err;
  EXPECT_NE(read_text((d / "stdout.txt").string()).find("1 rank(s) x 2 thread(s)"),
            std::string::npos);
}

// Requirement: a parameter file that starts with a UTF-8 byte-order mark reads as without it.
TEST(BadInput, ByteOrderMarkIsAccepted)
{
  const fs::path d = scratch("bom");
  write(d / "case.prm", std::string("\xEF\xBB\xBF") + small_case);
  const Result r = run_cli("check " + (d / "case.prm").string(), d);
  EXPECT_EQ(r.status, 0) << r.err;
}

// Requirement: input that is not a case (an empty file, only comments, a directory) and an
// empty Output/Directory are refused with one line, instead of running the default problem.
TEST(BadInput, NotACase)
{
  const fs::path d = scratch("notacase");
  write(d / "empty.prm", "");
  expect_input_error(
    run_cli_limited("run " + (d / "empty.prm").string() + " -o " + (d / "out").string(), d),
    {"empty.prm", "no 'set' line"});
  write(d / "comments.prm", "# a case, one day\n\n   # nothing yet\n");
  expect_input_error(run_cli_limited("check " + (d / "comments.prm").string(), d),
                     {"comments.prm", "no 'set' line"});
  fs::create_directories(d / "folder.prm");
  expect_input_error(run_cli_limited("run " + (d / "folder.prm").string(), d),
                     {"folder.prm", "is a directory"});
  write(d / "nodir.prm", std::string(small_case) + "subsection Output\n  set Directory =\nend\n");
  expect_input_error(run_cli_limited("run " + (d / "nodir.prm").string(), d),
                     {"nodir.prm", "Output/Directory", "must not be empty"});
  EXPECT_FALSE(fs::exists(d / "out"));
}

// Requirement: a solute subsection that Solutes/Names does not list, a --set into one, a
// name without its subsection and a name that is already an output column are each named
// clearly.
TEST(BadInput, SoluteSubsectionsAndNames)
{
  const fs::path    d      = scratch("solutes");
  const std::string solute = "subsection Solutes\n  subsection pl\n    set d0 = 1e-3\n  end\nend\n";
  write(d / "a.prm", std::string(small_case) + solute);
  expect_input_error(run_cli("check " + (d / "a.prm").string(), d),
                     {"a.prm", "subsection pl", "Solutes/Names", "does not list 'pl'"});
  write(d / "b.prm", small_case);
  expect_input_error(run_cli("check " + (d / "b.prm").string() + " --set \"Solutes/pl/d0=1\"", d),
                     {"Solutes/pl/d0", "not a solute", "Solutes/Names"});
  write(d / "c.prm", std::string(small_case) + "subsection Solutes\n  set Names = pl\nend\n");
  expect_input_error(run_cli("check " + (d / "c.prm").string(), d),
                     {"Solutes/pl", "needs its subsection"});
  // A name that heads another column of probes.csv or amounts.csv would duplicate it.
  for (const std::string reserved : {"p", "J", "fluid_volume", "fibrin"})
    expect_input_error(
      run_cli("check " + (d / "b.prm").string() + " --set \"Solutes/Names=" + reserved + "\"", d),
      {"Solutes/Names", "'" + reserved + "'", "output column"});
}

// Requirement: probe names are safe as CSV column and file names (letters, digits, '_', '-')
// and unique; anything else is refused.
TEST(BadInput, ProbeNames)
{
  const fs::path d = scratch("probes");
  write(d / "case.prm", small_case);
  const std::string run = "check " + (d / "case.prm").string() + " --set \"Output/Probes=";
  for (const std::string bad : {"a,b", "a b", "a\\\"b", "a/b"})
    expect_input_error(run_cli(run + bad + ": 0.5 0.5 1\"", d), {"Output/Probes", "letters"});
  expect_input_error(run_cli(run + "top: 0.5 0.5 1; top: 0.5 0.5 0\"", d),
                     {"Output/Probes", "two probes", "top"});
  EXPECT_EQ(run_cli(run + "top-1: 0.5 0.5 1; top_2: 0.5 0.5 0\"", d).status, 0);
}

// Requirement: every list of ids is read as integers, strictly: no fraction, sign or
// exponent, within the id type's range (numbers::internal_face_boundary_id is reserved), and
// none twice in a report list.
TEST(BadInput, StrictIds)
{
  const fs::path d = scratch("ids");
  write(d / "case.prm", small_case);
  const std::string check = "check " + (d / "case.prm").string() + " --set ";
  for (const std::string v : {"4.7", "4294967300", "4294967295", "-4", "4e0", "four"})
    expect_input_error(run_cli(check + "\"Output/Boundary reports=" + v + "\"", d),
                       {"Output/Boundary reports", "'" + v + "'", "integer 0 to 4294967294"});
  expect_input_error(run_cli(check + "\"Output/Boundary reports=4, 4\"", d),
                     {"Output/Boundary reports", "twice"});
  expect_input_error(run_cli(check + "\"Mesh/Solid regions=-1\"", d),
                     {"Mesh/Solid regions", "'-1'"});
  expect_input_error(run_cli(check + "\"Mesh/Solid regions=1.5\"", d),
                     {"Mesh/Solid regions", "'1.5'"});
  expect_input_error(run_cli(check + "\"Boundary conditions/Fluid pressure=5.0 0\"", d),
                     {"Fluid pressure", "'5.0'"});
  expect_input_error(run_cli(check + "\"Boundary conditions/Displacement=0 x 0; 1e0 x 0\"", d),
                     {"Displacement", "'1e0'"});
  expect_input_error(run_cli(check + "\"Mesh/Region boxes=1.5: 0 1 0 1 0 1\"", d),
                     {"Mesh/Region boxes", "'1.5'"});
  EXPECT_EQ(run_cli(check + "\"Output/Boundary reports=4, 5\"", d).status, 0);
}

// Requirement: material parameters outside their physical range (a shear modulus must be
// positive and at most 1e12 MPa; 1e-400 reads as 0) give one line naming the parameter and
// exit 1, never a solver exception. 120 s limit: the old code ran into the linear solver.
TEST(BadInput, MaterialRanges)
{
  const fs::path d = scratch("material");
  write(d / "case.prm", small_case);
  const std::string run =
    "run " + (d / "case.prm").string() + " -o " + (d / "out").string() + " --set ";
  for (const std::string v : {"1e308", "-1", "1e-400"})
    expect_input_error(run_cli_limited(run + "\"Material/Ground substance/mu=" + v + "\"", d),
                       {"mu", v});
  // mu = 0 alone is allowed (issue 25; test_first_user.cc); with lambda = 0 and no fibres the
  // solid has no stiffness at all.
  expect_input_error(run_cli_limited(run + "\"Material/Ground substance/mu=0\" --set " +
                                       "\"Material/Ground substance/lambda=0\"",
                                     d),
                     {"Material/Ground substance", "mu = lambda = 0"});
  expect_input_error(run_cli_limited(run + "\"Material/Ground substance/lambda=1e-400\"", d),
                     {"lambda", "1e-400"});
  expect_input_error(run_cli_limited(run + "\"Material/Solid region/mu=0\"", d), {"mu", "0"});
  expect_input_error(run_cli_limited(run + "\"Material/Solid region/lambda=1e300\"", d),
                     {"lambda", "1e300"});
  expect_input_error(run_cli_limited(run + "\"Thrombus/Fibrin/k1=1e300\"", d), {"k1", "1e300"});
  expect_input_error(run_cli_limited(run + "\"Material/Permeability/p1=1e300\"", d),
                     {"p1", "1e300"});
  // In the file, the message names the file too.
  write(d / "file.prm",
        std::string(small_case) +
          "subsection Material\n  subsection Ground substance\n    set mu = 1e308\n  end\nend\n");
  expect_input_error(run_cli_limited("check " + (d / "file.prm").string(), d),
                     {"file.prm", "mu", "1e308"});
}

// Requirement: Boundary conditions/Fluid pressure prescribes the bath's gauge pressure p, not
// p-tilde: with a solute held at c* the boundary's p-tilde is value - R theta Phi c*
// (MODEL.md section 7), and the reference says so.
TEST(BoundaryConditions, FluidPressureIsTheBathPressure)
{
  const double value = 0.01, c = 1.; // MPa, nmol/mm^3
  const auto   s = run_text(std::string(small_case) + R"(
subsection Solutes
  set Names = pl
  subsection pl
    set d0 = 1e-3
    set Initial concentration = 1
    set Held fixed = true
  end
end
subsection Boundary conditions
  set Pressure =
  set Fluid pressure = 5 0.01
end
subsection Output
  set Probes = top: 0.5 0.5 1
end
)");
  const double R = 8.314e-6, theta = 310., Phi = 1.; // the defaults
  // A Dirichlet value at a node of the face: exact up to the linear solve (1e-12 relative).
  EXPECT_NEAR(s.probes.at(s.probes.rows.size() - 1, "top_p"), value - R * theta * Phi * c, 1e-12);
  const fs::path d = scratch("fluidpressure");
  ASSERT_EQ(run_cli("parameters", d).status, 0);
  const std::string ref = read_text((d / "stdout.txt").string());
  const std::size_t at  = ref.find("  Fluid pressure =");
  ASSERT_NE(at, std::string::npos);
  // The entry: its line, the allowed values and the help text.
  std::size_t end = at;
  for (unsigned int i = 0; i < 3; ++i)
    end = ref.find('\n', end) + 1;
  const std::string entry = ref.substr(at, end - at);
  EXPECT_NE(entry.find("bath"), std::string::npos) << entry;
  EXPECT_NE(entry.find("not p-tilde"), std::string::npos) << entry;
  EXPECT_NE(entry.find("p - R theta Phi sum c*"), std::string::npos) << entry;
}

// Requirement: a relative Mesh/File is relative to the parameter file's folder, whatever the
// current directory.
TEST(CommandLine, MeshFileRelativeToParameterFile)
{
  const fs::path d = scratch("meshpath");
  fs::create_directories(d / "case");
  write(d / "case" / "column.msh", R"($MeshFormat
2.2 0 8
$EndMeshFormat
$Nodes
4
1 0 0 0
2 0.25 0 0
3 0.25 1 0
4 0 1 0
$EndNodes
$Elements
4
1 1 2 2 1 1 2
2 1 2 3 3 3 4
3 1 2 1 4 2 3
4 3 2 7 1 1 2 3 4
$EndElements
)");
  write(d / "case" / "case.prm", R"(
subsection Problem
  set Geometry = axisymmetric
end
subsection Mesh
  set Type = gmsh
  set File = column.msh
end
subsection Boundary conditions
  set Displacement = 1 r 0; 2 z 0
  set Fluid pressure = 3 0
end
)");
  fs::create_directories(d / "elsewhere");
  const Result r =
    run_cli("check ../case/case.prm", d, "cd " + (d / "elsewhere").string() + " && ");
  EXPECT_EQ(r.status, 0) << r.err;
}

// Requirement: an output directory that cannot be written is named (Output/Directory or -o)
// in one line, for run and point; an absolute Point/Output file is used as it is, a relative
// one in a missing folder gets the folder created. (Root may write anywhere permissions
// forbid; /proc/self is a directory nobody can create files in.)
TEST(BadInput, OutputPaths)
{
  const fs::path d = scratch("paths");
  write(d / "case.prm", small_case);
  for (const std::string mode : {"run ", "point "})
    {
      const std::string input = mode == "run " ? (d / "case.prm").string() : point_case();
      expect_input_error(run_cli_limited(mode + input + " -o /proc/self", d),
                         {"Output/Directory (or -o)", "/proc/self"});
      expect_input_error(run_cli_limited(mode + input + " -o /proc/self/x", d),
                         {"Output/Directory (or -o)", "/proc/self/x"});
      write(d / "file", "");
      expect_input_error(run_cli_limited(mode + input + " -o " + (d / "file" / "out").string(), d),
                         {"Output/Directory (or -o)", "file/out"});
    }
  const std::string point = "point " + point_case() + " --set \"Time/End time=100\" -o ";
  Result r = run_cli_limited(point + (d / "abs").string() + " --set \"Point/Output file=" +
                               (d / "elsewhere" / "p.csv").string() + "\"",
                             d);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::exists(d / "elsewhere" / "p.csv"));
  EXPECT_TRUE(fs::exists(d / "elsewhere" / "p_fibrin.csv"));
  EXPECT_TRUE(fs::exists(d / "abs" / "parameters.prm"));
  r = run_cli_limited(point + (d / "rel").string() + " --set \"Point/Output file=a/b/p.csv\"", d);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_GT(read_csv_rows((d / "rel" / "a" / "b" / "p.csv").string()).size(), 1u);
  EXPECT_TRUE(fs::exists(d / "rel" / "a" / "b" / "p_collagen_rate.csv"));
  expect_input_error(run_cli_limited(point + (d / "bad").string() +
                                       " --set \"Point/Output file=/proc/self/p.csv\"",
                                     d),
                     {"Point/Output file", "/proc/self"});
}

// Requirement: the point driver appends each row as it is computed: a run killed mid-way
// leaves its CSV files with every finished row whole (read by Python's csv module), and a
// finished run has one row per step plus t = 0.
TEST(MaterialPointFiles, RowsAppendedAsComputed)
{
  const fs::path d   = scratch("pointkill");
  const fs::path out = d / "out";
  // 6e6 s in steps of at most 50 s: over 1e5 steps, far more than the poll below waits for.
  const std::string cmd = "cd " + d.string() + " && (" + binary() + " point " + point_case() +
                          " --set \"Time/Maximum step=50\" -o " + out.string() +
                          " > log.txt 2>&1 & pid=$!; for i in $(seq 400); do"
                          " n=$(cat " +
                          (out / "point.csv").string() +
                          " 2>/dev/null | wc -l); [ \"$n\" -ge 20 ] && break; sleep 0.05; done;"
                          " kill -9 $pid; wait $pid 2>/dev/null; true)";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const std::string check = "python3 -c \"import csv, sys\n"
                            "for f, skip in ((sys.argv[1], 0), (sys.argv[2], 3)):\n"
                            "    rows = list(csv.reader(open(f)))[skip:]\n"
                            "    assert len(rows) >= 3, (f, len(rows))\n"
                            "    for r in rows[1:]:\n"
                            "        assert len(r) == len(rows[0]), (f, r)\n"
                            "        [float(x) for x in r]\n"
                            "\" " +
                            (out / "point.csv").string() + " " +
                            (out / "point_fibrin.csv").string();
  EXPECT_EQ(std::system(check.c_str()), 0);

  const Result r = run_cli_limited("point " + point_case() + " --set \"Time/End time=1000\" -o " +
                                     (d / "done").string(),
                                   d);
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string summary = read_text((d / "stdout.txt").string());
  const auto        rows    = read_csv_rows((d / "done" / "point.csv").string());
  // The last line: "thrombosim point: N steps to ..."
  const std::size_t at = summary.find("thrombosim point: ");
  ASSERT_NE(at, std::string::npos) << summary;
  EXPECT_EQ(summary.substr(at + 18, summary.find(" steps", at) - at - 18),
            std::to_string(rows.size() - 1));
  EXPECT_EQ(read_csv_rows((d / "done" / "point_collagen.csv").string()).size(), rows.size());
}

// Requirement (issue 9): a mesh too large for the machine is refused before it is built, with
// one line naming the mesh, instead of an abort inside p4est or bad_alloc; `timeout` bounds it.
TEST(BadInput, MeshTooLargeIsRefusedFast)
{
  const fs::path d = scratch("huge");
  write(d / "refined.prm",
        std::string(small_case) + "subsection Mesh\n  set Global refinements = 10\nend\n");
  expect_one_clear_error(run_cli("check " + (d / "refined.prm").string(), d, "timeout 60 "),
                         {"Mesh:", "GB", "Check size"});
  write(d / "subdivided.prm",
        std::string(small_case) + "subsection Mesh\n  set Box subdivisions = 1e9, 1, 1\nend\n");
  expect_one_clear_error(run_cli("check " + (d / "subdivided.prm").string(), d, "timeout 60 "),
                         {"Mesh:", "cells"});
  write(d / "cube.prm",
        std::string(small_case) + "subsection Mesh\n  set Box subdivisions = 200, 200, 200\nend\n");
  expect_one_clear_error(run_cli("check " + (d / "cube.prm").string(), d, "timeout 60 "),
                         {"Mesh:", "GB"});
}

// Requirement (issue 9): a run that would need more than Time/Maximum steps is refused at
// once (End time = 1e300 ran forever), and the size of the problem is printed first.
TEST(BadInput, EndlessRunIsRefused)
{
  const fs::path d = scratch("endless");
  write(d / "case.prm", std::string(small_case) + "subsection Time\n  set End time = 1e300\nend\n");
  expect_one_clear_error(run_cli("run " + (d / "case.prm").string() + " -o " + (d / "out").string(),
                                 d,
                                 "timeout 60 "),
                         {"Time/Maximum steps", "needs at least"});
  write(d / "ok.prm", small_case);
  const Result r = run_cli("run " + (d / "ok.prm").string() + " -o " + (d / "out2").string(), d);
  EXPECT_EQ(r.status, 0);
  const std::string out = read_text((d / "stdout.txt").string());
  EXPECT_NE(out.find("cells"), std::string::npos) << out;
  EXPECT_NE(out.find("dofs"), std::string::npos) << out;
}

// Requirement (issue 9): solid regions must name cells, and the mixture/solid interface is
// not a boundary that can be reported.
TEST(BadInput, SolidRegionsAndInterfaceReports)
{
  const fs::path    d = scratch("regions");
  const std::string base =
    std::string(small_case) + "subsection Mesh\n  set Region boxes = 1: 0 1 0 1 0.5 1\n";
  write(d / "none.prm", base + "  set Solid regions = 7\nend\n");
  expect_one_clear_error(run_cli("check " + (d / "none.prm").string(), d),
                         {"Mesh/Solid regions", "7"});
  write(d / "iface.prm",
        base + "  set Solid regions = 1\nend\nsubsection Output\n  set Boundary reports = "
               "100\nend\n");
  expect_one_clear_error(run_cli("check " + (d / "iface.prm").string(), d),
                         {"Output/Boundary reports", "interface"});
}

// Requirement (issue 9): a step load that no cut can help says so after three cuts, and the
// run ends with one clear line (exit 3) rather than a silent series of cuts.
TEST(BadInput, UselessCutsAreExplained)
{
  const fs::path d = scratch("cuts");
  write(d / "case.prm",
        std::string(small_case) +
          "subsection Newton\n  set Max iterations = 1\nend\nsubsection Time\n  set Minimum "
          "step = 0.05\nend\n");
  const Result r = run_cli("run " + (d / "case.prm").string() + " -o " + (d / "out").string(), d);
  EXPECT_EQ(r.status, 3) << r.err;
  const std::string log = read_text((d / "out" / "log.txt").string());
  EXPECT_NE(log.find("3 cuts in a row have not helped"), std::string::npos);
  EXPECT_NE(log.find("Newton/Max iterations = 1"), std::string::npos);
}

// Requirement (issue 9): on two ranks an unwritable output directory ends both ranks with the
// same one-line message (rank 1 used to wait in MPI_Barrier for ever); `timeout` bounds it.
TEST(BadInput, UnwritableOutputOnTwoRanks)
{
  const fs::path d = scratch("np2-unwritable");
  write(d / "case.prm", small_case);
  const Result r = run_cli("run " + (d / "case.prm").string() + " -o /proc/self/nothing",
                           d,
                           "env -i PATH=/usr/bin:/bin OMPI_ALLOW_RUN_AS_ROOT=1 "
                           "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1 "
                           "timeout 120 mpirun -np 2 ");
  EXPECT_NE(r.status, 124) << "timed out: a rank hung";
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("Output/Directory"), std::string::npos) << r.err;
}

// Requirement (issue 11): the occlusive thrombus (wall, stages, fibres, two solutes) on two
// MPI ranks gives the one-rank answer: every probe, amount and per-direction table to 1e-8
// of its column scale (direct solver; MPI sums reorder only round-off), on a coarse mesh.
TEST(ParallelThrombus, TwoRanksGiveTheOneRankAnswer)
{
  const fs::path    d     = scratch("np2-thrombus");
  const std::string sets  = " --set 'Mesh/Vessel/Thrombus radial cells=4' --set "
                            "'Mesh/Vessel/Wall radial cells=1' --set 'Mesh/Vessel/Thrombus axial "
                            "cells=4' --set 'Mesh/Vessel/Wall axial cells=2' --set "
                            "'Time/Maximum step=172800' --set 'Output/VTU=false' --set "
                            "'Output/Probes=axis: 0 0; wall: 0.55 0; end: 0.3 1.9'";
  const std::string clean = thrombosim::testing::clean_environment();
  const std::string prm   = source_dir() + "/examples/thrombus/thrombus.prm";
  const Result      one   = run_cli("run " + prm + " -o " + (d / "np1").string() + sets, d, clean);
  ASSERT_EQ(one.status, 0) << one.err;
  const Result two =
    run_cli("run " + prm + " -o " + (d / "np2").string() + sets, d, clean + "mpirun -np 2 ");
  ASSERT_EQ(two.status, 0) << two.err;
  EXPECT_NE(read_text((d / "np2" / "log.txt").string()).find("2 rank(s)"), std::string::npos);
  for (const std::string f :
       {"probes.csv", "boundaries.csv", "amounts.csv", "probe_wall_collagen.csv"})
    {
      const auto a = read_csv_rows((d / "np1" / f).string());
      const auto b = read_csv_rows((d / "np2" / f).string());
      ASSERT_EQ(a.size(), b.size()) << f;
      ASSERT_GT(a.size(), 10u);
      const double worst = worst_column_difference(a, b);
      std::cout << "thrombus " << f << ": largest np=1 vs np=2 difference " << worst
                << " of column scale" << std::endl;
      EXPECT_LT(worst, 1e-8) << f;
    }
}

// Requirement (issue 9): on a terminal the progress line is redrawn in place, while the
// failed-step and final lines, and a fatal error, each stand on a line of their own (run
// under a pseudo-terminal with script(1)).
TEST(CommandLine, TerminalProgressAndMessages)
{
  const fs::path d = scratch("tty");
  write(d / "ok.prm", small_case);
  const std::string out = (d / "tty.txt").string();
  const std::string cmd = "script -qec '" + binary() + " run " + (d / "ok.prm").string() + " -o " +
                          (d / "out").string() + "' " + out + " > /dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const std::string text = read_text(out);
  EXPECT_NE(text.find("\r"), std::string::npos) << "no progress line redrawn";
  // "done:" starts a line (after the progress line was cleared) and ends with a newline.
  const auto done = text.find("done:");
  ASSERT_NE(done, std::string::npos) << text;
  EXPECT_TRUE(text.substr(done - 3, 3) == "\033[K" || text[done - 1] == '\n')
    << text.substr(done > 40 ? done - 40 : 0, 60);
  EXPECT_NE(text.find('\n', done), std::string::npos);
  // A fatal error after progress lines is not glued onto them.
  write(d / "fail.prm",
        std::string(small_case) + "subsection Newton\n  set Max iterations = 1\nend\nsubsection "
                                  "Time\n  set Minimum step = 0.25\nend\n");
  const std::string out2 = (d / "tty2.txt").string();
  const std::string cmd2 = "script -qec '" + binary() + " run " + (d / "fail.prm").string() +
                           " -o " + (d / "out2").string() + "' " + out2 + " > /dev/null 2>&1";
  const int rc2 = std::system(cmd2.c_str()); // the run fails: its status is script's
  (void)rc2;
  const std::string t2  = read_text(out2);
  const auto        err = t2.find("error:");
  ASSERT_NE(err, std::string::npos) << t2;
  const auto line_start = t2.rfind('\n', err);
  const auto cr         = t2.rfind('\r', err);
  EXPECT_TRUE(line_start != std::string::npos &&
              (cr == std::string::npos || cr < line_start || cr + 1 >= err - 1))
    << t2.substr(err > 80 ? err - 80 : 0, 120);
}

// Requirement (issue 9): the ETA is right from the start, also while the step still grows:
// it is the remaining steps of the step-growth model (printed with it) times the wall time
// per step. The predicted steps, at every tenth step of a run with growing steps and
// must-points (examples/terzaghi), are within 25 % of the steps the run then took (the
// old estimate, elapsed / t * (T - t), was off by orders while the step grew).
TEST(CommandLine, EtaFromTheStepModel)
{
  const fs::path d = scratch("eta");
  const Result   r = run_cli("run " + source_dir() + "/examples/terzaghi/terzaghi.prm -o " +
                             (d / "out").string() + " --set Output/VTU=false",
                           d);
  ASSERT_EQ(r.status, 0) << r.err;
  std::istringstream  log(read_text((d / "out" / "log.txt").string()));
  std::vector<double> predicted;
  for (std::string line; std::getline(log, line);)
    {
      const auto open = line.find(" s ("), close = line.find(" steps)");
      if (line.rfind("step ", 0) == 0 && open != std::string::npos && close != std::string::npos)
        predicted.push_back(std::stod(line.substr(open + 4, close - open - 4)));
    }
  ASSERT_GT(predicted.size(), 50u);
  const std::size_t n = predicted.size();
  for (std::size_t k = 0; k + 10 < n; k += 10)
    {
      const double actual = n - 1 - k;
      EXPECT_NEAR(predicted[k], actual, 0.25 * actual) << "after step " << k + 1;
    }
}
