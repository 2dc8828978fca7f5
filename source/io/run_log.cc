/**
 * @file
 * What a run says as it goes (io/run_log.h).
 */

#include <deal.II/base/timer.h>

#include <thrombosim/base/text.h>
#include <thrombosim/io/run_log.h>

#include <algorithm>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

namespace thrombosim
{
  namespace
  {
    /** "S s (P %)": @p seconds and its share of @p total. */
    std::string
    share(const double seconds, const double total)
    {
      std::ostringstream s;
      s << std::fixed << std::setprecision(seconds < 10. ? 2 : 1) << seconds << " s ("
        << std::setprecision(0) << 100. * seconds / std::max(total, 1e-300) << " %)";
      return s.str();
    }
  } // namespace



  RunLog::RunLog(const bool console_in)
    : console(console_in)
  {}



  RunLog::~RunLog()
  {
    end_progress();
  }



  bool
  RunLog::open(const std::string &path, const bool append)
  {
    file_.open(path, append ? std::ios::app : std::ios::trunc);
    return bool(file_);
  }



  void
  RunLog::set_terminal(const bool terminal_in)
  {
    terminal = terminal_in && console;
  }



  void
  RunLog::line(const std::string &s)
  {
    if (file_.is_open())
      file_ << s << '\n' << std::flush;
    if (!console)
      return;
    // On a terminal the line replaces the progress display, which is redrawn after it.
    if (terminal)
      std::cout << "\r\033[K" << s << '\n' << progress_text << std::flush;
    else
      std::cout << s << '\n' << std::flush;
  }



  void
  RunLog::progress(const std::string &s)
  {
    if (file_.is_open())
      file_ << s << '\n' << std::flush;
    if (!console)
      return;
    if (terminal)
      {
        progress_text = s;
        std::cout << "\r\033[K" << s << std::flush;
      }
    else
      std::cout << s << '\n' << std::flush;
  }



  void
  RunLog::end_progress()
  {
    if (terminal && !progress_text.empty())
      std::cout << '\n' << std::flush;
    progress_text.clear();
  }



  std::vector<std::string>
  RunLog::start_lines(const Start &s)
  {
    std::vector<std::string> lines = {
      "thrombosim: " + std::string(s.axisymmetric ? "axisymmetric" : "3d") + ", " +
      std::to_string(s.n_cells) + " cells, " + std::to_string(s.n_dofs) + " dofs, volume " +
      scientific(s.reference_volume) + " mm^3, " + std::to_string(s.n_ranks) + " rank(s) x " +
      std::to_string(s.n_threads) + " thread(s), linear solver " + s.linear_solver};
    if (!s.amg_unsuited.empty())
      lines.push_back("  Linear solver/Type = auto: direct above Amg above too: " + s.amg_unsuited);
    return lines;
  }



  std::string
  RunLog::step_line(const Step &s)
  {
    const double       eta = s.steps_left * s.elapsed / std::max(1u, s.steps_done);
    std::ostringstream o;
    o << "step " << std::setw(5) << s.step << "  t = " << scientific(s.time)
      << " s  dt = " << scientific(s.dt) << " s  Newton " << s.newton << "  elapsed " << std::fixed
      << std::setprecision(1) << s.elapsed << " s  ETA " << eta << " s (" << std::setprecision(0)
      << s.steps_left << " steps)";
    return o.str();
  }



  namespace
  {
    /** The done line's account of the integrator: "BDF2 at Time/Tolerance = ..., ". */
    std::string
    accuracy(const RunLog::Totals &t)
    {
      if (t.integrator.empty())
        return std::string();
      std::string s = t.integrator;
      if (t.tolerance > 0.)
        s += " at Time/Tolerance = " + scientific(t.tolerance) + " (" +
             std::to_string(t.redone_steps) + " steps redone)";
      s += ", estimated error " +
           (t.error_estimate >= 0. ? scientific(t.error_estimate) : std::string("unknown")) + ", ";
      return s;
    }
  } // namespace



  std::string
  RunLog::step_failed_line(const double t, const double dt, const std::string &why)
  {
    return "step failed at t = " + scientific(t) + " (dt = " + scientific(dt) + "): " + why +
           "; cutting the step";
  }



  std::string
  RunLog::three_cuts_line(const unsigned int max_newton_iterations)
  {
    return "  3 cuts in a row have not helped: a failure that does not go away with a "
           "smaller step comes from a load applied at once (ramp it with a load curve, or a "
           "stage), too few Newton iterations (Newton/Max iterations = " +
           std::to_string(max_newton_iterations) +
           ") or an inadmissible target (a prescribed state the material cannot take)";
  }



  std::string
  RunLog::checkpoint_line(const Checkpoint &c)
  {
    std::ostringstream o;
    o << "checkpoint after step " << c.step << " at t = " << c.time << " (" << c.why << "; "
      << std::fixed << std::setprecision(2) << c.seconds << " s, " << std::setprecision(1)
      << c.bytes / 1e6 << " MB)";
    return o.str();
  }



  std::string
  RunLog::done_line(const Totals &t)
  {
    return "done: " + std::to_string(t.steps) + " steps, " + std::to_string(t.newton_iterations) +
           " Newton iterations, " + std::to_string(t.failed_steps) + " failed steps, " +
           (t.linear_iterations > 0 ? std::to_string(t.linear_iterations) + " linear iterations, " :
                                      std::string()) +
           (t.amg_setups > 0 ? std::to_string(t.amg_setups) + " AMG set-ups, " : std::string()) +
           (t.factorisations > 0 ? std::to_string(t.factorisations) + " factorisations, " :
                                   std::string()) +
           (t.jacobians > 0 ? std::to_string(t.jacobians) + " Jacobian assemblies, " :
                              std::string()) +
           accuracy(t) + scientific(t.wall_seconds) + " s";
  }



  RunLog::Totals
  RunLog::totals(const RunSummary   &s,
                 const unsigned long linear_iterations,
                 const unsigned long amg_setups)
  {
    Totals t;
    t.steps             = s.steps;
    t.newton_iterations = s.newton_iterations;
    t.failed_steps      = s.failed_steps;
    t.linear_iterations = linear_iterations;
    t.amg_setups        = amg_setups;
    t.factorisations    = s.factorisations;
    t.jacobians         = s.jacobian_assemblies;
    t.wall_seconds      = s.wall_seconds;
    t.redone_steps      = s.redone_steps;
    t.error_estimate    = s.error_estimate;
    return t;
  }



  std::string
  RunLog::time_line(const Phases &p, const double wall)
  {
    const double rest = wall - p.assembly - p.solve - p.history - p.output;
    return "time: assembly " + share(p.assembly, wall) + ", linear solves " + share(p.solve, wall) +
           ", fibre history " + share(p.history, wall) + ", output " + share(p.output, wall) +
           ", the rest " + share(std::max(rest, 0.), wall);
  }



  RunLog::Phases
  RunLog::phase_totals(const dealii::TimerOutput &timer, RunSummary &summary)
  {
    const auto seconds    = timer.get_summary_data(dealii::TimerOutput::total_wall_time);
    const auto seconds_in = [&](const std::string &phase) {
      const auto it = seconds.find(phase);
      return it == seconds.end() ? 0. : it->second;
    };
    // The names of MixtureProblem's TimerOutput::Scope.
    summary.assembly_seconds = seconds_in("assembly");
    summary.solve_seconds    = seconds_in("solve");
    summary.history_seconds  = seconds_in("history");
    summary.output_seconds   = seconds_in("output");
    Phases p;
    p.assembly = summary.assembly_seconds;
    p.solve    = summary.solve_seconds;
    p.history  = summary.history_seconds;
    p.output   = summary.output_seconds;
    return p;
  }
} // namespace thrombosim
