// What a new user meets first (issue 25): a parameter file named without a folder, a run in a
// folder that holds the user's own files, a killed short run, a mesh without an interface,
// binary input, a zero shear modulus. Each test fails on the behaviour the issue reports.

#include "../test_support.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

using namespace thrombosim::testing;
namespace fs = std::filesystem;

namespace
{
  void
  write(const fs::path &p, const std::string &text)
  {
    std::ofstream(p, std::ios::binary) << text;
  }

  unsigned int
  count(const std::string &s, const std::string &what)
  {
    unsigned int n = 0;
    for (auto i = s.find(what); i != std::string::npos; i = s.find(what, i + 1))
      ++n;
    return n;
  }

  const char *column_case = R"(subsection Problem
  set Geometry = axisymmetric
end
subsection Mesh
  set Type = gmsh
  set File = column.msh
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
  set End time = 2
  set Initial step = 1
end
subsection Boundary conditions
  set Displacement = 1 r 0; 2 z 0
  set Pressure = 3 1e-3
  set Fluid pressure = 3 0
end
)";

  /** A unit box in confined compression under a follower pressure on its top (id 5). */
  std::string
  box_case(const std::string &ground, const std::string &time)
  {
    return R"(subsection Mesh
  set Type = box
  set Box size = 1, 1, 1
  set Box subdivisions = 1, 1, 2
end
subsection Material
  subsection Ground substance
)" + ground +
           R"(
  end
  subsection Permeability
    set p0 = 1e-3
    set p1 = 0
  end
end
subsection Time
)" + time + R"(
end
subsection Boundary conditions
  set Displacement = 0 x 0; 1 x 0; 2 y 0; 3 y 0; 4 z 0
  set Pressure = 5 1e-3
  set Fluid pressure = 5 0
end
subsection Output
  set Probes = top: 0.5 0.5 1
end
)";
  }
} // namespace

// Requirement: in the case's own folder, `thrombosim check case.prm` and `run case.prm` (a bare
// name, as most people type it) find the Gmsh mesh the file names relative to itself, and the
// parameters written with the results name the mesh by its absolute path.
TEST(FirstUser, BareParameterFileNameFindsItsMesh)
{
  const fs::path d = scratch_directory("first-user-bare");
  write(d / "column.msh", column_msh);
  write(d / "case.prm", column_case);
  const CliResult c = run_cli("check case.prm", d, "cd " + d.string() + " && ");
  EXPECT_EQ(c.status, 0) << c.err;
  EXPECT_NE(c.out.find("case.prm is valid"), std::string::npos) << c.out;
  const CliResult r = run_cli("run case.prm -o out", d, "cd " + d.string() + " && ");
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string used = read_text((d / "out" / "parameters.prm").string());
  EXPECT_NE(used.find((d / "column.msh").lexically_normal().string()), std::string::npos) << used;
  // The same from a subfolder: ../case.prm.
  fs::create_directories(d / "sub");
  const CliResult s = run_cli("check ../case.prm", d, "cd " + (d / "sub").string() + " && ");
  EXPECT_EQ(s.status, 0) << s.err;
}

// Requirement: a fresh run in a folder removes only the checkpoints it recognises as its own
// (step-NNNNNNNN folders of rank files with the checkpoint header), keeps everything else in
// checkpoints/ and says what it kept.
TEST(FirstUser, FreshRunKeepsWhatIsNotItsCheckpoint)
{
  const fs::path    d   = scratch_directory("first-user-checkpoints");
  const std::string prm = box_case("    set mu = 0.5\n    set lambda = 0.2",
                                   "  set End time = 2\n  set Initial step = 0.5");
  write(d / "case.prm", prm);
  // An earlier run leaves its own checkpoints (every step; the newest two are kept).
  const CliResult first =
    run_cli("run case.prm -o . --set \"Checkpoint/Every steps=1\"", d, "cd " + d.string() + " && ");
  ASSERT_EQ(first.status, 0) << first.err;
  std::vector<fs::path> own;
  for (const auto &e : fs::directory_iterator(d / "checkpoints"))
    own.push_back(e.path());
  ASSERT_EQ(own.size(), 2u);
  // The user's own files beside them, one in a folder named like a checkpoint.
  write(d / "checkpoints" / "mydata.txt", "mine\n");
  fs::create_directories(d / "checkpoints" / "step-00000099");
  write(d / "checkpoints" / "step-00000099" / "rank-0000.ckpt", "not a checkpoint\n");
  // A fresh run that writes no checkpoints of its own.
  const CliResult second = run_cli("run case.prm -o . --set \"Checkpoint/At must points=false\" "
                                   "--set \"Checkpoint/Every seconds=0\"",
                                   d,
                                   "cd " + d.string() + " && ");
  ASSERT_EQ(second.status, 0) << second.err;
  for (const auto &p : own)
    EXPECT_FALSE(fs::exists(p)) << p << ": the earlier run's checkpoint is still there";
  EXPECT_EQ(read_text((d / "checkpoints" / "mydata.txt").string()), "mine\n");
  EXPECT_TRUE(fs::exists(d / "checkpoints" / "step-00000099" / "rank-0000.ckpt"));
  const std::string said = "kept 2 entries of ./checkpoints that are not thrombosim checkpoints: "
                           "mydata.txt, step-00000099";
  EXPECT_NE(second.out.find(said), std::string::npos) << second.out;
  EXPECT_NE(read_text((d / "log.txt").string()).find(said), std::string::npos);
}

// Requirement: with the default Checkpoint settings a run writes a checkpoint at every
// must-point, so a run killed after one (a run far shorter than Every seconds) resumes from it
// and ends with the uninterrupted run's tables.
TEST(FirstUser, DefaultCheckpointsAtMustPoints)
{
  const fs::path    d   = scratch_directory("first-user-must-points");
  const std::string prm = box_case("    set mu = 0.5\n    set lambda = 0.2",
                                   "  set End time = 3\n  set Initial step = 0.5\n"
                                   "  set Must points = 1, 2");
  write(d / "case.prm", prm);
  const std::string cd   = "cd " + d.string() + " && ";
  const CliResult   full = run_cli("run case.prm -o full", d, cd);
  ASSERT_EQ(full.status, 0) << full.err;
  const std::string log = read_text((d / "full" / "log.txt").string());
  EXPECT_EQ(count(log, "(Checkpoint/At must points;"), 2u) << log;
  // The step that ends at the must-point t = 2, from the log's "checkpoint after step K at t = 2".
  const auto at = log.find(" at t = 2 (Checkpoint/At must points;");
  ASSERT_NE(at, std::string::npos) << log;
  const auto        from = log.rfind("checkpoint after step ", at) + 22;
  const std::string k    = log.substr(from, at - from);
  // Killed by the process itself in the step after it (THROMBOSIM_FAULT=step:n kills at the
  // n-th converged step, before it is recorded: doc/running.md).
  const CliResult killed =
    run_cli("run case.prm -o killed",
            d,
            cd + clean_environment("THROMBOSIM_FAULT=step:" + std::to_string(std::stoi(k) + 1)));
  ASSERT_NE(killed.status, 0) << "the run was not killed: " << killed.out;
  ASSERT_TRUE(fs::exists(d / "killed" / "checkpoints")) << "nothing to resume from";
  const CliResult resumed = run_cli("run case.prm -o killed --resume", d, cd);
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  EXPECT_NE(read_text((d / "killed" / "log.txt").string()).find("restarting from checkpoint"),
            std::string::npos);
  EXPECT_EQ(read_text((d / "killed" / "probes.csv").string()),
            read_text((d / "full" / "probes.csv").string()));
}

// Requirement: a column that has no value has none: with solid regions but no mixture cell
// beside one, amounts.csv's interface tractions are empty fields on every row, never the
// sentinel -1.79769313486232e+308.
TEST(FirstUser, NoInterfaceNoSentinel)
{
  const fs::path    d   = scratch_directory("first-user-no-interface");
  const std::string prm = R"(subsection Mesh
  set Type = box
  set Box size = 1, 1, 1
  set Box subdivisions = 1, 1, 2
  set Solid regions = 0
end
subsection Time
  set End time = 1
  set Initial step = 0.5
end
subsection Boundary conditions
  set Displacement = 4 x 0; 4 y 0; 4 z 0; 5 z -0.01
end
)";
  write(d / "case.prm", prm);
  const CliResult r = run_cli("run case.prm -o out", d, "cd " + d.string() + " && ");
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string amounts = read_text((d / "out" / "amounts.csv").string());
  EXPECT_EQ(amounts.find("e+308"), std::string::npos) << amounts;
  std::istringstream in(amounts);
  std::string        header, row;
  std::getline(in, header);
  std::vector<std::string> columns;
  {
    std::stringstream hs(header);
    for (std::string c; std::getline(hs, c, ',');)
      columns.push_back(c);
  }
  const auto shear = std::find(columns.begin(), columns.end(), "interface_max_shear");
  ASSERT_NE(shear, columns.end()) << header;
  unsigned int rows = 0;
  while (std::getline(in, row))
    {
      std::vector<std::string> fields;
      std::stringstream        rs(row);
      for (std::string c; std::getline(rs, c, ',');)
        fields.push_back(c);
      fields.resize(columns.size()); // trailing empty fields
      EXPECT_EQ(fields[shear - columns.begin()], "") << row;
      EXPECT_EQ(fields[shear - columns.begin() + 1], "") << row;
      ++rows;
    }
  EXPECT_EQ(rows, 3u);
}

// Requirement: a parameter file of random bytes is refused with one line in which every
// non-printable byte is quoted (\xNN), and a 5000-character value is cut: no terminal control
// character reaches the user's terminal.
TEST(FirstUser, BinaryInputIsQuoted)
{
  const fs::path d = scratch_directory("first-user-binary");
  std::mt19937   random(25);
  std::string    bytes;
  for (int i = 0; i < 600; ++i)
    bytes += static_cast<char>(random() % 256);
  bytes = "set " + bytes + "\x1b[2J\x07\x7f";
  write(d / "binary.prm", bytes);
  write(d / "long.prm", "subsection Time\n  set End time = " + std::string(5000, 'x') + "\nend\n");
  for (const char *name : {"binary.prm", "long.prm"})
    {
      const CliResult r = run_cli(std::string("check ") + name, d, "cd " + d.string() + " && ");
      EXPECT_EQ(r.status, 1) << r.err;
      ASSERT_FALSE(r.err.empty());
      EXPECT_EQ(r.err.back(), '\n');
      const std::string line = r.err.substr(0, r.err.size() - 1);
      for (const char c : line)
        {
          const auto b = static_cast<unsigned char>(c);
          EXPECT_TRUE(b >= 0x20 && b != 0x7f) << name << ": byte " << int(b) << " in " << line;
        }
      EXPECT_NE(line.find(name), std::string::npos) << line;
      EXPECT_LT(line.size(), 2200u) << name;
    }
}

// Requirement: mu = 0 is accepted where the problem is well posed: a fibre-only material at a
// prescribed F gives the closed-form fibre stress, and lambda alone carries confined
// compression to its closed-form drained stretch; mu = lambda = 0 without fibres is refused.
TEST(FirstUser, ZeroShearModulus)
{
  // (a) Fibrin alone (k2 = 0, one generation at IV_g = 1, lambda_p = 1) under F = diag(l, 1, 1):
  // IV = 1 + (l^2 - 1) N_x^2, W' = k1/2 (IV - 1), and with sum_b w N_x^4 = 1/5 (MODEL.md
  // section 3) sigma_xx = l k1 (l^2 - 1) / 5.
  const double                   l = 1.2, k1 = 0.01;
  const thrombosim::PointSummary p = run_point_text(R"(subsection Material
  subsection Ground substance
    set mu = 0
    set lambda = 0
  end
end
subsection Thrombus
  set Fibres = true
  set Plasmin concentration = 0
  set Fibroblast concentration = 0
  set Active stress = 0
  subsection Fibrin
    set k1 = 0.01
  end
end
subsection Point
  set Axis x = stretch 1.2
  set Axis y = stretch 1
  set Axis z = stretch 1
end
subsection Time
  set End time = 1
  set Initial step = 1
end
)");
  const std::size_t              n = p.point.rows.size() - 1;
  // The microsphere's fourth moment is exact to round-off: the stress to 1e-12 relative.
  EXPECT_NEAR(p.point.at(n, "sigma_xx"), l * k1 * (l * l - 1.) / 5., 1e-12 * k1);

  // (b) mu = 0, lambda alone, drained confined compression under the follower pressure P:
  // sigma_zz = lambda ln(l_z) / l_z = -P. Q1 on one cell across: every node lies on an x and a
  // y face, so the rollers fix every lateral displacement and the problem is one-dimensional
  // (with Q2 the mid-face nodes' shear modes have no stiffness at mu = 0: see (d)). Q1 holds
  // the homogeneous state exactly; after 40 consolidation times the transient is below 1e-15.
  const double      lambda = 0.2, P = 1e-3;
  const std::string q1 = "subsection Finite element\n  set Displacement degree = 1\nend\n";
  const auto        s  = run_text(
    q1 + box_case("    set mu = 0\n    set lambda = 0.2",
                  "  set End time = 2e5\n  set Initial step = 1e3\n  set Maximum step = 5e4"));
  double lz = 1.;
  for (int i = 0; i < 50; ++i) // Newton on f(l) = lambda ln l / l + P
    lz -= (lambda * std::log(lz) / lz + P) / (lambda * (1. - std::log(lz)) / (lz * lz));
  const std::size_t last = s.probes.rows.size() - 1;
  EXPECT_NEAR(s.probes.at(last, "top_uz"), lz - 1., 1e-9);

  // (c) mu = lambda = 0 without fibres: refused, naming the parameters.
  const fs::path d = scratch_directory("first-user-zero-mu");
  write(d / "case.prm",
        box_case("    set mu = 0\n    set lambda = 0",
                 "  set End time = 1\n  set Initial step = 1"));
  const CliResult r = run_cli("check case.prm", d, "cd " + d.string() + " && ");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("Material/Ground substance: mu = lambda = 0"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("case.prm"), std::string::npos) << r.err;

  // (d) mu = 0 where the stiffness is singular (Q2: the shear modes of the mid-face nodes):
  // the run stops at its first step with status 3 (what the parameter's help text says).
  write(d / "q2.prm",
        box_case("    set mu = 0\n    set lambda = 0.2",
                 "  set End time = 1\n  set Initial step = 1\n  set Minimum step = 0.25"));
  const CliResult q2 = run_cli("run q2.prm -o q2", d, "cd " + d.string() + " && ");
  EXPECT_EQ(q2.status, 3) << q2.err;
  EXPECT_NE(q2.err.find("cannot continue at t = 0.000e+00"), std::string::npos) << q2.err;
}
