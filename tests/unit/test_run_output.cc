// When a run checkpoints (io/checkpoint_policy.h) against a scripted sequence of steps and
// clock values, what every rank agrees on, and the lines a run prints (io/run_log.h,
// io/history_footprint.h, io/solver_parameters.h's choice) against their text.
#include <deal.II/base/timer.h>

#include <thrombosim/io/checkpoint_policy.h>
#include <thrombosim/io/history_footprint.h>
#include <thrombosim/io/run_log.h>
#include <thrombosim/io/solver_parameters.h>

#include <gtest/gtest.h>

#include <chrono>
#include <iostream>
#include <mpi.h>
#include <sstream>
#include <string>
#include <thread>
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

// Requirement: on one rank the agreement after a step is rank 0's own clock (Every seconds due
// or not, from the last checkpoint written) and no signal; the line a signal ends a run with
// names the signal, the step, the time and where the checkpoint is (test_restart.cc reads it
// from a real signal on two ranks).
TEST(CheckpointPolicy, AgreementAndStopLine)
{
  Parameters::Checkpoint settings;
  settings.every_seconds = 10.;
  CheckpointPolicy            policy(settings);
  CheckpointPolicy::Agreement a = policy.agree(MPI_COMM_WORLD, 9.5);
  EXPECT_EQ(a.signal, 0);
  EXPECT_FALSE(a.time_due);
  a = policy.agree(MPI_COMM_WORLD, 10.5);
  EXPECT_EQ(a.signal, 0);
  EXPECT_TRUE(a.time_due);
  policy.written(10.5);
  EXPECT_FALSE(policy.agree(MPI_COMM_WORLD, 20.).time_due);
  EXPECT_TRUE(policy.agree(MPI_COMM_WORLD, 20.5).time_due);

  EXPECT_EQ(CheckpointPolicy::stopped_line(10, 7, 12.5, "out"),
            "stopped by signal 10 after step 7 at t = 1.250e+01 s (checkpoint in "
            "out/checkpoints)");
  EXPECT_EQ(CheckpointPolicy::stopped_line(15, 0, 0., ""),
            "stopped by signal 15 after step 0 at t = 0.000e+00 s (no output directory: no "
            "checkpoint)");
}

// Requirement: the run's first line names the geometry, cells, dofs, volume, ranks, threads
// and the linear solver, and a second line follows only with the reason auto kept from amg.
TEST(RunLog, StartLines)
{
  RunLog::Start s;
  s.axisymmetric     = true;
  s.n_cells          = 12;
  s.n_dofs           = 345;
  s.reference_volume = 0.25;
  s.n_ranks          = 2;
  s.n_threads        = 3;
  s.linear_solver    = "KLU";
  EXPECT_EQ(RunLog::start_lines(s),
            std::vector<std::string>{"thrombosim: axisymmetric, 12 cells, 345 dofs, volume "
                                     "2.500e-01 mm^3, 2 rank(s) x 3 thread(s), linear solver KLU"});
  s.axisymmetric                       = false;
  s.amg_unsuited                       = "the wall is stiff";
  const std::vector<std::string> lines = RunLog::start_lines(s);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0].substr(0, 16), "thrombosim: 3d, ");
  EXPECT_EQ(lines[1], "  Linear solver/Type = auto: direct above Amg above too: the wall is stiff");
}

// Requirement: the first line's solver is what Linear solver/Type = auto resolves to (amg above
// Amg above unknowns, KLU below 2000, MUMPS between), and the reason against amg is named
// only where it alone kept auto from amg: a nearly incompressible solid region (K/G >= 100)
// on a system large enough for amg, not on a small one, nor without a solid region.
TEST(RunLog, LinearSolverChoice)
{
  Parameters          par;
  const unsigned long large = par.solver.amg_above + 1, small = 1000;
  LinearSolverChoice  c = linear_solver_choice(par, large, 1);
  EXPECT_EQ(c.name, "FGMRES + field-split AMG");
  EXPECT_EQ(c.amg_unsuited, "");
  par.mesh.solid_regions  = {1};
  par.solid_region.mu     = 1.;
  par.solid_region.lambda = 200.; // K/G = 200.67
  c                       = linear_solver_choice(par, large, 1);
  EXPECT_EQ(c.name, "MUMPS");
  EXPECT_NE(c.amg_unsuited.find("K/G = 2.007e+02"), std::string::npos) << c.amg_unsuited;
  c = linear_solver_choice(par, small, 1);
  EXPECT_EQ(c.name, "KLU");
  EXPECT_EQ(c.amg_unsuited, "");
  par.solid_region.lambda = 10.; // K/G = 10.67: amg is fine
  c                       = linear_solver_choice(par, large, 1);
  EXPECT_EQ(c.name, "FGMRES + field-split AMG");
  EXPECT_EQ(c.amg_unsuited, "");
}

// Requirement: the failed-step, three-cuts and checkpoint lines keep their text (test_cli.cc
// and test_first_user.cc read them from a run's log).
TEST(RunLog, FailureAndCheckpointLines)
{
  EXPECT_EQ(RunLog::step_failed_line(2.5, 0.5, "J <= 0"),
            "step failed at t = 2.500e+00 (dt = 5.000e-01): J <= 0; cutting the step");
  EXPECT_EQ(RunLog::three_cuts_line(15),
            "  3 cuts in a row have not helped: a failure that does not go away with a smaller "
            "step comes from a load applied at once (ramp it with a load curve, or a stage), too "
            "few Newton iterations (Newton/Max iterations = 15) or an inadmissible target (a "
            "prescribed state the material cannot take)");
  RunLog::Checkpoint c;
  c.step    = 12;
  c.time    = 0.125;
  c.why     = "Checkpoint/Every steps";
  c.seconds = 0.0345;
  c.bytes   = 1234567;
  EXPECT_EQ(RunLog::checkpoint_line(c),
            "checkpoint after step 12 at t = 0.125 (Checkpoint/Every steps; 0.03 s, 1.2 MB)");
  c.time = 1. / 3.;
  c.why  = "signal 10";
  EXPECT_EQ(RunLog::checkpoint_line(c),
            "checkpoint after step 12 at t = 0.333333 (signal 10; 0.03 s, 1.2 MB)");
}

// Requirement: the done line counts the summary's steps, Newton iterations, failed steps and
// wall time; the phases of the run's TimerOutput (a phase never entered is 0) go into the
// time line and into the summary's *_seconds as the timer measured them.
TEST(RunLog, TotalsAndPhases)
{
  RunSummary summary;
  summary.steps             = 20;
  summary.newton_iterations = 60;
  summary.failed_steps      = 1;
  summary.wall_seconds      = 5.656;
  EXPECT_EQ(RunLog::done_line(RunLog::totals(summary, 40, 2)),
            "done: 20 steps, 60 Newton iterations, 1 failed steps, 40 linear iterations, 2 AMG "
            "set-ups, 5.656e+00 s");
  // The summary's factorisations, Jacobian assemblies and error estimate are carried over.
  summary.factorisations      = 25;
  summary.jacobian_assemblies = 31;
  summary.redone_steps        = 3;
  summary.error_estimate      = 2.5e-3;
  const RunLog::Totals t      = RunLog::totals(summary, 40, 2);
  EXPECT_EQ(t.factorisations, 25u);
  EXPECT_EQ(t.jacobians, 31u);
  EXPECT_EQ(t.redone_steps, 3u);
  EXPECT_EQ(t.error_estimate, 2.5e-3);
  EXPECT_TRUE(t.integrator.empty());

  std::ostringstream  unused;
  dealii::TimerOutput timer(unused, dealii::TimerOutput::never, dealii::TimerOutput::wall_times);
  {
    dealii::TimerOutput::Scope scope(timer, "assembly");
    std::this_thread::sleep_for(std::chrono::milliseconds(30));
  }
  {
    dealii::TimerOutput::Scope scope(timer, "output");
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  const auto           measured = timer.get_summary_data(dealii::TimerOutput::total_wall_time);
  const RunLog::Phases p        = RunLog::phase_totals(timer, summary);
  EXPECT_EQ(p.assembly, measured.at("assembly"));
  EXPECT_EQ(p.output, measured.at("output"));
  EXPECT_GE(p.assembly, 0.03);
  EXPECT_GE(p.output, 0.01);
  EXPECT_EQ(p.solve, 0.);
  EXPECT_EQ(p.history, 0.);
  EXPECT_EQ(summary.assembly_seconds, p.assembly);
  EXPECT_EQ(summary.output_seconds, p.output);
  EXPECT_EQ(summary.solve_seconds, 0.);
  EXPECT_EQ(summary.history_seconds, 0.);
}

// Requirement: the fibre history's footprint is the totals over the points (on one rank its
// own): bytes and generations per point, the longest direction's list, and the log's line;
// without points the means are the totals (no division by 0).
TEST(RunLog, HistoryFootprint)
{
  materials::HistoryMemory m;
  m.bytes                         = 1200;
  m.n_generations                 = 30;
  m.max_generations_per_direction = 4;
  const HistoryFootprint f        = history_footprint(m, 8., MPI_COMM_WORLD);
  EXPECT_EQ(f.bytes_per_point, 150.);
  EXPECT_EQ(f.generations_per_point, 3.75);
  EXPECT_EQ(f.max_generations, 4u);
  EXPECT_EQ(f.line(),
            "fibre history: 3.750e+00 generations and 1.500e+02 bytes per point, at most 4 "
            "generations in one direction");
  EXPECT_EQ(history_footprint(m, 0., MPI_COMM_WORLD).bytes_per_point, 1200.);
}
