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

  /**
   * @p message as one line that is safe to print on a terminal: runs of white space become one
   * space; control bytes, DEL and bytes that are not part of valid UTF-8 are quoted as \xNN
   * (binary input is never echoed raw); a word longer than @p max_word characters (a quoted
   * value of 5000 characters) keeps its first part and says how much was cut; the whole line is
   * cut at @p max_line characters.
   */
  std::string
  printable_line(const std::string &message,
                 const std::size_t  max_word = 120,
                 const std::size_t  max_line = 2000);

  /** @p v in scientific notation with @p precision digits after the point (logs, messages). */
  std::string
  scientific(const double v, const int precision = 3);
} // namespace thrombosim
