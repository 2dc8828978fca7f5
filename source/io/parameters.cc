/**
 * @file
 * Reading a parameter file: the pre-pass for the solute names, the structure checks, the
 * overrides, parameter_descriptions(), and the helpers that the declarations
 * (parameter_declarations.cc) and the parsing (parameter_parsing.cc) share.
 */

#include <deal.II/base/parameter_handler.h>

#include <thrombosim/base/exceptions.h>
#include <thrombosim/base/text.h>
#include <thrombosim/io/parameters.h>

#include "parameters_internal.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace thrombosim
{
  using dealii::ParameterHandler;
  using dealii::Patterns::Anything;

  namespace parameters_internal
  {
    unsigned int
    parse_id(const std::string &word, const std::string &where, const unsigned long max)
    {
      const std::string w  = trim(word);
      bool              ok = !w.empty() && w.size() <= 10;
      for (const char c : w)
        ok = ok && std::isdigit(static_cast<unsigned char>(c));
      if (ok)
        ok = std::stoul(w) <= max;
      if (!ok)
        throw InputError(where + ": '" + w + "' is not an id (allowed: an integer 0 to " +
                         std::to_string(max) + ")");
      return static_cast<unsigned int>(std::stoul(w));
    }

    std::vector<unsigned int>
    parse_id_list(const std::string &text, const std::string &where, const unsigned long max)
    {
      std::string t = text;
      for (char &c : t)
        if (c == ',')
          c = ' ';
      std::vector<unsigned int> out;
      for (const std::string &w : words(t))
        {
          const unsigned int id = parse_id(w, where, max);
          for (const unsigned int other : out)
            if (other == id)
              throw InputError(where + ": id " + w + " is listed twice");
          out.push_back(id);
        }
      return out;
    }

    std::vector<BoundaryEntry>
    parse_entries(const std::string &text, const std::string &name, const bool with_component)
    {
      std::vector<BoundaryEntry> out;
      for (const std::string &entry : split(text, ';'))
        {
          const std::vector<std::string> w = words(entry);
          const std::size_t              n = with_component ? 3 : 2;
          if (w.size() < n || w.size() > n + 1)
            throw InputError("Boundary conditions/" + name + ": entry '" + entry + "' must read '" +
                             (with_component ? "id component value [curve]" : "id value [curve]") +
                             "'");
          BoundaryEntry e;
          for (const std::string &word : w)
            e.text += (e.text.empty() ? "" : " ") + word;
          e.boundary_id =
            parse_id(w[0], "Boundary conditions/" + name + ": boundary id", max_boundary_id);
          if (with_component)
            e.component = w[1];
          e.value = parse_numbers(w[n - 1], "Boundary conditions/" + name + " value")[0];
          // A value beyond this makes the first residual overflow (the fuzz corpus: a
          // displacement of 1e308 mm stopped the run at t = 0 with a residual not finite).
          if (!(std::abs(e.value) <= 1e12))
            throw InputError("Boundary conditions/" + name + ": boundary " +
                             std::to_string(e.boundary_id) + " value " + w[n - 1] +
                             " is beyond 1e12 in magnitude");
          if (w.size() == n + 1)
            e.curve = w[n];
          out.push_back(e);
        }
      return out;
    }

    std::vector<ParameterDescription> &
    catalog()
    {
      static std::vector<ParameterDescription> c;
      return c;
    }

    std::vector<std::string> &
    section_path()
    {
      static std::vector<std::string> p;
      return p;
    }

    void
    enter(ParameterHandler &prm, const std::string &name)
    {
      prm.enter_subsection(name);
      section_path().push_back(name);
    }

    void
    leave(ParameterHandler &prm)
    {
      prm.leave_subsection();
      section_path().pop_back();
    }

    void
    declare(ParameterHandler                    &prm,
            const std::string                   &name,
            const std::string                   &default_value,
            const dealii::Patterns::PatternBase &pattern,
            const std::string                   &help,
            const bool                           by_owner)
    {
      prm.declare_entry(name, default_value, pattern, help);
      std::string section;
      for (const auto &s : section_path())
        section += (section.empty() ? "" : "/") + s;
      catalog().push_back({section,
                           name,
                           default_value,
                           pattern.description(dealii::Patterns::PatternBase::OutputStyle::Text),
                           help,
                           by_owner});
    }
  } // namespace parameters_internal


  std::vector<ParameterDescription>
  parameter_descriptions()
  {
    ParameterHandler prm;
    declare_parameters(prm, {"<name>"});
    return parameters_internal::catalog();
  }

  namespace
  {
    /** The text of the parameter file @p file, without a UTF-8 byte-order mark. */
    std::string
    read_parameter_file(const std::string &file)
    {
      std::error_code ec;
      if (std::filesystem::is_directory(file, ec))
        throw InputError("'" + file + "' is a directory, not a parameter file");
      // A FIFO or a device would block or never end: only a regular file is read.
      if (std::filesystem::exists(file, ec) && !std::filesystem::is_regular_file(file, ec))
        throw InputError("'" + file + "' is not a regular file, not a parameter file");
      std::ifstream in(file, std::ios::binary);
      if (!in)
        throw InputError("cannot open parameter file '" + file + "'");
      std::ostringstream s;
      s << in.rdbuf();
      std::string text = s.str();
      // Some editors start UTF-8 files with a byte-order mark; deal.II would take it for a
      // part of the first keyword.
      if (text.compare(0, 3, "\xEF\xBB\xBF") == 0)
        text.erase(0, 3);
      return text;
    }

    /** The solute names, read first so that their subsections can be declared. */
    std::vector<std::string>
    solute_names(const std::string &text, const std::vector<std::string> &overrides)
    {
      ParameterHandler pre;
      pre.enter_subsection("Solutes");
      pre.declare_entry("Names", "", Anything());
      pre.leave_subsection();
      pre.parse_input_from_string(text, "", true);
      pre.enter_subsection("Solutes");
      std::string names = pre.get("Names");
      pre.leave_subsection();
      for (const std::string &o : overrides)
        if (trim(o.substr(0, o.find('='))) == "Solutes/Names" && o.find('=') != std::string::npos)
          names = o.substr(o.find('=') + 1);
      std::vector<std::string> out = split(names, ',');
      for (std::size_t i = 0; i < out.size(); ++i)
        {
          for (const char c : out[i])
            if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_'))
              throw InputError("Solutes/Names: '" + out[i] +
                               "' is not a valid name (letters, digits, _)");
          for (std::size_t j = 0; j < i; ++j)
            if (out[i] == out[j])
              throw InputError("Solutes/Names: '" + out[i] + "' is listed twice");
          // A solute's name heads columns beside the other fields' (probes.csv: <probe>_p,
          // <probe>_<solute>; amounts.csv: fluid_volume, <solute>, fibrin ...).
          for (const char *reserved : {"time",
                                       "ux",
                                       "uy",
                                       "uz",
                                       "ur",
                                       "p",
                                       "J",
                                       "rho_f",
                                       "rho_c",
                                       "phi_s",
                                       "fluid_volume",
                                       "mixture_volume",
                                       "solid_volume",
                                       "fibrin",
                                       "collagen"})
            if (out[i] == reserved)
              throw InputError("Solutes/Names: '" + out[i] +
                               "' is the name of an output column; choose another");
        }
      return out;
    }

    std::string
    joined(const std::vector<std::string> &names)
    {
      std::string s;
      for (const std::string &n : names)
        s += (s.empty() ? "" : ", ") + n;
      return s;
    }

    /**
     * What deal.II's parser cannot say clearly: text that is not a case (no 'set' line: an
     * empty file, only comments), and a solute subsection that Solutes/Names does not list.
     */
    void
    check_structure(const std::string &text, const std::vector<std::string> &names)
    {
      std::vector<std::string> stack;
      bool                     sets = false;
      std::istringstream       in(text);
      unsigned int             line_number = 0;
      for (std::string line; std::getline(in, line);)
        {
          ++line_number;
          line                             = line.substr(0, line.find('#'));
          const std::vector<std::string> w = words(line);
          if (w.empty())
            continue;
          if (w[0] == "set" || w[0] == "include")
            sets = true;
          else if (w[0] == "subsection")
            {
              const std::string name = trim(trim(line).substr(10));
              if (stack.size() == 1 && stack[0] == "Solutes" &&
                  std::find(names.begin(), names.end(), name) == names.end())
                throw InputError(
                  "line " + std::to_string(line_number) + ": 'subsection " + name +
                  "' in Solutes describes a solute, but Solutes/Names (" +
                  (names.empty() ? std::string("empty") : "'" + joined(names) + "'") +
                  ") does not list '" + name + "'");
              stack.push_back(name);
            }
          else if (w[0] == "end" && !stack.empty())
            stack.pop_back();
        }
      if (!sets)
        throw InputError("no 'set' line: the input is empty or only comments, not a case "
                         "('thrombosim parameters' lists what a case sets)");
    }
  } // namespace

  Parameters
  read_parameters(ParameterHandler               &prm,
                  const std::string              &file_or_text,
                  const bool                      is_text,
                  const std::vector<std::string> &overrides)
  {
    const std::string        where = is_text ? std::string("parameter text") : file_or_text;
    const std::string        text  = is_text ? file_or_text : read_parameter_file(file_or_text);
    std::vector<std::string> names;
    try
      {
        names = solute_names(text, overrides);
        check_structure(text, names);
        declare_parameters(prm, names);
        std::istringstream in(text);
        prm.parse_input(in, where);
      }
    catch (const InputError &e)
      {
        throw InputError(where + ": " + e.what());
      }
    catch (const std::exception &e)
      {
        throw InputError(where + ": " + exception_summary(e.what()));
      }
    // Before the overrides: --set "Output/Directory=" is how the library is told to write no
    // files (the tests); the command line refuses it.
    prm.enter_subsection("Output");
    const bool no_directory = trim(prm.get("Directory")).empty();
    prm.leave_subsection();
    if (no_directory)
      throw InputError(where + ": Output/Directory: must not be empty (the folder the results go "
                               "to; -o DIR replaces it)");

    for (const std::string &o : overrides)
      {
        const auto eq = o.find('=');
        if (eq == std::string::npos)
          throw InputError("--set '" + o + "' must read 'Section/Name=value'");
        const std::vector<std::string> path  = split(o.substr(0, eq), '/');
        const std::string              value = trim(o.substr(eq + 1));
        if (path.size() < 2)
          throw InputError("--set '" + o + "' must name a section and a parameter");
        if (path.size() == 3 && path[0] == "Solutes" &&
            std::find(names.begin(), names.end(), path[1]) == names.end())
          throw InputError("--set '" + o + "': '" + path[1] +
                           "' is not a solute: Solutes/Names lists " +
                           (names.empty() ? std::string("none") : "'" + joined(names) + "'"));
        try
          {
            for (std::size_t i = 0; i + 1 < path.size(); ++i)
              prm.enter_subsection(path[i]);
            prm.set(path.back(), value);
            for (std::size_t i = 0; i + 1 < path.size(); ++i)
              prm.leave_subsection();
          }
        catch (const std::exception &e)
          {
            throw InputError("--set '" + o + "': " + exception_summary(e.what()));
          }
      }

    // A relative mesh file is relative to the parameter file's folder; the parameters written
    // with the results name the resolved path, so that they run from anywhere. The file's path
    // is made absolute before its folder is taken: a bare name (case.prm) has an empty parent,
    // which std::filesystem::absolute refuses.
    prm.enter_subsection("Mesh");
    {
      const std::filesystem::path mesh = trim(prm.get("File"));
      if (!is_text && !mesh.empty() && mesh.is_relative())
        prm.set("File",
                (std::filesystem::absolute(std::filesystem::path(file_or_text)).parent_path() /
                 mesh)
                  .lexically_normal()
                  .string());
    }
    prm.leave_subsection();

    try
      {
        return parse_parameters(prm);
      }
    catch (const InputError &e)
      {
        throw InputError(where + ": " + e.what());
      }
    catch (const std::exception &e)
      {
        // get_double() on a value the pattern accepted but strtod cannot hold (1e-400).
        throw InputError(where + ": " + exception_summary(e.what()));
      }
  }
} // namespace thrombosim
