// Unit tests of the load stages (io/stages.h, io/material_parameters.h) and of the time
// stepper's segments: the stages run before t = 0 with their own steps, define the load curves
// they ramp or switch on, and keep the reactions off unless they say otherwise.
#include <thrombosim/base/exceptions.h>
#include <thrombosim/base/load_curve.h>
#include <thrombosim/base/time_loop.h>
#include <thrombosim/base/time_stepper.h>
#include <thrombosim/io/material_parameters.h>
#include <thrombosim/io/stages.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

using namespace thrombosim;

namespace
{
  Parameters
  staged()
  {
    Parameters p;
    p.stages               = parse_stages("pressure: 100, step 5 20, ramp pb 10; platelets: 50, "
                                          "ramp ta 50, on switch; perfusion: 10, set pl, reactions");
    p.time.end_time        = 1000.;
    p.time.initial_step    = 1.;
    p.time.min_step        = 1e-3;
    p.time.max_step        = 200.;
    p.time.growth          = 2.;
    p.time.easy_iterations = 4;
    p.time.cutback         = 0.5;
    p.thrombus.reactions_start = 0.;
    Parameters::Solute pl;
    pl.name = "pl";
    p.solutes.list.push_back(pl);
    return p;
  }
} // namespace

// Requirement: the stage list is read with every option, and malformed entries are refused
// with a message naming the stage.
TEST(Stages, ParseAndRefuse)
{
  const Parameters p = staged();
  ASSERT_EQ(p.stages.size(), 3u);
  EXPECT_EQ(p.stages[0].name, "pressure");
  EXPECT_DOUBLE_EQ(p.stages[0].duration, 100.);
  EXPECT_DOUBLE_EQ(p.stages[0].initial_step, 5.);
  EXPECT_DOUBLE_EQ(p.stages[0].max_step, 20.);
  ASSERT_EQ(p.stages[0].ramps.size(), 1u);
  EXPECT_EQ(p.stages[1].switch_on, std::vector<std::string>{"switch"});
  EXPECT_EQ(p.stages[2].set_solutes, std::vector<std::string>{"pl"});
  EXPECT_TRUE(p.stages[2].reactions);
  EXPECT_FALSE(p.stages[0].reactions);
  EXPECT_DOUBLE_EQ(p.start_time(), -160.);
  for (const char *bad : {"x",
                          "a: -1",
                          "a: 10, ramp pb 20",
                          "a: 10, jump",
                          "a: 1; a: 2",
                          "two words: 1",
                          "a: 10, step 5 1"})
    {
      try
        {
          parse_stages(bad);
          ADD_FAILURE() << "accepted '" << bad << "'";
        }
      catch (const InputError &e)
        {
          EXPECT_NE(std::string(e.what()).find("Stages/List"), std::string::npos) << e.what();
        }
    }
}

// Requirement: a stage's curves are 0 before it, ramp linearly over the given time and hold 1
// after; a switched curve acts from just after the stage start (left-continuous).
TEST(Stages, CurvesTheyDefine)
{
  const Parameters  p = staged();
  LoadCurveRegistry curves;
  add_stage_curves(p, curves);
  EXPECT_DOUBLE_EQ(curves.get("pb").value(-170.), 0.);
  EXPECT_DOUBLE_EQ(curves.get("pb").value(-160.), 0.);
  EXPECT_DOUBLE_EQ(curves.get("pb").value(-155.), 0.5);
  EXPECT_DOUBLE_EQ(curves.get("pb").value(0.), 1.);
  EXPECT_DOUBLE_EQ(curves.get("ta").value(-60.), 0.);
  EXPECT_DOUBLE_EQ(curves.get("ta").value(-35.), 0.5);
  EXPECT_DOUBLE_EQ(curves.get("switch").value(-60.), 0.);
  EXPECT_DOUBLE_EQ(curves.get("switch").value(-59.999), 1.);
  // A stage cannot redefine a curve, nor set an unknown solute.
  LoadCurveRegistry twice;
  twice.parse("pb: 0 0, 1 1");
  EXPECT_THROW(add_stage_curves(p, twice), InputError);
  Parameters unknown            = p;
  unknown.stages[2].set_solutes = {"nothing"};
  LoadCurveRegistry fresh;
  EXPECT_THROW(add_stage_curves(unknown, fresh), InputError);
}

// Requirement: reactions act in the stages that say so and from Thrombus/Reactions start on,
// measured exactly over any step.
TEST(Stages, ReactionWindows)
{
  const Parameters p = staged();
  EXPECT_DOUBLE_EQ(reaction_step(p, -160., -100.), 0.); // pressure: off
  EXPECT_DOUBLE_EQ(reaction_step(p, -12., -5.), 5.);    // into perfusion (-10..0): on
  EXPECT_DOUBLE_EQ(reaction_step(p, -5., 5.), 10.);     // perfusion, then the evolution
  EXPECT_DOUBLE_EQ(reaction_step(p, 10., 30.), 20.);
}

// Requirement: the stepper starts at the first stage, takes each stage's steps (restarting from
// its initial step, never above its maximum), lands on every stage boundary, and after the
// stages steps as the Time section says.
TEST(Stages, StepperSegments)
{
  const Parameters  p = staged();
  LoadCurveRegistry curves;
  add_stage_curves(p, curves);
  TimeStepper::Settings ts = run_time_settings(p, curves);
  TimeStepper           stepper(ts);
  EXPECT_DOUBLE_EQ(stepper.time(), -160.);
  EXPECT_DOUBLE_EQ(stepper.next_step(), 5.);
  std::vector<double> times{stepper.time()};
  while (!stepper.finished())
    {
      const double t0 = stepper.time(), dt = stepper.next_step();
      const double limit = t0 < -60. ? 20. : (t0 < 0. ? 200. : 200.);
      EXPECT_LE(dt, limit * (1. + 1e-12)) << "at t = " << t0;
      stepper.accept(1);
      times.push_back(stepper.time());
      if (std::abs(t0) < 1e-9) // the evolution restarts from Time/Initial step
        {
          EXPECT_DOUBLE_EQ(dt, 1.);
        }
    }
  for (const double b : {-160., -60., -10., 0., 1000.})
    EXPECT_NE(std::find(times.begin(), times.end(), b), times.end()) << b;
}

// Requirement: the time loop of a run takes the stepper of run_time_settings() (from the first
// stage's start), each stage's duration in order and Time/Maximum steps.
TEST(Stages, TimeLoopSettings)
{
  Parameters p     = staged();
  p.time.max_steps = 77;
  LoadCurveRegistry curves;
  add_stage_curves(p, curves);
  const TimeLoop::Settings s = time_loop_settings(p, curves);
  EXPECT_EQ(s.stage_durations, (std::vector<double>{100., 50., 10.}));
  EXPECT_EQ(s.max_steps, 77u);
  EXPECT_DOUBLE_EQ(s.stepper.start_time, -160.);
  EXPECT_EQ(s.stepper.segments.size(), 4u); // three stages and the evolution after them
  EXPECT_DOUBLE_EQ(s.stepper.initial_step, 1.);
}
