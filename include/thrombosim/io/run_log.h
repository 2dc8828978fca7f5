#pragma once

/**
 * @file
 * What a run says as it goes: the log file (log.txt of the output folder) and the console
 * (rank 0, unless quiet). A step's progress line with its ETA, the "done:" and "time:" lines
 * at the end; on a terminal the progress line is redrawn in place and the other lines are
 * written over it (Output/Progress).
 */

#include <fstream>
#include <string>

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
    };
    static std::string
    done_line(const Totals &t);

    /** Where the wall time went ("time:"), each phase with its share of @p wall. */
    struct Phases
    {
      double assembly = 0., solve = 0., history = 0., output = 0.;
    };
    static std::string
    time_line(const Phases &p, const double wall);

  private:
    const bool    console;
    bool          terminal = false;
    std::string   progress_text;
    std::ofstream file_;
  };
} // namespace thrombosim
