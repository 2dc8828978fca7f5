/**
 * @file
 * The visitors that declare and read the parameters a component visits
 * (base/parameter_visitor.h), and the transport-law selections built on them.
 */

#include <deal.II/base/parameter_handler.h>

#include <thrombosim/base/exceptions.h>

#include "parameters_internal.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace thrombosim::parameters_internal
{
  using dealii::ParameterHandler;

  namespace
  {
    /**
     * The shortest text that reads back as @p v (0.91, not 0.91000000000000003), whole
     * numbers written out (1000, not 1e+03).
     */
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
      return buffer;
    }

    std::string
    current_section()
    {
      std::string section;
      for (const auto &s : section_path())
        section += s + "/";
      return section;
    }
  } // namespace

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
      declare(prm, name, shortest(value), dealii::Patterns::Double(min, max), help);
  }

  void
  Declarer::integer(const std::string &name,
                    unsigned int      &value,
                    const int          min,
                    const int          max,
                    const std::string &help)
  {
    if (first_visit(name))
      declare(prm, name, std::to_string(value), dealii::Patterns::Integer(min, max), help);
  }

  void
  Declarer::text(const std::string &name, std::string &value, const std::string &help)
  {
    if (first_visit(name))
      declare(prm, name, value, dealii::Patterns::Anything(), help);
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
  }

  void
  Reader::leave()
  {
    prm.leave_subsection();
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
  Reader::integer(const std::string &name,
                  unsigned int      &value,
                  const int,
                  const int,
                  const std::string &)
  {
    value = prm.get_integer(name);
  }

  void
  Reader::text(const std::string &name, std::string &value, const std::string &)
  {
    value = prm.get(name);
  }

  void
  declare_transport_law(ParameterHandler                               &prm,
                        const std::string                              &name,
                        const materials::TransportQuantity             &quantity,
                        const std::vector<materials::TransportLawType> &laws,
                        const std::string                              &help)
  {
    std::string names, formulas;
    for (const auto &type : laws)
      {
        names += (names.empty() ? "" : "|") + type.name;
        formulas +=
          (formulas.empty() ? " " : "; ") + type.name + ": " + type.create(quantity)->formula();
      }
    declare(
      prm, name, laws.front().name, dealii::Patterns::Selection(names), help + formulas + ".");
    Declarer declarer(prm);
    for (const auto &type : laws)
      type.create(quantity)->parameters(declarer);
  }

  std::shared_ptr<const materials::TransportLaw>
  read_transport_law(ParameterHandler                               &prm,
                     const std::string                              &name,
                     const materials::TransportQuantity             &quantity,
                     const std::vector<materials::TransportLawType> &laws)
  {
    const std::string selected = prm.get(name);
    for (const auto &type : laws)
      if (type.name == selected)
        {
          std::unique_ptr<materials::TransportLaw> law = type.create(quantity);
          Reader                                   reader(prm);
          law->parameters(reader);
          return law;
        }
    // The Selection pattern lets only the laws' names through.
    throw InputError(name + ": '" + selected + "' is not a law");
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
