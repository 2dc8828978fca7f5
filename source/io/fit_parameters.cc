/**
 * @file
 * The Fit section of `thrombosim fit` (io/fit_parameters.h): declaration, reading, checks,
 * and the measured curves.
 */

#include <deal.II/base/parameter_handler.h>

#include <thrombosim/base/exceptions.h>
#include <thrombosim/base/text.h>
#include <thrombosim/io/fit_parameters.h>

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace thrombosim::fit
{
  using dealii::ParameterHandler;
  using dealii::Patterns::Anything;
  using dealii::Patterns::Bool;
  using dealii::Patterns::Double;
  using dealii::Patterns::Integer;
  using dealii::Patterns::Selection;

  namespace
  {
    const double inf = dealii::Patterns::Double::max_double_value;

    /** Table 1 values and default bounds of mu, lambda, k1_f, k2_f, k1_c, k2_c. */
    struct Default
    {
      const char *value, *lower, *upper, *estimate, *unit;
    };
    const std::array<Default, n_material_parameters> defaults{{
      {"0.0038", "1e-6", "1", "true", "MPa"},
      {"0.058", "0", "10", "true", "MPa"},
      {"0.01", "0", "10", "true", "MPa"},
      {"0", "0", "100", "false", "-"},
      {"1.031", "0", "100", "true", "MPa"},
      {"6.559", "0", "100", "true", "-"},
    }};

    struct Entry
    {
      std::string section, name, default_value, allowed, help;
    };

    /** Declares in @p prm and records for the reference. */
    class Declarer
    {
    public:
      explicit Declarer(ParameterHandler &prm)
        : prm(prm)
      {}

      ParameterHandler  &prm;
      std::vector<Entry> entries;
      std::string        section;

      void
      enter(const std::string &name)
      {
        prm.enter_subsection(name);
        path.push_back(name);
        section.clear();
        for (const auto &p : path)
          section += (section.empty() ? "" : "/") + p;
      }
      void
      leave()
      {
        prm.leave_subsection();
        path.pop_back();
        section.clear();
        for (const auto &p : path)
          section += (section.empty() ? "" : "/") + p;
      }
      void
      operator()(const std::string                   &name,
                 const std::string                   &value,
                 const dealii::Patterns::PatternBase &pattern,
                 const std::string                   &help)
      {
        prm.declare_entry(name, value, pattern, help);
        entries.push_back({section,
                           name,
                           value,
                           pattern.description(dealii::Patterns::PatternBase::OutputStyle::Text),
                           help});
      }

    private:
      std::vector<std::string> path;
    };

    void
    declare(Declarer &d, const std::vector<std::string> &samples)
    {
      d.enter("Fit");
      d("Samples",
        "",
        Anything(),
        "Names of the samples, comma separated; each has a subsection of that name below.");
      d("Grips",
        "frictionless",
        Selection("frictionless|clamped"),
        "Grips of the FE sample: frictionless (u_z prescribed, the ends slide radially) or "
        "clamped (u_r = 0 at the ends too).");
      d("Fraction model",
        "energy",
        Selection("energy|fibres"),
        "How the fractions ground substance : fibrin : collagen enter (doc/fitting.md). energy: "
        "W = phi_g W^g + phi_f W^f + phi_c W^c with the mass fractions phi (each law that of "
        "the pure constituent). fibres: W^g unscaled, each fibre family scaled by its share of "
        "the fibre mass (fibrin-only is the day-0 thrombus of the model).");
      d("Stretch rate",
        "0",
        Double(0, inf),
        "0: quasi-static and drained (each load step 1e12 s long); > 0: the biphasic model "
        "loaded at this stretch rate [1/s] (Table 1 permeability, free draining on r = R).");
      d("Radial cells", "2", Integer(1, 64), "FE cells across the sample's radius.");
      d("Axial cells", "2", Integer(1, 64), "FE cells along the half length (z = 0 symmetry).");
      d("Overrides",
        "",
        Anything(),
        "'Section/Name=value; ...' applied to every FE run (any parameter of thrombosim "
        "parameters, e.g. Finite element/Displacement degree=1).");
      d("Minimizer",
        "levenberg-marquardt",
        Selection("levenberg-marquardt|dogleg"),
        "Ceres trust-region strategy.");
      d("Max iterations", "50", Integer(1, 10000), "Ceres iterations at most.");
      d("Function tolerance",
        "1e-12",
        Double(0, 1),
        "Ceres: stop when the relative decrease of the objective is below this.");
      d("Parameter tolerance",
        "1e-10",
        Double(0, 1),
        "Ceres: stop when the relative step (scaled parameters) is below this.");
      d("Gradient tolerance",
        "1e-14",
        Double(0, 1),
        "Ceres: stop when the projected gradient's max norm is below this.");
      d("Finite differences",
        "central",
        Selection("central|forward"),
        "Residual derivatives by finite differences of FE runs: central (2 runs per "
        "estimated parameter and sample) or forward (1).");
      d("Finite difference step",
        "1e-5",
        Double(1e-12, 0.1),
        "Step of the finite differences, relative to each parameter's start value [-].");
      d("Output directory", "output-fit", Anything(), "Where the results go (-o DIR replaces it).");
      for (const std::string &name : samples)
        {
          d.enter(name);
          d("Length", "4", Double(0, inf), "Sample length [mm] (2 weeks: 4; 4 weeks: 3).");
          d("Diameter",
            "1.2",
            Double(0, inf),
            "Sample diameter [mm] (2 weeks: 1.2; 4 weeks: 0.7).");
          d("Fractions",
            "1, 7, 2",
            Anything(),
            "Ground substance : fibrin : collagen, three numbers >= 0 (2 weeks 1 : 7 : 2; 4 "
            "weeks 1 : 0 : 9).");
          d("Data",
            "",
            Anything(),
            "CSV file of the measured curve with columns stretch and force [N] (or "
            "nominal_stress [MPa]); a relative path is relative to the parameter file's folder.");
          d("Data column",
            "force",
            Selection("force|nominal stress"),
            "What the curve's second column is: the grip force [N] or the nominal stress F/A0 "
            "[MPa] (column nominal_stress).");
          d("Weight", "1", Double(0, inf), "Weight of the sample's residuals [-].");
          d("Synthetic stretches",
            "",
            Anything(),
            "Stretches at which thrombosim fit --synthesise writes the curve (comma separated).");
          d.leave();
        }
      const auto &names = parameter_names();
      for (unsigned int i = 0; i < n_material_parameters; ++i)
        {
          const Default &df = defaults[i];
          d.enter(names[i]);
          d("Estimate", df.estimate, Bool(), "true: estimate it; false: hold it at Value.");
          d("Value",
            df.value,
            Double(0, inf),
            std::string("Value when held, and the truth of --synthesise [") + df.unit +
              "] (Table 1: " + df.value + ").");
          d("Start", "", Anything(), "Start of the estimate (empty: Value).");
          d("Lower bound", df.lower, Double(0, inf), "Lower bound of the estimate.");
          d("Upper bound", df.upper, Double(0, inf), "Upper bound of the estimate.");
          d.leave();
        }
      d.leave();
    }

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
      pre.declare_entry("Samples", "", Anything());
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
      if (parameters[i].estimate)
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


  Settings
  read_settings(const std::string              &file_or_text,
                const bool                      is_text,
                const std::vector<std::string> &overrides,
                const bool                      synthesise)
  {
    const std::string where = is_text ? std::string("parameter text") : file_or_text;
    const std::string text  = is_text ? file_or_text : read_file(file_or_text);
    ParameterHandler  prm;
    Declarer          d(prm);
    Settings          s;
    s.file = is_text ? "" : file_or_text;
    std::vector<std::string> names;
    try
      {
        names = sample_names(text, overrides);
        declare(d, names);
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
      }
    catch (const InputError &e)
      {
        throw InputError(where + ": " + e.what());
      }
    catch (const std::exception &e)
      {
        throw InputError(where + ": " + exception_summary(e.what()));
      }

    const auto fail = [&](const std::string &what) { throw InputError(where + ": " + what); };
    const std::filesystem::path folder =
      is_text ? std::filesystem::current_path() :
                std::filesystem::absolute(std::filesystem::path(file_or_text)).parent_path();

    prm.enter_subsection("Fit");
    s.clamped            = prm.get("Grips") == "clamped";
    s.fraction_model     = prm.get("Fraction model") == "fibres" ? Settings::FractionModel::fibres :
                                                                   Settings::FractionModel::energy;
    s.stretch_rate       = prm.get_double("Stretch rate");
    s.radial_cells       = prm.get_integer("Radial cells");
    s.axial_cells        = prm.get_integer("Axial cells");
    s.overrides          = split(prm.get("Overrides"), ';');
    s.dogleg             = prm.get("Minimizer") == "dogleg";
    s.max_iterations     = prm.get_integer("Max iterations");
    s.function_tolerance = prm.get_double("Function tolerance");
    s.parameter_tolerance = prm.get_double("Parameter tolerance");
    s.gradient_tolerance  = prm.get_double("Gradient tolerance");
    s.central             = prm.get("Finite differences") == "central";
    s.fd_step             = prm.get_double("Finite difference step");
    s.output_directory    = trim(prm.get("Output directory"));
    for (const std::string &o : s.overrides)
      if (o.find('=') == std::string::npos || o.find('/') == std::string::npos)
        fail("Fit/Overrides: '" + o + "' must read 'Section/Name=value'");
    if (names.empty())
      fail("Fit/Samples: no sample named (allowed: one or more names, comma separated)");
    for (const std::string &name : names)
      {
        prm.enter_subsection(name);
        Sample      sm;
        std::string at = "Fit/" + name + "/";
        sm.name        = name;
        sm.length      = prm.get_double("Length");
        sm.diameter    = prm.get_double("Diameter");
        if (!(sm.length > 0.) || !(sm.diameter > 0.))
          fail(at + "Length and Diameter must be positive");
        const std::vector<double> fr = parse_numbers(prm.get("Fractions"), at + "Fractions");
        if (fr.size() != 3 || fr[0] < 0. || fr[1] < 0. || fr[2] < 0. ||
            !(fr[0] + fr[1] + fr[2] > 0.))
          fail(at + "Fractions: '" + prm.get("Fractions") +
               "' must be three numbers >= 0 with a positive sum (ground : fibrin : collagen)");
        sm.fractions      = {{fr[0], fr[1], fr[2]}};
        sm.nominal_stress = prm.get("Data column") == "nominal stress";
        sm.weight         = prm.get_double("Weight");
        if (!(sm.weight > 0.))
          fail(at + "Weight must be positive");
        sm.synthetic_stretches =
          parse_numbers(prm.get("Synthetic stretches"), at + "Synthetic stretches");
        const std::string data = trim(prm.get("Data"));
        if (data.empty())
          fail(at + "Data: no data file given (a CSV of stretch and " +
               (sm.nominal_stress ? "nominal_stress" : "force") + ")");
        std::filesystem::path p = data;
        if (p.is_relative())
          p = folder / p;
        sm.data_file = p.lexically_normal().string();
        if (synthesise)
          {
            if (sm.synthetic_stretches.size() < 3)
              fail(at + "Synthetic stretches: --synthesise needs at least 3 stretches");
            for (std::size_t k = 0; k < sm.synthetic_stretches.size(); ++k)
              if (!(sm.synthetic_stretches[k] > 0.) ||
                  (k > 0 && !(sm.synthetic_stretches[k] > sm.synthetic_stretches[k - 1])))
                fail(at + "Synthetic stretches must be positive and increase strictly");
          }
        else
          sm.curve = read_curve(sm.data_file, sm.nominal_stress);
        s.samples.push_back(sm);
        prm.leave_subsection();
      }
    for (unsigned int i = 0; i < n_material_parameters; ++i)
      {
        const std::string name = parameter_names()[i];
        prm.enter_subsection(name);
        FitParameter &p     = s.parameters[i];
        p.name              = name;
        p.estimate          = prm.get_bool("Estimate");
        p.value             = prm.get_double("Value");
        p.lower             = prm.get_double("Lower bound");
        p.upper             = prm.get_double("Upper bound");
        const std::string t = trim(prm.get("Start"));
        p.start             = t.empty() ? p.value : parse_numbers(t, "Fit/" + name + "/Start")[0];
        prm.leave_subsection();
        const std::string at = "Fit/" + name + ": ";
        if (i == mu && !(p.value > 0.))
          fail(at + "Value must be positive (the shear modulus)");
        if (!p.estimate)
          continue;
        if (!(p.lower < p.upper))
          fail(at + "Lower bound " + str(p.lower) + " is not below Upper bound " + str(p.upper));
        if (!(p.start > p.lower && p.start < p.upper))
          fail(at + "Start " + str(p.start) + " is at or outside its bounds [" + str(p.lower) +
               ", " + str(p.upper) + "]; allowed: Lower bound < Start < Upper bound");
        // A constituent no sample contains leaves its parameters undetermined.
        const unsigned int constituent = i <= lambda ? 0 : (i <= k2_f ? 1 : 2);
        bool               seen        = false;
        for (const Sample &sm : s.samples)
          seen = seen || sm.fractions[constituent] > 0.;
        if (!seen)
          fail(at + "no sample contains " +
               std::string(constituent == 0 ? "ground substance" :
                                              (constituent == 1 ? "fibrin" : "collagen")) +
               ", so it cannot be estimated (set Estimate = false)");
      }
    prm.leave_subsection();
    if (s.estimated().empty())
      fail("Fit: no parameter has Estimate = true");
    if (!synthesise)
      {
        std::size_t m = 0;
        for (const Sample &sm : s.samples)
          m += sm.curve.stretch.size();
        if (m <= s.estimated().size())
          fail("Fit: " + std::to_string(m) + " data points for " +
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
    Declarer         d(prm);
    declare(d, {"<sample>"});
    std::ostringstream s;
    std::string        section = "\n";
    for (const Entry &e : d.entries)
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
