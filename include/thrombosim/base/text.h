#pragma once

/** @file Small text helpers for parsing the list-valued parameters. */

#include <string>
#include <vector>

namespace thrombosim
{
  std::string
  trim(const std::string &s);

  /** Splits at @p sep, trims each piece, drops empty pieces. */
  std::vector<std::string>
  split(const std::string &s, const char sep);

  /** Whitespace- or comma-separated numbers; InputError naming @p where on failure. */
  std::vector<double>
  parse_numbers(const std::string &s, const std::string &where);

  /** deal.II's exception text reduced to the sentence that says what is wrong, on one line. */
  std::string
  exception_summary(const std::string &what);

  /** Whitespace-separated words. */
  std::vector<std::string>
  words(const std::string &s);

  /** @p v in scientific notation with @p precision digits after the point (logs, messages). */
  std::string
  scientific(const double v, const int precision = 3);
} // namespace thrombosim
