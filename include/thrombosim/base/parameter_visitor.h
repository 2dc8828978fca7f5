#pragma once

/**
 * @file
 * How a component declares its parameters once, where it uses them: it writes one function
 * that visits each of its parameters (name, the member that holds it, its range, its help
 * text with the unit), and the same function serves to declare the parameters (with the
 * member's initial value as the default) and to read them back after parsing. So a default is
 * the member initialiser and a range is written once: the pattern of deal.II's
 * ParameterHandler::add_parameter, without binding addresses between declaration and parsing.
 * The visitors are in io/ (ParameterHandler behind them); this header has no deal.II.
 */

#include <string>

namespace thrombosim
{
  /** Limits shared by the parameter ranges. */
  namespace parameter_limits
  {
    /**
     * The largest modulus, stress or transport coefficient accepted [MPa, mm^4/(N s),
     * mm^2/s]: 1e12 MPa is a thousand times diamond's shear modulus, and a product of two such
     * values (the tangent times a length scale squared) still fits a double.
     */
    constexpr double max_coefficient = 1e12;
    /**
     * The smallest shear modulus [MPa]: with mu -> 0 the deviatoric stiffness vanishes and the
     * linear system is singular (1e-400 reads as 0).
     */
    constexpr double min_shear_modulus = 1e-12;
  } // namespace parameter_limits

  class ParameterVisitor
  {
  public:
    virtual ~ParameterVisitor() = default;

    /** The parameters up to the matching leave() are in subsection @p name. */
    virtual void
    enter(const std::string &name) = 0;

    virtual void
    leave() = 0;

    /**
     * A real parameter in [@p min, @p max]; @p help states its symbol, unit and source.
     * Declaring: the default is @p value. Reading: @p value is set from the input.
     */
    virtual void
    real(const std::string &name,
         double            &value,
         const double       min,
         const double       max,
         const std::string &help) = 0;

    /** An integer parameter in [@p min, @p max], likewise. */
    virtual void
    integer(const std::string &name,
            unsigned int      &value,
            const int          min,
            const int          max,
            const std::string &help) = 0;

    /** A text parameter (any string: a file name, a list its owner reads), likewise. */
    virtual void
    text(const std::string &name, std::string &value, const std::string &help) = 0;
  };
} // namespace thrombosim
