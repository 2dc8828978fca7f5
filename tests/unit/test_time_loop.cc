// The time loop apart from the FE problem (base/time_loop.h): a scripted system whose steps
// fail on demand. The expected steps are the stepper's rule worked by hand: a converged step
// in at most Easy iterations grows by the growth factor, a failed one is cut by the cutback
// factor down to the minimum step, the step lands on each must-point.
#include <thrombosim/base/exceptions.h>
#include <thrombosim/base/time_loop.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

using namespace thrombosim;

namespace
{
  /** A system whose step n fails failures[n] times, then converges in `iterations`. */
  class ScriptedSystem : public SteppedSystem
  {
  public:
    const TimeLoop                             *loop = nullptr;
    std::map<unsigned int, unsigned int>        failures;             // step -> attempts that fail
    unsigned int                                always_fail_from = 0; // 0: never
    unsigned int                                iterations       = 2;
    std::vector<std::pair<double, double>>      attempts; // (t_old, dt)
    std::vector<unsigned int>                   step_of;  // the step number of each attempt
    std::vector<double>                         accepted; // the time after each converged step
    std::vector<bool>                           on_must;  // ... and whether it is a must-point
    std::vector<std::pair<std::size_t, double>> stages;   // (stage, time of its start)
    std::vector<unsigned int>                   cuts_at_reject;
    unsigned int                                after = 0, gave_up = 0;
    std::function<double(double)>               error_of; // dt -> error estimate (empty: none)
    std::vector<std::pair<double, double>>      redone;   // (dt, error) of each redone step
    std::vector<double>                         errors_accepted;
    double                                      last_error = -1.;

    void
    enter_stage(const std::size_t k) override
    {
      stages.emplace_back(k, loop->time());
    }
    unsigned int
    advance(const unsigned int step, const double t_old, const double dt) override
    {
      attempts.emplace_back(t_old, dt);
      step_of.push_back(step);
      if (always_fail_from != 0 && step >= always_fail_from)
        throw PhysicsError("scripted failure");
      if (failures[step] > 0)
        {
          --failures[step];
          throw PhysicsError("scripted failure");
        }
      return iterations;
    }
    void
    accept(const TimeLoop &l, const unsigned int, const double) override
    {
      accepted.push_back(l.time());
      errors_accepted.push_back(last_error);
      on_must.push_back(l.stepper().at_must_point());
    }
    void
    reject(const TimeLoop &l, const double, const double, const PhysicsError &) override
    {
      cuts_at_reject.push_back(l.cuts());
    }
    std::string
    give_up(const TimeLoop &) override
    {
      ++gave_up;
      return "scripted state kept";
    }
    void
    after_attempt(const TimeLoop &, const bool) override
    {
      ++after;
    }
    double
    step_error(const double dt) override
    {
      last_error = error_of ? error_of(dt) : -1.;
      return last_error;
    }
    void
    redo(const TimeLoop &, const double, const double dt, const double error) override
    {
      redone.emplace_back(dt, error);
    }
  };

  TimeLoop::Settings
  settings()
  {
    TimeLoop::Settings s;
    s.stepper.start_time      = 0.;
    s.stepper.end_time        = 10.;
    s.stepper.initial_step    = 1.;
    s.stepper.min_step        = 0.1;
    s.stepper.max_step        = 4.;
    s.stepper.growth          = 1.5;
    s.stepper.cutback         = 0.5;
    s.stepper.easy_iterations = 4;
    return s;
  }
} // namespace

// Requirement: a step that fails k times is cut back k times and retried from the same time;
// the cuts count the failures in a row and start again after a converged step.
TEST(TimeLoop, FailedStepIsCutBackAndRetried)
{
  TimeLoop       loop(settings());
  ScriptedSystem sys;
  sys.loop        = &loop;
  sys.failures[2] = 2;
  loop.run(sys);
  // By hand: step 1 takes dt = 1 and grows it to 1.5 (2 <= 4 iterations); step 2 fails at
  // 1.5 and 0.75 (cutback 0.5 each), converges at 0.375 and grows it to 0.5625.
  ASSERT_GE(sys.attempts.size(), 5u);
  const std::vector<std::pair<double, double>> expected = {
    {0., 1.}, {1., 1.5}, {1., 0.75}, {1., 0.375}, {1.375, 0.5625}};
  for (std::size_t i = 0; i < expected.size(); ++i)
    {
      EXPECT_DOUBLE_EQ(sys.attempts[i].first, expected[i].first) << "attempt " << i;
      EXPECT_DOUBLE_EQ(sys.attempts[i].second, expected[i].second) << "attempt " << i;
    }
  EXPECT_EQ(sys.step_of[1], 2u);
  EXPECT_EQ(sys.step_of[3], 2u); // the retries are the same step
  EXPECT_EQ(sys.step_of[4], 3u);
  EXPECT_EQ(sys.cuts_at_reject, (std::vector<unsigned int>{1, 2}));
  EXPECT_EQ(loop.cuts(), 0u);
  EXPECT_EQ(sys.after, sys.attempts.size()); // after every attempt, converged or not
  EXPECT_EQ(loop.step(), sys.accepted.size());
  EXPECT_DOUBLE_EQ(loop.time(), 10.);
}

// Requirement: a step that keeps failing is cut down to the minimum step and the run ends
// with a PhysicsError that names the time, the minimum step and what the system kept.
TEST(TimeLoop, GivesUpAtTheMinimumStep)
{
  TimeLoop       loop(settings());
  ScriptedSystem sys;
  sys.loop             = &loop;
  sys.always_fail_from = 2;
  try
    {
      loop.run(sys);
      FAIL() << "no PhysicsError";
    }
  catch (const PhysicsError &e)
    {
      EXPECT_EQ(std::string(e.what()),
                "cannot continue at t = 1.000e+00: scripted failure even with the minimum step "
                "1.000e-01 s; scripted state kept (step 1, t = 1.000e+00 s)");
    }
  // By hand: 1.5, 0.75, 0.375, 0.1875, then max(0.09375, 0.1) = 0.1, which fails too.
  const std::vector<double> dts = {1.5, 0.75, 0.375, 0.1875, 0.1};
  ASSERT_EQ(sys.attempts.size(), 1 + dts.size());
  for (std::size_t i = 0; i < dts.size(); ++i)
    EXPECT_DOUBLE_EQ(sys.attempts[1 + i].second, dts[i]) << "attempt " << 1 + i;
  EXPECT_EQ(sys.gave_up, 1u);
  EXPECT_EQ(loop.cuts(), 5u);
}

// Requirement: the stages start in order, each when the time reaches its start, before
// t = 0; the steps land on every must-point and on the stages' ends exactly.
TEST(TimeLoop, StagesInOrderAndMustPointsExactly)
{
  TimeLoop::Settings s  = settings();
  s.stepper.start_time  = -30.;
  s.stepper.segments    = {{-30., -20., 1., 5.}, {-20., 0., 2., 10.}, {0., 10., 1., 4.}};
  s.stepper.must_points = {2.5, 7.};
  s.stage_durations     = {10., 20.};
  TimeLoop       loop(s);
  ScriptedSystem sys;
  sys.loop = &loop;
  loop.start_stages(sys); // as the problem does before its first output
  ASSERT_EQ(sys.stages.size(), 1u);
  loop.run(sys);
  ASSERT_EQ(sys.stages.size(), 2u);
  EXPECT_EQ(sys.stages[0].first, 0u);
  EXPECT_EQ(sys.stages[0].second, -30.);
  EXPECT_EQ(sys.stages[1].first, 1u);
  EXPECT_EQ(sys.stages[1].second, -20.); // exactly: the stage's end is a must-point
  for (const double m : {-20., 0., 2.5, 7., 10.})
    {
      bool hit = false;
      for (std::size_t i = 0; i < sys.accepted.size(); ++i)
        if (sys.accepted[i] == m)
          {
            hit = true;
            EXPECT_TRUE(sys.on_must[i]) << m;
          }
      EXPECT_TRUE(hit) << "must-point " << m << " not hit exactly";
    }
  // Stage 0 by hand: 1, 1.5, 2.25 (4.75 s, 5.25 s left); 5.25 < 2 * 3.375 is split evenly,
  // 2.625, and the second half is within 1.1 of the grown step 2.625 * 1.5: it lands on -20.
  ASSERT_GE(sys.attempts.size(), 6u);
  EXPECT_DOUBLE_EQ(sys.attempts[2].second, 2.25);
  EXPECT_DOUBLE_EQ(sys.attempts[3].second, 2.625);
  EXPECT_DOUBLE_EQ(sys.attempts[4].second, 2.625);
  EXPECT_DOUBLE_EQ(sys.attempts[5].second, 2.); // stage 1's initial step
}

// Requirement: a run that needs more steps than Time/Maximum steps is refused before it
// starts, and one whose steps run out stops with the time it reached.
TEST(TimeLoop, MaximumStepsRefused)
{
  TimeLoop::Settings s = settings();
  s.max_steps          = 5;
  // The fewest steps: (10 - 0) / Maximum step 1 = 10 > 5.
  s.stepper.max_step = 1.;
  try
    {
      TimeLoop(s).check_step_count();
      FAIL() << "no InputError";
    }
  catch (const InputError &e)
    {
      EXPECT_EQ(std::string(e.what()),
                "Time/Maximum steps = 5: this run needs at least 1.000e+01 steps (End time, "
                "Maximum step, Must points, Stages)");
    }
  // 12 allowed, 10 needed at least; without growth the step stays 0.5: 20 steps.
  s.max_steps            = 12;
  s.stepper.initial_step = 0.5;
  s.stepper.growth       = 1.;
  TimeLoop       loop(s);
  ScriptedSystem sys;
  sys.loop = &loop;
  try
    {
      loop.run(sys);
      FAIL() << "no InputError";
    }
  catch (const InputError &e)
    {
      EXPECT_EQ(std::string(e.what()),
                "Time/Maximum steps = 12 reached at t = 6.000e+00 s of 1.000e+01 s");
    }
  EXPECT_EQ(sys.accepted.size(), 12u);
}

// Requirement: the ETA's step count is the stepper's growth to the largest step worked out:
// from dt = 1 with growth 1.5 to at most 4 over 10 s, 4 growing steps cover
// (1.5^4 - 1) / 0.5 = 8.125 s and one more of 4 s the rest.
TEST(TimeLoop, RemainingSteps)
{
  TimeLoop loop(settings());
  EXPECT_EQ(loop.remaining_steps(), 5.);
  // A state and its restore continue where it was.
  ScriptedSystem sys;
  sys.loop = &loop;
  loop.run(sys);
  EXPECT_EQ(loop.remaining_steps(), 0.);
  TimeLoop again(settings());
  again.restore(loop.state());
  EXPECT_EQ(again.step(), loop.step());
  EXPECT_EQ(again.time(), loop.time());
  EXPECT_TRUE(again.stepper().finished());
}

// Requirement (issue 27): with Time/Tolerance the step follows the error estimate, each step
// allowed its share tol dt / (t_{n+1} - t_start) of the tolerance (so that each decade of
// time gets about 2.3 tol). For a scripted BDF2 error e = K dt^3: a step above its share is
// redone with dt max(0.2, 0.9 (share / e)^(1/2)); every accepted step is within its share;
// the step grows at most by the growth factor and never to more than twice the step before
// (BDF2's ratio).
TEST(TimeLoop, ErrorControlledStepsMeetTheTolerance)
{
  TimeLoop::Settings s   = settings();
  s.stepper.order        = 2;
  s.stepper.tolerance    = 1e-3;
  s.stepper.end_time     = 40.;
  s.stepper.max_step     = 10.;
  s.stepper.initial_step = 4.;
  s.stepper.min_step     = 1e-3;
  const double   K       = 1e-4;
  TimeLoop       loop(s);
  ScriptedSystem sys;
  sys.loop     = &loop;
  sys.error_of = [&](const double dt) { return K * dt * dt * dt; };
  loop.run(sys);
  // By hand: the first step's share is the whole tolerance (t_1 - t_start = dt); at dt = 4
  // the error is 6.4 times it: dt = 4 x 0.9 / sqrt(6.4) = 1.4230, within its share.
  ASSERT_EQ(sys.redone.size(), 1u);
  EXPECT_DOUBLE_EQ(sys.redone[0].first, 4.);
  EXPECT_DOUBLE_EQ(sys.attempts[1].second, 4. * 0.9 / std::sqrt(6.4));
  ASSERT_EQ(sys.errors_accepted.size(), sys.accepted.size());
  double t_old = 0.;
  for (std::size_t i = 0; i < sys.accepted.size(); ++i)
    {
      const double dt = sys.accepted[i] - t_old;
      EXPECT_LE(sys.errors_accepted[i], 1e-3 * dt / sys.accepted[i] * (1. + 1e-12)) << i;
      t_old = sys.accepted[i];
    }
  std::vector<double> taken;
  for (std::size_t i = 1; i < sys.accepted.size(); ++i)
    taken.push_back(sys.accepted[i] - sys.accepted[i - 1]);
  ASSERT_GE(taken.size(), 6u);
  for (std::size_t i = 1; i < taken.size(); ++i)
    {
      EXPECT_LE(taken[i], 2. * taken[i - 1] * (1. + 1e-12));
      EXPECT_LE(taken[i], s.stepper.growth * taken[i - 1] * (1. + 1e-12));
    }
  EXPECT_DOUBLE_EQ(loop.time(), 40.);

  // From a small step the step grows by at most the growth factor.
  s.stepper.initial_step = 0.1;
  TimeLoop       small(s);
  ScriptedSystem sys_small;
  sys_small.loop     = &small;
  sys_small.error_of = sys.error_of;
  small.run(sys_small);
  EXPECT_TRUE(sys_small.redone.empty());
  EXPECT_DOUBLE_EQ(sys_small.attempts[1].second, 0.15);
  EXPECT_DOUBLE_EQ(sys_small.attempts[2].second, 0.225);
}

// Requirement (issue 27): a BDF2 step is at most twice the step before it, also after a
// step shortened to land on a must-point (the growth factor alone would allow more).
TEST(TimeLoop, Bdf2StepRatioIsBounded)
{
  TimeLoop::Settings s           = settings();
  s.stepper.order                = 2;
  s.stepper.growth               = 3.;
  s.stepper.must_points          = {2.05};
  s.stepper.reset_at_must_points = false;
  TimeLoop       loop(s);
  ScriptedSystem sys;
  sys.loop = &loop;
  loop.run(sys);
  // By hand: [0, 1] grows dt to 3; the step to 2.05 is 1.05 (shortened, dt stays, grows to
  // the maximum 4); the next is at most 2 x 1.05.
  ASSERT_GE(sys.attempts.size(), 3u);
  EXPECT_NEAR(sys.attempts[1].second, 1.05, 1e-12);
  EXPECT_NEAR(sys.attempts[2].second, 2.1, 1e-12);
  // Backward Euler has no such bound: the same run takes the grown step at once.
  s.stepper.order = 1;
  TimeLoop       be(s);
  ScriptedSystem sys_be;
  sys_be.loop = &be;
  be.run(sys_be);
  EXPECT_NEAR(sys_be.attempts[1].second, 1.05, 1e-12);
  EXPECT_NEAR(sys_be.attempts[2].second, 3.975, 1e-12); // (10 - 2.05) / 2: two even steps
}
