#include <thrombosim/base/exceptions.h>
#include <thrombosim/base/load_curve.h>
#include <thrombosim/base/text.h>

#include <algorithm>
#include <cmath>

namespace thrombosim
{
  LoadCurve::LoadCurve(std::vector<std::pair<double, double>> points_in)
    : points(std::move(points_in))
  {
    if (points.empty())
      throw InputError("a load curve needs at least one point");
    // Times increase; one repeated time is a jump (the later value holds from that time on).
    for (std::size_t i = 1; i < points.size(); ++i)
      if (points[i].first < points[i - 1].first ||
          (i >= 2 && points[i].first == points[i - 1].first &&
           points[i - 1].first == points[i - 2].first))
        throw InputError("load curve times must increase (a time may repeat once, for a "
                         "jump); found " +
                         std::to_string(points[i - 1].first) + " then " +
                         std::to_string(points[i].first));
  }

  double
  LoadCurve::value(const double t) const
  {
    if (points.empty())
      return 1.;
    if (t <= points.front().first)
      return points.front().second;
    if (t > points.back().first)
      return points.back().second;
    // First point at or after t; at a jump time this is the earlier value (left-continuous:
    // a switch at t1 acts on the steps after t1).
    const auto hi = std::lower_bound(points.begin(),
                                     points.end(),
                                     t,
                                     [](const std::pair<double, double> &p, const double a) {
                                       return p.first < a;
                                     });
    if (hi->first == t)
      return hi->second;
    const auto   lo = hi - 1;
    const double s  = (t - lo->first) / (hi->first - lo->first);
    return (1. - s) * lo->second + s * hi->second;
  }


  std::vector<double>
  LoadCurve::breakpoints() const
  {
    std::vector<double> t;
    for (const auto &p : points)
      t.push_back(p.first);
    return t;
  }

  void
  LoadCurveRegistry::parse(const std::string &text)
  {
    for (const std::string &entry : split(text, ';'))
      {
        const auto colon = entry.find(':');
        if (colon == std::string::npos)
          throw InputError("load curve '" + entry + "' must read 'name: t v, t v, ...'");
        const std::string name = trim(entry.substr(0, colon));
        if (name.empty() || name == "none")
          throw InputError("load curve '" + entry + "' needs a name other than 'none'");
        if (curves.count(name))
          throw InputError("load curve '" + name + "' is defined twice");
        std::vector<std::pair<double, double>> points;
        for (const std::string &pt : split(entry.substr(colon + 1), ','))
          {
            const std::vector<double> v = parse_numbers(pt, "load curve '" + name + "'");
            if (v.size() != 2)
              throw InputError("load curve '" + name + "': point '" + pt +
                               "' must be two numbers 't v'");
            points.emplace_back(v[0], v[1]);
          }
        try
          {
            curves.emplace(name, LoadCurve(points));
          }
        catch (const InputError &e)
          {
            throw InputError("load curve '" + name + "': " + e.what());
          }
      }
  }

  const LoadCurve &
  LoadCurveRegistry::get(const std::string &name) const
  {
    if (name.empty() || name == "none")
      return constant_one;
    const auto it = curves.find(name);
    if (it == curves.end())
      throw InputError("unknown load curve '" + name + "' (define it in 'Load curves/Curves')");
    return it->second;
  }

  bool
  LoadCurveRegistry::has(const std::string &name) const
  {
    return name.empty() || name == "none" || curves.count(name) > 0;
  }

  void
  LoadCurveRegistry::add(const std::string &name, const LoadCurve &curve)
  {
    if (!curves.emplace(name, curve).second)
      throw InputError("load curve '" + name + "' is defined twice");
  }

  std::vector<double>
  LoadCurveRegistry::all_breakpoints() const
  {
    std::vector<double> t;
    for (const auto &c : curves)
      for (const double b : c.second.breakpoints())
        t.push_back(b);
    std::sort(t.begin(), t.end());
    t.erase(std::unique(t.begin(), t.end()), t.end());
    return t;
  }
} // namespace thrombosim
