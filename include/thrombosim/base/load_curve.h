#pragma once

/**
 * @file
 * Piecewise-linear load curves f(t) given by (t_i, f_i) pairs, held constant outside the
 * first and last point. A registry maps the names used in the parameter file to curves.
 */

#include <map>
#include <string>
#include <utility>
#include <vector>

namespace thrombosim
{
  class LoadCurve
  {
  public:
    /** The constant curve f = 1. */
    LoadCurve() = default;

    /** @p points sorted by time; a time given twice is a jump, left-continuous: the first
     *  value holds at that time, the second after it ("on: 0 0, 7 0, 7 1" acts from the
     *  first step after t = 7). */
    explicit LoadCurve(std::vector<std::pair<double, double>> points);

    double
    value(const double t) const;

    /** Times of the curve's points: the time stepper treats them as must-points. */
    std::vector<double>
    breakpoints() const;

  private:
    std::vector<std::pair<double, double>> points;
  };

  class LoadCurveRegistry
  {
  public:
    /**
     * Parses "name: t v, t v, ...; name2: ..." (semicolon between curves, comma between
     * points). Throws InputError naming the offending text.
     */
    void
    parse(const std::string &text);

    /** Adds the curve @p name; throws InputError if a curve of that name exists. */
    void
    add(const std::string &name, const LoadCurve &curve);

    /** The curve called @p name; "" and "none" mean the constant 1. */
    const LoadCurve &
    get(const std::string &name) const;

    bool
    has(const std::string &name) const;

    std::vector<double>
    all_breakpoints() const;

  private:
    std::map<std::string, LoadCurve> curves;
    LoadCurve                        constant_one;
  };
} // namespace thrombosim
