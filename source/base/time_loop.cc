/**
 * @file
 * The time loop (base/time_loop.h): stages, steps, retries and the step guard.
 */

#include <thrombosim/base/exceptions.h>
#include <thrombosim/base/text.h>
#include <thrombosim/base/time_loop.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace thrombosim
{
  namespace
  {
    /**
     * The steps to cover a length @p L from step @p dt0 when the step grows by @p g up to
     * @p M: the geometric part, then whole steps of M.
     */
    double
    steps_for(const double L, const double dt0, const double M, const double g)
    {
      if (L <= 0.)
        return 0.;
      if (g > 1. + 1e-12 && dt0 < M)
        {
          const double n_grow  = std::ceil(std::log(M / dt0) / std::log(g));
          const double covered = dt0 * (std::pow(g, n_grow) - 1.) / (g - 1.);
          return covered >= L ? std::ceil(std::log(1. + L * (g - 1.) / dt0) / std::log(g)) :
                                n_grow + std::ceil((L - covered) / M);
        }
      return std::ceil(L / std::max(dt0, 1e-300));
    }
  } // namespace



  TimeLoop::TimeLoop(const Settings &settings)
    : s(settings)
    , time_stepper(settings.stepper)
  {
    position.stage_start = settings.stepper.start_time;
  }



  void
  TimeLoop::check_step_count() const
  {
    // The fewest steps the run can take: every segment at its largest step, every must-point.
    const TimeStepper::Settings &ts = s.stepper;
    double                       n = ts.must_points.size(), covered = 0.;
    for (const auto &g : ts.segments)
      {
        n += (g.end - g.start) / g.max_step;
        covered += g.end - g.start;
      }
    n += std::max(0., ts.end_time - ts.start_time - covered) / ts.max_step;
    if (n > double(s.max_steps))
      throw InputError("Time/Maximum steps = " + std::to_string(s.max_steps) +
                       ": this run needs at least " + scientific(n) +
                       " steps (End time, Maximum step, Must points, Stages)");
  }



  void
  TimeLoop::start_stages(SteppedSystem &system)
  {
    const double t = time();
    while (position.next_stage < s.stage_durations.size() &&
           t >= position.stage_start - 1e-12 * std::max(1., std::abs(position.stage_start)))
      {
        system.enter_stage(position.next_stage);
        position.stage_start += s.stage_durations[position.next_stage];
        ++position.next_stage;
      }
  }



  void
  TimeLoop::run(SteppedSystem &system)
  {
    check_step_count();
    while (!time_stepper.finished())
      {
        start_stages(system);
        const double t_old      = time();
        const double dt         = time_stepper.next_step();
        unsigned int iterations = 0;
        double       error      = -1.;
        bool         converged  = false;
        try
          {
            iterations = system.advance(position.step + 1, t_old, dt);
            error      = system.step_error(dt);
            converged  = true;
          }
        catch (const PhysicsError &e)
          {
            ++position.cuts;
            system.reject(*this, t_old, dt, e);
            if (!time_stepper.reject())
              {
                const std::string kept = system.give_up(*this);
                throw PhysicsError("cannot continue at t = " + scientific(t_old) + ": " + e.what() +
                                   " even with the minimum step " + scientific(s.stepper.min_step) +
                                   " s; " + kept + " (step " + std::to_string(position.step) +
                                   ", t = " + scientific(t_old) + " s)");
              }
          }
        // Too inaccurate: redone smaller (at the minimum step it is taken as it is).
        if (converged && time_stepper.too_inaccurate(error) && time_stepper.reject_for_error(error))
          {
            system.redo(*this, t_old, dt, error);
            system.after_attempt(*this, false);
            continue;
          }
        if (converged)
          {
            time_stepper.accept(iterations, error);
            ++position.step;
            position.cuts = 0;
            system.accept(*this, iterations, dt);
            if (position.step >= s.max_steps && !time_stepper.finished())
              throw InputError("Time/Maximum steps = " + std::to_string(s.max_steps) +
                               " reached at t = " + scientific(time()) + " s of " +
                               scientific(s.stepper.end_time) + " s");
          }
        system.after_attempt(*this, converged);
      }
  }



  double
  TimeLoop::remaining_steps() const
  {
    if (time_stepper.finished())
      return 0.;
    // Steps left if the step grows by the growth factor up to the largest step between the
    // must-points ahead and restarts from the initial step at each (cuts ignored).
    const TimeStepper::Settings &ts = s.stepper;
    const double                 t  = time();
    std::vector<double>          ahead;
    for (const double m : ts.must_points)
      if (m > t && m < ts.end_time)
        ahead.push_back(m);
    for (const auto &seg : ts.segments)
      for (const double m : {seg.start, seg.end})
        if (m > t && m < ts.end_time)
          ahead.push_back(m);
    ahead.push_back(ts.end_time);
    std::sort(ahead.begin(), ahead.end());
    double steps = 0., from = t, dt0 = time_stepper.next_step();
    for (const double m : ahead)
      {
        if (m <= from)
          continue;
        double M = ts.max_step;
        for (const auto &seg : ts.segments)
          if (from >= seg.start && from < seg.end)
            M = seg.max_step;
        steps += steps_for(m - from, std::min(dt0, M), M, ts.growth);
        from = m;
        dt0  = ts.reset_at_must_points ? ts.initial_step : M;
        for (const auto &seg : ts.segments)
          if (std::abs(m - seg.start) <= 1e-12 * std::max(1., std::abs(m)))
            dt0 = seg.initial_step;
      }
    return std::max(0., steps);
  }



  TimeLoop::State
  TimeLoop::state() const
  {
    State st   = position;
    st.stepper = time_stepper.state();
    return st;
  }



  void
  TimeLoop::restore(const State &state)
  {
    position = state;
    time_stepper.restore(state.stepper);
  }
} // namespace thrombosim
