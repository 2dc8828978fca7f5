#pragma once

/**
 * @file
 * Private to source/problems/fit*.cc: the number format of the FE model's parameter text and
 * of the synthetic curves (round trip: 17 digits).
 */

#include <iomanip>
#include <sstream>
#include <string>

namespace thrombosim::fit::fit_internal
{
  inline std::string
  number(const double v, const int digits = 17)
  {
    std::ostringstream s;
    s << std::setprecision(digits) << v;
    return s.str();
  }
} // namespace thrombosim::fit::fit_internal
