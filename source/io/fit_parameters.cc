/**
 * @file
 * The Fit section of `thrombosim fit` (io/fit_parameters.h): its parameters, each visited once
 * (base/parameter_visitor.h) to declare and to read it, the checks of what was read, and the
 * measured curves.
 */

#include <deal.II/base/parameter_handler.h>

#include <thrombosim/base/exceptions.h>
#include <thrombosim/base/parameter_visitor.h>
#include <thrombosim/base/text.h>
#include <thrombosim/io/fit_parameters.h>
#include <thrombosim/io/parameters.h>

#include "parameters_internal.h"

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace thrombosim::fit
{
  using dealii::ParameterHandler;
  using parameters_internal::inf;
  using parameters_internal::shortest;

  namespace
  {
    std::string
    read_file(const std::string &file)
    {
      std::error_code ec;
      if (std::filesystem::is_directory(file, ec))
        throw InputError("'" + file + "' is a directory, not a parameter file");
      std::ifstream in(file, std::ios::binary);
      if (!in)
        throw InputError("cannot open parameter file '" + file + "'");
      std::ostringstream s;
      s << in.rdbuf();
      return s.str();
    }

    std::vector<std::string>
    sample_names(const std::string &text, const std::vector<std::string> &overrides)
    {
      ParameterHandler pre;
      pre.enter_subsection("Fit");
      pre.declare_entry("Samples", "", dealii::Patterns::Anything());
      pre.leave_subsection();
      pre.parse_input_from_string(text, "", true);
      pre.enter_subsection("Fit");
      std::string names = pre.get("Samples");
      pre.leave_subsection();
      for (const std::string &o : overrides)
        if (trim(o.substr(0, o.find('='))) == "Fit/Samples" && o.find('=') != std::string::npos)
          names = o.substr(o.find('=') + 1);
      std::vector<std::string> out = split(names, ',');
      for (std::size_t i = 0; i < out.size(); ++i)
        {
          for (const char c : out[i])
            if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == ' '))
              throw InputError("Fit/Samples: '" + out[i] +
                               "' is not a valid name (letters, digits, _, spaces)");
          for (const std::string &p : parameter_names())
            if (out[i] == p)
              throw InputError("Fit/Samples: '" + out[i] + "' is the name of a parameter");
          for (std::size_t j = 0; j < i; ++j)
            if (out[i] == out[j])
              throw InputError("Fit/Samples: '" + out[i] + "' is listed twice");
        }
      return out;
    }

    std::string
    str(const double v)
    {
      std::ostringstream s;
      s << v;
      return s.str();
    }

    /** A strict number: the whole cell, finite. */
    bool
    number(const std::string &cell, double &v)
    {
      const std::string t = trim(cell);
      if (t.empty())
        return false;
      char *end = nullptr;
      v         = std::strtod(t.c_str(), &end);
      return end == t.c_str() + t.size() && std::isfinite(v);
    }
  } // namespace


  const std::array<std::string, n_material_parameters> &
  parameter_names()
  {
    static const std::array<std::string, n_material_parameters> n{
      {"mu", "lambda", "k1_f", "k2_f", "k1_c", "k2_c"}};
    return n;
  }


  std::vector<unsigned int>
  Settings::estimated() const
  {
    std::vector<unsigned int> e;
    for (unsigned int i = 0; i < n_material_parameters; ++i)
      if (material[i].estimate)
        e.push_back(i);
    return e;
  }


  Curve
  read_curve(const std::string &path, const bool nominal_stress)
  {
    std::ifstream in(path);
    if (!in)
      throw InputError("cannot open data file '" + path + "'");
    const std::string column = nominal_stress ? "nominal_stress" : "force";
    Curve             c;
    std::string       line;
    unsigned int      n = 0, i_stretch = 0, i_value = 0, n_columns = 0;
    bool              header = false;
    while (std::getline(in, line))
      {
        ++n;
        const std::string t = trim(line);
        if (t.empty() || t[0] == '#')
          continue;
        const std::string        where = path + ", line " + std::to_string(n);
        std::vector<std::string> cells;
        {
          std::stringstream s(t);
          for (std::string cell; std::getline(s, cell, ',');)
            cells.push_back(trim(cell));
        }
        if (!header)
          {
            header     = true;
            n_columns  = cells.size();
            bool has_s = false, has_v = false;
            for (unsigned int k = 0; k < cells.size(); ++k)
              {
                if (cells[k] == "stretch")
                  i_stretch = k, has_s = true;
                if (cells[k] == column)
                  i_value = k, has_v = true;
              }
            if (!has_s || !has_v)
              throw InputError(where + ": the header '" + t +
                               "' must name the columns stretch and " + column +
                               " (Fit/<sample>/Data column)");
            continue;
          }
        if (cells.size() != n_columns)
          throw InputError(where + ": " + std::to_string(cells.size()) +
                           " values, the header has " + std::to_string(n_columns));
        double s = 0., v = 0.;
        if (!number(cells[i_stretch], s) || !(s > 0.))
          throw InputError(where + ": stretch '" + cells[i_stretch] +
                           "' is not a finite positive number");
        if (!number(cells[i_value], v))
          throw InputError(where + ": " + column + " '" + cells[i_value] +
                           "' is not a finite number");
        if (!c.stretch.empty() && !(s > c.stretch.back()))
          throw InputError(where + ": stretch " + cells[i_stretch] +
                           " is not above the previous one (" + str(c.stretch.back()) +
                           "): the stretches of a curve must increase strictly");
        c.stretch.push_back(s);
        c.value.push_back(v);
      }
    if (!header)
      throw InputError(path + ": no header line (stretch," + column + ") and no data");
    if (c.stretch.size() < 3)
      throw InputError(path + ": " + std::to_string(c.stretch.size()) +
                       " data points; a curve needs at least 3");
    return c;
  }


  std::array<FitParameter, n_material_parameters>
  default_parameters()
  {
    // The model's defaults are Table 1's values.
    const Parameters::Material             ground;
    const materials::FibreFamilyParameters fibrin   = materials::FibreFamilyParameters::fibrin();
    const materials::FibreFamilyParameters collagen = materials::FibreFamilyParameters::collagen();
    const auto                            &n        = parameter_names();
    return {{{n[mu], true, ground.mu, 0., 1e-6, 1., "MPa"},
             {n[lambda], true, ground.lambda, 0., 0., 10., "MPa"},
             {n[k1_f], true, fibrin.k1, 0., 0., 10., "MPa"},
             {n[k2_f], false, fibrin.k2, 0., 0., 100., "-"},
             {n[k1_c], true, collagen.k1, 0., 0., 100., "MPa"},
             {n[k2_c], true, collagen.k2, 0., 0., 100., "-"}}};
  }


  void
  Settings::parameters(ParameterVisitor &v)
  {
    v.enter("Fit");
    // Lists, empty by default; read_settings() reads them (the samples in a pre-pass).
    std::string list;
    v.text("Samples",
           list,
           "Names of the samples, comma separated; each has a subsection of that name below.");
    v.choice<bool>("Grips",
                   clamped,
                   {{"frictionless", false}, {"clamped", true}},
                   "Grips of the FE sample: frictionless (u_z prescribed, the ends slide radially) "
                   "or clamped (u_r = 0 at the ends too).");
    v.choice<FractionModel>(
      "Fraction model",
      fraction_model,
      {{"energy", FractionModel::energy}, {"fibres", FractionModel::fibres}},
      "How the fractions ground substance : fibrin : collagen enter (doc/fitting.md). energy: "
      "W = phi_g W^g + phi_f W^f + phi_c W^c with the mass fractions phi (each law that of "
      "the pure constituent). fibres: W^g unscaled, each fibre family scaled by its share of "
      "the fibre mass (fibrin-only is the day-0 thrombus of the model).");
    v.real("Stretch rate",
           stretch_rate,
           0.,
           inf,
           "0: quasi-static and drained (each load step 1e12 s long); > 0: the biphasic model "
           "loaded at this stretch rate [1/s] (Table 1 permeability, free draining on r = R).");
    v.integer("Radial cells", radial_cells, 1, 64, "FE cells across the sample's radius.");
    v.integer(
      "Axial cells", axial_cells, 1, 64, "FE cells along the half length (z = 0 symmetry).");
    v.text("Overrides",
           list,
           "'Section/Name=value; ...' applied to every FE run (any parameter of thrombosim "
           "parameters, e.g. Finite element/Displacement degree=1).");
    v.choice<bool>("Minimizer",
                   dogleg,
                   {{"levenberg-marquardt", false}, {"dogleg", true}},
                   "Ceres trust-region strategy.");
    v.integer("Max iterations", max_iterations, 1, 10000, "Ceres iterations at most.");
    v.real("Function tolerance",
           function_tolerance,
           0.,
           1.,
           "Ceres: stop when the relative decrease of the objective is below this.");
    v.real("Parameter tolerance",
           parameter_tolerance,
           0.,
           1.,
           "Ceres: stop when the relative step (scaled parameters) is below this.");
    v.real("Gradient tolerance",
           gradient_tolerance,
           0.,
           1.,
           "Ceres: stop when the projected gradient's max norm is below this.");
    v.choice<bool>("Finite differences",
                   central,
                   {{"central", true}, {"forward", false}},
                   "Residual derivatives by finite differences of FE runs: central (2 runs per "
                   "estimated parameter and sample) or forward (1).");
    v.real("Finite difference step",
           fd_step,
           1e-12,
           0.1,
           "Step of the finite differences, relative to each parameter's start value [-].");
    v.text("Output directory", output_directory, "Where the results go (-o DIR replaces it).");
    for (Sample &sample : samples)
      sample.parameters(v);
    for (FitParameter &parameter : material)
      parameter.parameters(v);
    v.leave();
  }


  void
  Sample::parameters(ParameterVisitor &v)
  {
    v.enter(name);
    v.real("Length", length, 0., inf, "Sample length [mm] (2 weeks: 4; 4 weeks: 3).");
    v.real("Diameter", diameter, 0., inf, "Sample diameter [mm] (2 weeks: 1.2; 4 weeks: 0.7).");
    // Written from the member; read_settings() parses it back.
    std::string list =
      shortest(fractions[0]) + ", " + shortest(fractions[1]) + ", " + shortest(fractions[2]);
    v.text("Fractions",
           list,
           "Ground substance : fibrin : collagen, three numbers >= 0 (2 weeks 1 : 7 : 2; 4 "
           "weeks 1 : 0 : 9).");
    v.text("Data",
           data_file,
           "CSV file of the measured curve with columns stretch and force [N] (or "
           "nominal_stress [MPa]); a relative path is relative to the parameter file's folder.");
    v.choice<bool>("Data column",
                   nominal_stress,
                   {{"force", false}, {"nominal stress", true}},
                   "What the curve's second column is: the grip force [N] or the nominal stress "
                   "F/A0 [MPa] (column nominal_stress).");
    v.real("Weight", weight, 0., inf, "Weight of the sample's residuals [-].");
    // A list, empty by default; read_settings() reads it.
    std::string stretches;
    v.text("Synthetic stretches",
           stretches,
           "Stretches at which thrombosim fit --synthesise writes the curve (comma separated).");
    v.leave();
  }


  void
  FitParameter::parameters(ParameterVisitor &v)
  {
    v.enter(name);
    v.boolean("Estimate", estimate, "true: estimate it; false: hold it at Value.");
    v.real("Value",
           value,
           0.,
           inf,
           "Value when held, and the truth of --synthesise [" + unit +
             "] (Table 1: " + shortest(value) + ").");
    // A number or empty (Value), read by read_settings().
    std::string text;
    v.text("Start", text, "Start of the estimate (empty: Value).");
    v.real("Lower bound", lower, 0., inf, "Lower bound of the estimate.");
    v.real("Upper bound", upper, 0., inf, "Upper bound of the estimate.");
    v.leave();
  }


  namespace
  {
    /** Throws InputError naming the parameter file @p where. */
    [[noreturn]] void
    fail(const std::string &where, const std::string &what)
    {
      throw InputError(where + ": " + what);
    }

    /**
     * Declares the Fit section with a subsection for each of @p samples in @p prm; the
     * parameters' catalog (parameters_internal) holds its declarations after.
     */
    void
    declare(ParameterHandler &prm, const std::vector<std::string> &samples)
    {
      parameters_internal::catalog().clear();
      parameters_internal::section_path().clear();
      Settings defaults;
      for (const std::string &name : samples)
        defaults.samples.emplace_back().name = name;
      parameters_internal::Declarer declarer(prm);
      defaults.parameters(declarer);
    }

    /**
     * Declares the section for the samples that @p text names, parses @p text into @p prm and
     * applies the overrides "Fit/..=value"; the samples' names. InputError naming @p where.
     */
    std::vector<std::string>
    parse(ParameterHandler               &prm,
          const std::string              &text,
          const std::string              &where,
          const std::vector<std::string> &overrides)
    {
      try
        {
          const std::vector<std::string> names = sample_names(text, overrides);
          declare(prm, names);
          std::istringstream in(text);
          prm.parse_input(in, where);
          for (const std::string &o : overrides)
            {
              const auto eq = o.find('=');
              if (eq == std::string::npos)
                throw InputError("--set '" + o + "' must read 'Fit/Name=value'");
              const std::vector<std::string> path = split(o.substr(0, eq), '/');
              if (path.size() < 2 || path[0] != "Fit")
                throw InputError("--set '" + o +
                                 "': thrombosim fit takes Fit/... only (the FE "
                                 "runs' parameters go into Fit/Overrides)");
              for (std::size_t i = 0; i + 1 < path.size(); ++i)
                prm.enter_subsection(path[i]);
              prm.set(path.back(), trim(o.substr(eq + 1)));
              for (std::size_t i = 0; i + 1 < path.size(); ++i)
                prm.leave_subsection();
            }
          return names;
        }
      catch (const InputError &e)
        {
          throw InputError(where + ": " + e.what());
        }
      catch (const std::exception &e)
        {
          throw InputError(where + ": " + exception_summary(e.what()));
        }
    }

    /**
     * The lists of sample @p sm (in its subsection of @p prm) and its checks; its data file
     * resolved against @p folder and, unless @p synthesise, its curve read.
     */
    void
    read_sample(ParameterHandler            &prm,
                Sample                      &sm,
                const std::filesystem::path &folder,
                const bool                   synthesise,
                const std::string           &where)
    {
      prm.enter_subsection(sm.name);
      const std::string at = "Fit/" + sm.name + "/";
      if (!(sm.length > 0.) || !(sm.diameter > 0.))
        fail(where, at + "Length and Diameter must be positive");
      const std::vector<double> fr = parse_numbers(prm.get("Fractions"), at + "Fractions");
      if (fr.size() != 3 || fr[0] < 0. || fr[1] < 0. || fr[2] < 0. || !(fr[0] + fr[1] + fr[2] > 0.))
        fail(where,
             at + "Fractions: '" + prm.get("Fractions") +
               "' must be three numbers >= 0 with a positive sum (ground : fibrin : collagen)");
      sm.fractions = {{fr[0], fr[1], fr[2]}};
      if (!(sm.weight > 0.))
        fail(where, at + "Weight must be positive");
      sm.synthetic_stretches =
        parse_numbers(prm.get("Synthetic stretches"), at + "Synthetic stretches");
      prm.leave_subsection();
      if (sm.data_file.empty())
        fail(where,
             at + "Data: no data file given (a CSV of stretch and " +
               (sm.nominal_stress ? "nominal_stress" : "force") + ")");
      std::filesystem::path p = sm.data_file;
      if (p.is_relative())
        p = folder / p;
      sm.data_file = p.lexically_normal().string();
      if (synthesise)
        {
          const std::vector<double> &l = sm.synthetic_stretches;
          if (l.size() < 3)
            fail(where, at + "Synthetic stretches: --synthesise needs at least 3 stretches");
          for (std::size_t k = 0; k < l.size(); ++k)
            if (!(l[k] > 0.) || (k > 0 && !(l[k] > l[k - 1])))
              fail(where, at + "Synthetic stretches must be positive and increase strictly");
        }
      else
        sm.curve = read_curve(sm.data_file, sm.nominal_stress);
    }

    /**
     * The start of material parameter @p i of @p s (in its subsection of @p prm) and the checks
     * of its value, bounds and start, and that a sample contains its constituent.
     */
    void
    read_parameter(ParameterHandler  &prm,
                   Settings          &s,
                   const unsigned int i,
                   const std::string &where)
    {
      FitParameter &p = s.material[i];
      prm.enter_subsection(p.name);
      const std::string t = trim(prm.get("Start"));
      p.start             = t.empty() ? p.value : parse_numbers(t, "Fit/" + p.name + "/Start")[0];
      prm.leave_subsection();
      const std::string at = "Fit/" + p.name + ": ";
      if (i == mu && !(p.value > 0.))
        fail(where, at + "Value must be positive (the shear modulus)");
      if (!p.estimate)
        return;
      if (!(p.lower < p.upper))
        fail(where,
             at + "Lower bound " + str(p.lower) + " is not below Upper bound " + str(p.upper));
      if (!(p.start > p.lower && p.start < p.upper))
        fail(where,
             at + "Start " + str(p.start) + " is at or outside its bounds [" + str(p.lower) + ", " +
               str(p.upper) + "]; allowed: Lower bound < Start < Upper bound");
      // A constituent no sample contains leaves its parameters undetermined.
      const unsigned int constituent = i <= lambda ? 0 : (i <= k2_f ? 1 : 2);
      bool               seen        = false;
      for (const Sample &sm : s.samples)
        seen = seen || sm.fractions[constituent] > 0.;
      if (!seen)
        fail(where,
             at + "no sample contains " +
               std::string(constituent == 0 ? "ground substance" :
                                              (constituent == 1 ? "fibrin" : "collagen")) +
               ", so it cannot be estimated (set Estimate = false)");
    }
  } // namespace


  Settings
  read_settings(const std::string              &file_or_text,
                const bool                      is_text,
                const std::vector<std::string> &overrides,
                const bool                      synthesise)
  {
    const std::string where = is_text ? std::string("parameter text") : file_or_text;
    ParameterHandler  prm;
    Settings          s;
    s.file = is_text ? "" : file_or_text;
    for (const std::string &name :
         parse(prm, is_text ? file_or_text : read_file(file_or_text), where, overrides))
      s.samples.emplace_back().name = name;
    parameters_internal::Reader reader(prm);
    s.parameters(reader);

    prm.enter_subsection("Fit");
    s.overrides = split(prm.get("Overrides"), ';');
    for (const std::string &o : s.overrides)
      if (o.find('=') == std::string::npos || o.find('/') == std::string::npos)
        fail(where, "Fit/Overrides: '" + o + "' must read 'Section/Name=value'");
    if (s.samples.empty())
      fail(where, "Fit/Samples: no sample named (allowed: one or more names, comma separated)");
    const std::filesystem::path folder =
      is_text ? std::filesystem::current_path() :
                std::filesystem::absolute(std::filesystem::path(file_or_text)).parent_path();
    for (Sample &sm : s.samples)
      read_sample(prm, sm, folder, synthesise, where);
    for (unsigned int i = 0; i < n_material_parameters; ++i)
      read_parameter(prm, s, i, where);
    prm.leave_subsection();
    if (s.estimated().empty())
      fail(where, "Fit: no parameter has Estimate = true");
    if (!synthesise)
      {
        std::size_t m = 0;
        for (const Sample &sm : s.samples)
          m += sm.curve.stretch.size();
        if (m <= s.estimated().size())
          fail(where,
               "Fit: " + std::to_string(m) + " data points for " +
                 std::to_string(s.estimated().size()) +
                 " estimated parameters; a fit with standard errors needs more points than "
                 "parameters");
      }
    return s;
  }


  std::string
  reference(const bool markdown)
  {
    ParameterHandler prm;
    declare(prm, {"<sample>"});
    std::ostringstream s;
    std::string        section = "\n";
    for (const ParameterDescription &e : parameters_internal::catalog())
      {
        if (e.section != section)
          {
            section = e.section;
            if (markdown)
              s << "\n### " << section << "\n\n| Parameter | Default | Allowed | Meaning [unit] |\n"
                << "|---|---|---|---|\n";
            else
              s << "\nsubsection " << section << "\n";
          }
        if (markdown)
          s << "| " << e.name << " | `" << e.default_value << "` | " << e.allowed << " | " << e.help
            << " |\n";
        else
          s << "  " << e.name << " = " << e.default_value << "\n      allowed: " << e.allowed
            << "\n      " << e.help << "\n";
      }
    return s.str();
  }
} // namespace thrombosim::fit
