#include <thrombosim/base/exceptions.h>
#include <thrombosim/base/text.h>
#include <thrombosim/base/time_stepper.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace thrombosim
{
  namespace
  {
    // Relative closeness under which two times are the same instant.
    double
    time_eps(const double scale)
    {
      return 1e-12 * std::max(1., std::abs(scale));
    }
  } // namespace

  TimeStepper::TimeStepper(const Settings &settings)
    : s(settings)
    , t(settings.start_time)
    , dt(settings.initial_step)
  {
    if (!(s.end_time > s.start_time))
      throw InputError("Time/End time must be larger than the start time");
    if (!(s.min_step > 0. && s.min_step <= s.initial_step && s.initial_step <= s.max_step))
      throw InputError("Time: need 0 < Minimum step (" + scientific(s.min_step) +
                       ") <= Initial step (" + scientific(s.initial_step) + ") <= Maximum step (" +
                       scientific(s.max_step) + ")");
    for (const Settings::Segment &g : s.segments)
      if (!(g.end > g.start && s.min_step <= g.initial_step && g.initial_step <= g.max_step))
        throw InputError("Stages: need a positive duration and Minimum step <= initial step "
                         "<= maximum step in every stage");
    if (const Settings::Segment *g = segment_at(t))
      dt = g->initial_step;
    for (const Settings::Segment &g : s.segments)
      {
        must.push_back(g.start);
        must.push_back(g.end);
      }
    for (const double m : s.must_points)
      if (m > s.start_time + time_eps(m) && m < s.end_time - time_eps(m))
        must.push_back(m);
    must.push_back(s.end_time);
    std::sort(must.begin(), must.end());
    must.erase(std::unique(must.begin(),
                           must.end(),
                           [](const double a, const double b) {
                             return std::abs(a - b) <= time_eps(b);
                           }),
               must.end());
  }

  bool
  TimeStepper::finished() const
  {
    return t >= s.end_time - time_eps(s.end_time);
  }

  double
  TimeStepper::next_must_point() const
  {
    for (const double m : must)
      if (m > t + time_eps(m))
        return m;
    return s.end_time;
  }

  double
  TimeStepper::next_step() const
  {
    const double m = next_must_point();
    // Land on the must-point rather than leave a sliver: within 1.1 steps take it whole,
    // within two steps split the remainder evenly.
    const double remaining = m - t;
    const double aim       = aimed_step();
    if (remaining <= 1.1 * aim)
      return remaining;
    if (remaining < 2. * aim)
      return 0.5 * remaining;
    return aim;
  }

  double
  TimeStepper::aimed_step() const
  {
    if (s.order == 2 && last_taken > 0.)
      return std::min(dt, max_bdf2_ratio * last_taken);
    return dt;
  }

  double
  TimeStepper::error_factor(const double error,
                            const double taken,
                            const double lo,
                            const double hi) const
  {
    // The estimate scales with dt^(order + 1), its share with dt; 0.9: a safety margin
    // against a second redo.
    const double ratio = std::max(error / allowed_error(taken), 1e-10);
    const double f     = 0.9 * std::pow(ratio, -1. / s.order);
    return std::min(std::max(f, lo), hi);
  }

  void
  TimeStepper::accept(const unsigned int newton_iterations, const double error)
  {
    const double taken   = next_step();
    const double m       = next_must_point();
    landed_on_must_point = std::abs(t + taken - m) <= time_eps(m);
    t                    = landed_on_must_point ? m : t + taken;
    last_taken           = taken;
    // A step shortened to hit a must-point says nothing about the step size Newton can take
    // (nor about the one the error allows).
    if (taken >= dt * (1. - 1e-12) || !landed_on_must_point)
      dt = taken;
    const bool shortened = taken < dt * (1. - 1e-12) && landed_on_must_point;
    if (s.tolerance > 0.)
      {
        // A step shortened to land says little of the error of the full one: dt stays.
        if (error >= 0. && !shortened)
          dt *= error_factor(error, taken, 0.2, s.growth);
      }
    else if (newton_iterations <= s.easy_iterations)
      dt *= s.growth;
    if (landed_on_must_point && s.reset_at_must_points)
      dt = s.initial_step;
    if (const Settings::Segment *g = segment_at(t))
      if (std::abs(t - g->start) <= time_eps(g->start))
        dt = g->initial_step;
    dt = std::min(std::max(dt, s.min_step), max_step_at(t));
  }

  const TimeStepper::Settings::Segment *
  TimeStepper::segment_at(const double time) const
  {
    for (const Settings::Segment &g : s.segments)
      if (time >= g.start - time_eps(g.start) && time < g.end - time_eps(g.end))
        return &g;
    return nullptr;
  }

  double
  TimeStepper::max_step_at(const double time) const
  {
    const Settings::Segment *g = segment_at(time);
    return g != nullptr ? g->max_step : s.max_step;
  }

  bool
  TimeStepper::reject()
  {
    const double taken = next_step();
    if (taken <= s.min_step * (1. + 1e-12))
      return false;
    dt = std::max(taken * s.cutback, s.min_step);
    return true;
  }

  bool
  TimeStepper::reject_for_error(const double error)
  {
    const double taken = next_step();
    if (taken <= s.min_step * (1. + 1e-12))
      return false;
    dt = std::max(taken * error_factor(error, taken, 0.2, 0.9), s.min_step);
    return true;
  }
} // namespace thrombosim
