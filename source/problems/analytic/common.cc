#include <thrombosim/problems/analytic/common.h>

#include "analytic_internal.h"

#include <algorithm>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace thrombosim::problems
{
  using analytic_internal::require_positive;

  // ------------------------------------------------------------------------------------------
  // PiecewiseLinearHistory

  PiecewiseLinearHistory::PiecewiseLinearHistory(std::vector<std::pair<double, double>> points)
    : data(std::move(points))
  {
    if (data.empty())
      throw std::invalid_argument("thrombosim::problems::PiecewiseLinearHistory: no points.");
    for (std::size_t i = 1; i < data.size(); ++i)
      if (!(data[i].first > data[i - 1].first))
        {
          std::ostringstream message;
          message << "thrombosim::problems::PiecewiseLinearHistory: time " << data[i].first
                  << " of point " << i << " does not exceed the previous time " << data[i - 1].first
                  << "; times must increase strictly.";
          throw std::invalid_argument(message.str());
        }
  }


  PiecewiseLinearHistory
  PiecewiseLinearHistory::constant(const double value)
  {
    return PiecewiseLinearHistory({{0., value}});
  }


  double
  PiecewiseLinearHistory::value(const double t) const
  {
    if (t <= data.front().first)
      return data.front().second;
    if (t >= data.back().first)
      return data.back().second;
    const auto   upper = std::upper_bound(data.begin(),
                                        data.end(),
                                        t,
                                        [](const double s, const std::pair<double, double> &p) {
                                          return s < p.first;
                                        });
    const auto   lower = upper - 1;
    const double w     = (t - lower->first) / (upper->first - lower->first);
    return (1. - w) * lower->second + w * upper->second;
  }


  const std::vector<std::pair<double, double>> &
  PiecewiseLinearHistory::points() const
  {
    return data;
  }


  PiecewiseLinearHistory
  ramp_and_hold(const double eps0, const double height, const double ramp_time)
  {
    require_positive(height, "height", "ramp_and_hold");
    require_positive(ramp_time, "ramp time", "ramp_and_hold");
    return PiecewiseLinearHistory({{0., 0.}, {ramp_time, -eps0 * height}});
  }
} // namespace thrombosim::problems
