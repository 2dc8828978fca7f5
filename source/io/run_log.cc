/**
 * @file
 * What a run says as it goes (io/run_log.h).
 */

#include <thrombosim/base/text.h>
#include <thrombosim/io/run_log.h>

#include <algorithm>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>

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
           scientific(t.wall_seconds) + " s";
  }



  std::string
  RunLog::time_line(const Phases &p, const double wall)
  {
    const double rest = wall - p.assembly - p.solve - p.history - p.output;
    return "time: assembly " + share(p.assembly, wall) + ", linear solves " + share(p.solve, wall) +
           ", fibre history " + share(p.history, wall) + ", output " + share(p.output, wall) +
           ", the rest " + share(std::max(rest, 0.), wall);
  }
} // namespace thrombosim
