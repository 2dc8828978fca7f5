// When a run checkpoints (io/checkpoint_policy.h) against a scripted sequence of steps and
// clock values, and the lines a run prints (io/run_log.h) against their text.
#include <thrombosim/io/checkpoint_policy.h>
#include <thrombosim/io/run_log.h>

#include <gtest/gtest.h>

#include <iostream>
#include <sstream>
#include <string>
#include <vector>

using namespace thrombosim;

// Requirement: every N converged steps, at must-points, every S s of wall time since the last
// checkpoint of any kind; none after a failed attempt or at the end; the newest Keep kept.
TEST(CheckpointPolicy, ScriptedStepsAndClock)
{
  Parameters::Checkpoint settings;
  settings.every_steps   = 3;
  settings.every_seconds = 10.;
  settings.must_points   = true;
  settings.keep          = 2;
  CheckpointPolicy policy(settings);
  struct Row
  {
    unsigned int step;
    bool         converged, must, finished;
    double       wall;
    std::string  reason;
  };
  // The clock starts at 0; each written checkpoint restarts it.
  const std::vector<Row> script = {
    {1, true, false, false, 2., ""},
    {1, false, false, false, 4., ""}, // a failed attempt: never
    {2, true, false, false, 5., ""},
    {3, true, false, false, 6., "Checkpoint/Every steps"},
    {4, true, true, false, 7., "Checkpoint/At must points"},
    {5, true, false, false, 16.9, ""}, // 9.9 s since the last one
    {5, false, false, false, 17., ""}, // due by the clock, but a failed attempt
    {6, true, false, false, 17.5, "Checkpoint/Every steps"},
    {7, true, false, false, 27.5, "Checkpoint/Every seconds"},
    {8, true, true, true, 99., ""}, // the end: the outputs are complete
  };
  for (const Row &r : script)
    {
      CheckpointPolicy::Step s;
      s.step                = r.step;
      s.converged           = r.converged;
      s.at_must_point       = r.must;
      s.finished            = r.finished;
      s.time_due            = policy.time_due(r.wall);
      const std::string why = policy.reason(s);
      EXPECT_EQ(why, r.reason) << "step " << r.step << " at " << r.wall << " s";
      if (!why.empty())
        policy.written(r.wall);
    }
  EXPECT_TRUE(policy.keeps(0));
  EXPECT_TRUE(policy.keeps(1));
  EXPECT_FALSE(policy.keeps(2));

  // Each kind off: nothing by steps, by must-points or by the clock.
  settings.every_steps   = 0;
  settings.every_seconds = 0.;
  settings.must_points   = false;
  const CheckpointPolicy none(settings);
  CheckpointPolicy::Step s;
  s.step          = 6;
  s.converged     = true;
  s.at_must_point = true;
  s.time_due      = none.time_due(1e9);
  EXPECT_FALSE(s.time_due);
  EXPECT_EQ(none.reason(s), "");
}

// Requirement: the progress, done and time lines keep their text (tests/regression/test_cli.cc
// and test_solvers.cc read them); the ETA is the steps left times the wall time per step.
TEST(RunLog, Lines)
{
  RunLog::Step st;
  st.step       = 7;
  st.time       = 12.5;
  st.dt         = 2.5;
  st.newton     = 3;
  st.elapsed    = 4.;
  st.steps_left = 3.;
  st.steps_done = 6; // 4 s / 6 steps * 3 steps = 2 s
  EXPECT_EQ(RunLog::step_line(st),
            "step     7  t = 1.250e+01 s  dt = 2.500e+00 s  Newton 3  elapsed 4.0 s  ETA 2.0 s "
            "(3 steps)");
  RunLog::Totals t;
  t.steps             = 20;
  t.newton_iterations = 60;
  t.failed_steps      = 1;
  t.wall_seconds      = 5.656;
  EXPECT_EQ(RunLog::done_line(t),
            "done: 20 steps, 60 Newton iterations, 1 failed steps, 5.656e+00 s");
  t.linear_iterations = 40;
  t.amg_setups        = 2;
  EXPECT_EQ(RunLog::done_line(t),
            "done: 20 steps, 60 Newton iterations, 1 failed steps, 40 linear iterations, 2 AMG "
            "set-ups, 5.656e+00 s");
  // The direct solver's factorisations and the Jacobian assemblies (Newton's Jacobian reuse)
  // after the earlier counts, so that the patterns that read those still match.
  t.factorisations = 25;
  t.jacobians      = 31;
  EXPECT_EQ(RunLog::done_line(t),
            "done: 20 steps, 60 Newton iterations, 1 failed steps, 40 linear iterations, 2 AMG "
            "set-ups, 25 factorisations, 31 Jacobian assemblies, 5.656e+00 s");
  RunLog::Phases p;
  p.assembly = 2.36;
  p.solve    = 1.33;
  p.history  = 0.03;
  p.output   = 12.;
  EXPECT_EQ(RunLog::time_line(p, 20.),
            "time: assembly 2.36 s (12 %), linear solves 1.33 s (7 %), fibre history 0.03 s (0 "
            "%), output 12.0 s (60 %), the rest 4.28 s (21 %)");

  // Without a terminal every line goes to the console as it is; a quiet log says nothing.
  std::ostringstream out;
  auto *const        old = std::cout.rdbuf(out.rdbuf());
  {
    RunLog console(true);
    console.set_terminal(false);
    console.progress("step 1");
    console.line("note");
    RunLog quiet(false);
    quiet.line("unseen");
  }
  std::cout.rdbuf(old);
  EXPECT_EQ(out.str(), "step 1\nnote\n");
}
