#pragma once

// Helpers shared by the tests: run a case given as parameter text, read files.

#include <thrombosim/problems/material_point.h>
#include <thrombosim/thrombosim.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <sys/wait.h>
#include <vector>

namespace thrombosim::testing
{
  inline std::string
  source_dir()
  {
    const char *s = std::getenv("THROMBOSIM_SOURCE");
    return s ? s : THROMBOSIM_SOURCE_DIR;
  }

  inline std::string
  binary()
  {
    const char *s = std::getenv("THROMBOSIM_BIN");
    return s ? s : THROMBOSIM_BINARY;
  }

  inline std::string
  read_text(const std::string &path)
  {
    std::ifstream in(path);
    if (!in)
      throw std::runtime_error("cannot read " + path);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
  }

  /**
   * An empty folder for a test's files, under the build folder (the tests' working
   * directory), not a shared /tmp: two build folders' suites running at once must not clobber
   * each other's files.
   */
  inline std::filesystem::path
  scratch_directory(const std::string &name)
  {
    const std::filesystem::path d = std::filesystem::current_path() / "test-scratch" / name;
    std::filesystem::remove_all(d);
    std::filesystem::create_directories(d);
    return d;
  }

  /**
   * A Gmsh 2.2 mesh of the axisymmetric column [0, 0.25] x [0, 1] as 1 x 2 quads; physical
   * tags 1 mantle (r = 0.25), 2 bottom, 3 top, cells 7.
   */
  inline const char *column_msh = R"($MeshFormat
2.2 0 8
$EndMeshFormat
$Nodes
6
1 0 0 0
2 0.25 0 0
3 0.25 0.5 0
4 0 0.5 0
5 0.25 1 0
6 0 1 0
$EndNodes
$Elements
7
1 1 2 2 1 1 2
2 1 2 3 3 5 6
3 1 2 1 4 2 3
4 1 2 1 5 3 5
5 1 2 0 6 4 1
6 3 2 7 1 1 2 3 4
7 3 2 7 1 4 3 5 6
$EndElements
)";

  /**
   * The linear solves of a run, from its log.txt: the "done:" line's Newton iterations (one
   * linear solve each), failed steps and linear iterations, the per-solve lines "linear
   * solver: N iterations" (an iterative solve writes one, a direct solve none), and whether
   * Linear solver/Type = auto gave the iterative solver up ("... from here on"). -1: not in
   * the log.
   */
  struct SolveCounts
  {
    long newton = -1, failed_steps = -1, total_iterations = -1;
    long iterative_solves = 0, iterations = 0;
    bool fell_back = false;
  };

  inline SolveCounts
  solve_counts(const std::string &log_path)
  {
    const std::string log = read_text(log_path);
    SolveCounts       c;
    std::smatch       m;
    if (std::regex_search(
          log, m, std::regex("done: \\d+ steps, (\\d+) Newton iterations, (\\d+) failed steps, ")))
      {
        c.newton       = std::stol(m[1]);
        c.failed_steps = std::stol(m[2]);
        c.total_iterations =
          std::regex_search(log, m, std::regex("failed steps, (\\d+) linear iterations")) ?
            std::stol(m[1]) :
            0;
      }
    std::istringstream lines(log);
    const std::regex   solve("    linear solver: (\\d+) iterations");
    for (std::string line; std::getline(lines, line);)
      if (std::regex_match(line, m, solve))
        {
          ++c.iterative_solves;
          c.iterations += std::stol(m[1]);
        }
    c.fell_back = log.find(" from here on") != std::string::npos;
    return c;
  }

  /** What a run of the program gave. */
  struct CliResult
  {
    int         status = 0; // exit status, or 128 + signal
    std::string out, err;
  };

  /**
   * Runs "thrombosim ARGS" in the shell after @p prefix (env, mpirun, timeout); its standard
   * output and error go to stdout.txt and stderr.txt of @p dir.
   */
  inline CliResult
  run_cli(const std::string &args, const std::filesystem::path &dir, const std::string &prefix = "")
  {
    const std::string out = (dir / "stdout.txt").string(), err = (dir / "stderr.txt").string();
    const std::string cmd = prefix + binary() + " " + args + " > " + out + " 2> " + err;
    const int         rc  = std::system(cmd.c_str());
    CliResult         r;
    r.status = WIFEXITED(rc) ? WEXITSTATUS(rc) : 128 + WTERMSIG(rc);
    r.out    = std::filesystem::exists(out) ? read_text(out) : "";
    r.err    = std::filesystem::exists(err) ? read_text(err) : "";
    return r;
  }

  /**
   * A command prefix that starts a child from a clean environment: this test process has
   * initialised MPI, and its environment would make a child mpirun believe it is one of its
   * ranks. OpenMPI refuses root unless told (CI runs as root). @p extra: more VAR=value words.
   * The sanitizers' options are kept.
   */
  inline std::string
  clean_environment(const std::string &extra = "")
  {
    const char *path = std::getenv("PATH");
    std::string env  = std::string("env -i PATH=") + (path ? path : "/usr/bin:/bin") +
                      " HOME=/tmp OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1"
                      " OMPI_MCA_rmaps_base_oversubscribe=1 ";
    // The sanitizer build's options (scripts/test --sanitize) reach the children too.
    for (const char *name : {"ASAN_OPTIONS", "UBSAN_OPTIONS"})
      if (const char *v = std::getenv(name))
        env += std::string(name) + "='" + v + "' ";
    return env + extra + (extra.empty() ? "" : " ");
  }

  /**
   * A case of the whole thrombus material on 12 cells of a unit box, the upper half a
   * solid-only region: a solute, deformation, flow, fast lysis and deposition, two probes and
   * three boundary reports (the parallel and restart tests' case), the reactions integrated by
   * the trapezoidal rule. Time in s.
   */
  inline std::string
  deposition_box_case(const int end_time, const int initial_step, const int max_step)
  {
    return std::string(R"(
subsection Mesh
  set Type = box
  set Box size = 1, 1, 1
  set Box subdivisions = 2, 2, 3
  set Region boxes = 1: 0 1 0.5 1 0 1
  set Solid regions = 1
end
subsection Material
  subsection Ground substance
    set mu = 0.5
    set lambda = 0.3
  end
  subsection Permeability
    set p0 = 1e-3
    set p1 = 2e-3
  end
end
subsection Time
  set End time = )" + std::to_string(end_time) +
                       R"(
  set Initial step = )" +
                       std::to_string(initial_step) + R"(
  set Maximum step = )" +
                       std::to_string(max_step) + R"(
end
subsection Load curves
  set Curves = ramp: 0 0, 10 1
end
subsection Solutes
  set Names = pl
  subsection pl
    set d0 = 1e-3
    set d1 = 1e-3
    set Initial concentration = 1e-3
  end
end
subsection Boundary conditions
  set Displacement = 0 x 0; 2 y 0; 4 z 0; 1 x 0.1 ramp
  set Pressure = 5 0.01 ramp
  set Fluid pressure = 5 0; 3 0
  set Concentration = 5 pl 2.5e-3
end
subsection Thrombus
  set Fibres = true
  set Plasmin solute = pl
  set Fibroblast concentration = 1e-3
  # the rates at t_n are history: a restart must carry them (checkpoint format 2)
  set Reaction integration = trapezoidal
  subsection Fibrin
    set Rate constant = 20
  end
  subsection Collagen
    set Rate constant = 0.1
  end
end
subsection Output
  set Probes = a: 0.3 0.4 0.9; b: 0.9 0.1 0.2
  set Boundary reports = 1, 4, 5
end
)");
  }

  /** The numeric rows of a CSV file written by a run ('#' lines and the header skipped). */
  inline std::vector<std::vector<double>>
  read_csv_rows(const std::string &path)
  {
    std::vector<std::vector<double>> rows;
    std::istringstream               in(read_text(path));
    std::string                      line;
    while (std::getline(in, line) && !line.empty() && line[0] == '#')
      continue;
    // line is the header
    while (std::getline(in, line))
      if (!line.empty())
        {
          std::vector<double> r;
          std::stringstream   ls(line);
          // An empty field is a value that does not exist (io/tables.cc): NaN.
          for (std::string c; std::getline(ls, c, ',');)
            r.push_back(c.empty() ? std::numeric_limits<double>::quiet_NaN() : std::stod(c));
          if (!line.empty() && line.back() == ',')
            r.push_back(std::numeric_limits<double>::quiet_NaN());
          rows.push_back(r);
        }
    return rows;
  }

  /** Options of a quiet run that writes no files: @p input is a file name or, if @p is_text, the
   * parameter text itself. */
  inline RunOptions
  quiet_options(const std::string              &input,
                const bool                      is_text,
                const std::vector<std::string> &overrides = {})
  {
    RunOptions o;
    o.input     = input;
    o.is_text   = is_text;
    o.overrides = overrides;
    o.overrides.push_back("Output/Directory=");
    o.quiet = true;
    return o;
  }

  inline RunSummary
  run_text(const std::string &text, const std::vector<std::string> &overrides = {})
  {
    return run(quiet_options(text, true, overrides));
  }

  /** The material-point driver on parameter text, writing no files. */
  inline PointSummary
  run_point_text(const std::string &text, const std::vector<std::string> &overrides = {})
  {
    return run_material_point(quiet_options(text, true, overrides));
  }

  /** jacobian_error() on parameter text; @p report gets its line per field block. */
  inline double
  jacobian_error_text(const std::string              &text,
                      const std::vector<std::string> &overrides,
                      const unsigned int              steps,
                      const double                    perturbation,
                      std::string                    *report = nullptr)
  {
    RunOptions o;
    o.input     = text;
    o.is_text   = true;
    o.overrides = overrides;
    o.quiet     = true;
    return jacobian_error(o, steps, perturbation, report);
  }
} // namespace thrombosim::testing
