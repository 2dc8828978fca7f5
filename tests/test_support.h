#pragma once

// Helpers shared by the tests: run a case given as parameter text, read files.

#include <thrombosim/problems/material_point.h>
#include <thrombosim/thrombosim.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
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
          for (std::string c; std::getline(ls, c, ',');)
            r.push_back(std::stod(c));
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

  inline double
  jacobian_error_text(const std::string              &text,
                      const std::vector<std::string> &overrides,
                      const unsigned int              steps,
                      const double                    perturbation)
  {
    RunOptions o;
    o.input     = text;
    o.is_text   = true;
    o.overrides = overrides;
    o.quiet     = true;
    return jacobian_error(o, steps, perturbation);
  }
} // namespace thrombosim::testing
