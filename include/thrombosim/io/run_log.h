#pragma once

/**
 * @file
 * What a run says as it goes: the log file (log.txt of the output folder) and the console
 * (rank 0, unless quiet). A step's progress line with its ETA, the "done:" and "time:" lines
 * at the end; on a terminal the progress line is redrawn in place and the other lines are
 * written over it (Output/Progress).
 */

#include <thrombosim/thrombosim.h>

#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

namespace dealii
{
  class TimerOutput;
}

namespace thrombosim
{
  class RunLog
  {
  public:
    /** @p console: this process writes to the console (rank 0, not quiet). */
    explicit RunLog(const bool console);
    /** Finishes a progress line left on the terminal. */
    ~RunLog();

    /** Opens the log file at @p path (continued if @p append); false if it cannot. */
    bool
    open(const std::string &path, const bool append);
    bool
    is_open() const
    {
      return file_.is_open();
    }
    /** The log file, for what goes only there (Newton's iterations, checkpoints). */
    std::ofstream &
    file()
    {
      return file_;
    }

    /** From now on the progress line is redrawn in place (a terminal, Output/Progress). */
    void
    set_terminal(const bool terminal);

    /** A line of the log; also on the console (over the progress display on a terminal). */
    void
    line(const std::string &s);
    /** A step's line: the progress display on a terminal, a console line otherwise. */
    void
    progress(const std::string &s);
    /** Ends the progress display (before the last lines, and when a run ends by an error). */
    void
    end_progress();

    /** What the first line says of a run: the mesh, the dofs, where it runs, its solver. */
    struct Start
    {
      bool          axisymmetric     = false;
      unsigned long n_cells          = 0;
      unsigned long n_dofs           = 0;
      double        reference_volume = 0.; // mm^3
      unsigned int  n_ranks          = 1;
      unsigned int  n_threads        = 1;
      std::string   linear_solver; // the method Linear solver/Type resolved to
      std::string   amg_unsuited;  // why auto kept from amg, where only that did; "" if not
    };
    /** The run's first line, and a second with the reason auto kept from amg, if any. */
    static std::vector<std::string>
    start_lines(const Start &s);

    /** A converged step as the progress line shows it. */
    struct Step
    {
      unsigned int step       = 0;
      double       time       = 0.; // s, at the end of the step
      double       dt         = 0.; // s
      unsigned int newton     = 0;  // iterations
      double       elapsed    = 0.; // wall s since the loop started
      double       steps_left = 0.; // estimated
      unsigned int steps_done = 0;  // steps of this process (a restart's since it resumed)
    };
    /** The progress line of @p s; the ETA is steps_left times the wall time per step. */
    static std::string
    step_line(const Step &s);

    /** A failed step t - dt -> @p t and why (a PhysicsError's message): the step is cut. */
    static std::string
    step_failed_line(const double t, const double dt, const std::string &why);
    /** What a step that fails after three cuts in a row may need (Newton/Max iterations). */
    static std::string
    three_cuts_line(const unsigned int max_newton_iterations);

    /** A checkpoint written after a step, for the log file. */
    struct Checkpoint
    {
      unsigned int   step = 0;
      double         time = 0.;    // s
      std::string    why;          // the parameter or event that asked for it
      double         seconds = 0.; // wall time of the write
      std::uintmax_t bytes   = 0;  // on disk, every rank's file
    };
    static std::string
    checkpoint_line(const Checkpoint &c);

    /**
     * The counts of a finished run ("done:"); linear iterations, AMG set-ups, factorisations
     * and Jacobian assemblies if any.
     */
    struct Totals
    {
      unsigned int  steps             = 0;
      unsigned int  newton_iterations = 0;
      unsigned int  failed_steps      = 0;
      unsigned long linear_iterations = 0;
      unsigned long amg_setups        = 0;
      unsigned long factorisations    = 0; // the direct solver's
      unsigned long jacobians         = 0; // Jacobian assemblies
      double        wall_seconds      = 0.;
      /** Non-empty: the integrator, said with the tolerance and the error estimate. */
      std::string  integrator;
      double       tolerance      = 0.; // Time/Tolerance (0: steps by Newton's iterations)
      unsigned int redone_steps   = 0;
      double       error_estimate = -1.; // negative: none
    };
    static std::string
    done_line(const Totals &t);
    /**
     * The totals of @p s (its counts, redone steps and error estimate), with the linear solver's
     * iterations and AMG set-ups; the integrator and tolerance are the caller's.
     */
    static Totals
    totals(const RunSummary   &s,
           const unsigned long linear_iterations,
           const unsigned long amg_setups);

    /** Where the wall time went ("time:"), each phase with its share of @p wall. */
    struct Phases
    {
      double assembly = 0., solve = 0., history = 0., output = 0.;
    };
    static std::string
    time_line(const Phases &p, const double wall);
    /**
     * The wall time of the phases "assembly", "solve", "history" and "output" of @p timer (0
     * for one never entered), also written to @p summary's assembly_seconds, solve_seconds,
     * history_seconds and output_seconds.
     */
    static Phases
    phase_totals(const dealii::TimerOutput &timer, RunSummary &summary);

  private:
    const bool    console;
    bool          terminal = false;
    std::string   progress_text;
    std::ofstream file_;
  };
} // namespace thrombosim
