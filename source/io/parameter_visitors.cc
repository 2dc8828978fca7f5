/**
 * @file
 * The visitors that declare and read the parameters a component visits
 * (base/parameter_visitor.h), and the transport-law selections built on them.
 */

#include <deal.II/base/parameter_handler.h>

#include <thrombosim/base/exceptions.h>
#include <thrombosim/base/text.h>

#include "parameters_internal.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

namespace thrombosim::parameters_internal
{
  using dealii::ParameterHandler;

  namespace
  {
    std::string
    current_section()
    {
      std::string section;
      for (const auto &s : section_path())
        section += s + "/";
      return section;
    }
  } // namespace

  std::string
  shortest(const double v)
  {
    char buffer[32];
    if (v == std::floor(v) && std::abs(v) < 1e15)
      {
        std::snprintf(buffer, sizeof(buffer), "%.0f", v);
        return buffer;
      }
    for (int digits = 1; digits <= 17; ++digits)
      {
        std::snprintf(buffer, sizeof(buffer), "%.*g", digits, v);
        if (std::strtod(buffer, nullptr) == v)
          break;
      }
    // The exponent without its padding: 1e-8, not 1e-08.
    std::string text = buffer;
    const auto  e    = text.find('e');
    if (e != std::string::npos)
      {
        const std::size_t sign  = e + 1;
        std::size_t       first = sign + 1;
        while (first + 1 < text.size() && text[first] == '0')
          ++first;
        text = text.substr(0, sign) + (text[sign] == '-' ? "-" : "") + text.substr(first);
      }
    return text;
  }

  void
  Declarer::enter(const std::string &name)
  {
    parameters_internal::enter(prm, name);
  }

  void
  Declarer::leave()
  {
    parameters_internal::leave(prm);
  }

  void
  Declarer::real(const std::string &name,
                 double            &value,
                 const double       min,
                 const double       max,
                 const std::string &help)
  {
    if (first_visit(name))
      declare(prm, name, shortest(value), dealii::Patterns::Double(min, max), help, true);
  }

  void
  Declarer::positive_or_infinity(const std::string &name, double &value, const std::string &help)
  {
    if (first_visit(name))
      declare(prm, name, shortest(value), dealii::Patterns::Anything(), help, true);
  }

  void
  Declarer::integer(const std::string &name,
                    unsigned int      &value,
                    const unsigned int min,
                    const unsigned int max,
                    const std::string &help)
  {
    if (first_visit(name))
      declare(prm, name, std::to_string(value), dealii::Patterns::Integer(min, max), help, true);
  }

  void
  Declarer::boolean(const std::string &name, bool &value, const std::string &help)
  {
    if (first_visit(name))
      declare(prm, name, value ? "true" : "false", dealii::Patterns::Bool(), help, true);
  }

  void
  Declarer::text(const std::string &name, std::string &value, const std::string &help)
  {
    if (first_visit(name))
      declare(prm, name, value, dealii::Patterns::Anything(), help, true);
  }

  void
  Declarer::selection(const std::string              &name,
                      std::string                    &value,
                      const std::vector<std::string> &options,
                      const std::string              &help)
  {
    std::string names;
    for (const std::string &option : options)
      names += (names.empty() ? "" : "|") + option;
    if (first_visit(name))
      declare(prm, name, value, dealii::Patterns::Selection(names), help, true);
  }

  bool
  Declarer::first_visit(const std::string &name)
  {
    return declared.insert(current_section() + name).second;
  }

  void
  Reader::enter(const std::string &name)
  {
    prm.enter_subsection(name);
    path.push_back(name);
  }

  void
  Reader::leave()
  {
    prm.leave_subsection();
    path.pop_back();
  }

  void
  Reader::real(const std::string &name,
               double            &value,
               const double,
               const double,
               const std::string &)
  {
    value = prm.get_double(name);
  }

  void
  Reader::positive_or_infinity(const std::string &name, double &value, const std::string &)
  {
    const std::string text = trim(prm.get(name));
    if (text == "inf" || text == "infinity")
      {
        value = std::numeric_limits<double>::infinity();
        return;
      }
    std::string where;
    for (const std::string &s : path)
      where += s + "/";
    char        *end = nullptr;
    const double v   = std::strtod(text.c_str(), &end);
    if (text.empty() || *end != '\0' || !(v > 0.) || !std::isfinite(v))
      throw InputError(where + name + ": '" + text + "' must be a positive number or inf");
    value = v;
  }

  void
  Reader::integer(const std::string &name,
                  unsigned int      &value,
                  const unsigned int,
                  const unsigned int,
                  const std::string &)
  {
    value = prm.get_integer(name);
  }

  void
  Reader::boolean(const std::string &name, bool &value, const std::string &)
  {
    value = prm.get_bool(name);
  }

  void
  Reader::text(const std::string &name, std::string &value, const std::string &)
  {
    value = trim(prm.get(name));
  }

  void
  Reader::selection(const std::string &name,
                    std::string       &value,
                    const std::vector<std::string> &,
                    const std::string &)
  {
    value = prm.get(name);
  }

  void
  transport_law(ParameterVisitor                               &v,
                const std::string                              &name,
                const materials::TransportQuantity             &quantity,
                const std::vector<materials::TransportLawType> &laws,
                const std::string                              &help,
                std::shared_ptr<const materials::TransportLaw> &law)
  {
    std::vector<std::string> names;
    std::string              formulas;
    for (const auto &type : laws)
      {
        names.push_back(type.name);
        formulas +=
          (formulas.empty() ? " " : "; ") + type.name + ": " + type.create(quantity)->formula();
      }
    // The registry's first law is the default.
    std::string selected = laws.front().name;
    v.selection(name, selected, names, help + formulas + ".");
    for (const auto &type : laws)
      {
        std::unique_ptr<materials::TransportLaw> candidate = type.create(quantity);
        candidate->parameters(v);
        if (type.name == selected)
          law = std::move(candidate);
      }
  }


  materials::TransportQuantity
  permeability_quantity()
  {
    return {"k", "p", "mm^4/(N s)", "eq. 16; Table 1: p0 = 0, p1 = 0.91", 0.91};
  }

  materials::TransportQuantity
  diffusivity_quantity()
  {
    return {"d", "d", "mm^2/s", "eq. 17", 0.};
  }
} // namespace thrombosim::parameters_internal
