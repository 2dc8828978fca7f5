/**
 * @file
 * The mixture problem as the time loop steps it (problems/mixture_problem.h, the SteppedSystem
 * hooks of base/time_loop.h): one step of the integrator solved by Newton, what a converged
 * step records (tables, fibre history, VTU, the progress line, the error estimate's
 * trajectory), the return to the last converged state after a failed or a redone step, and
 * what stays when the run cannot go on. A stage's start is in mixture_problem.cc, the
 * checkpoints after each attempt in mixture_problem_checkpoint.cc.
 */

#include <deal.II/base/timer.h>

#include <thrombosim/base/exceptions.h>
#include <thrombosim/base/interruption.h>
#include <thrombosim/base/text.h>
#include <thrombosim/problems/mixture_problem.h>

#include <string>

namespace thrombosim
{
  using namespace dealii;

  template <int dim>
  unsigned int
  MixtureProblem<dim>::advance(const unsigned int step, const double t_old, const double dt)
  {
    system.set_step(t_old, t_old + dt, integrator.weights(dt));
    saved               = system.solution();
    newton_history      = NewtonHistory();
    newton_history.time = system.step().time;
    if (run_log.is_open())
      run_log.file() << "step " << step << ": t = " << system.step().time << " dt = " << dt << '\n';
    const unsigned int its =
      system.solve_step(newton_history, run_log.is_open() ? &run_log.file() : nullptr);
    fault_site("step");
    return its;
  }



  template <int dim>
  void
  MixtureProblem<dim>::accept(const TimeLoop &loop, const unsigned int iterations, const double dt)
  {
    system.set_time(loop.time());
    summary.newton_iterations += iterations;
    summary.newton.push_back(newton_history);
    // before the commit: the reactions need the old state
    {
      TimerOutput::Scope scope(phases, "output");
      reports->record(system.solution(), system.ghosted(), system.step());
    }
    system.commit_history();
    integrator.accepted(dt);
    if (estimates_errors())
      {
        // A must-point where the loads may change ends the trajectory; its own state is the
        // one before the change.
        trajectory.push(system.solution());
        if (loop.stepper().at_must_point() && par.time.reset_at_must_points)
          trajectory.clear();
        if (step_error_estimate >= 0.)
          summary.error_estimate = std::max(summary.error_estimate, 0.) + step_error_estimate;
      }
    const unsigned int step = loop.step();
    if (step % par.output.vtu_every == 0 || loop.stepper().at_must_point() ||
        loop.stepper().finished())
      write_vtu(step);
    RunLog::Step line;
    line.step       = step;
    line.time       = system.step().time;
    line.dt         = dt;
    line.newton     = iterations;
    line.elapsed    = clock.wall_time();
    line.steps_left = loop.remaining_steps();
    line.steps_done = step - first_step;
    run_log.progress(RunLog::step_line(line));
    if (step_error_estimate >= 0. && run_log.is_open())
      run_log.file() << "  local error estimate " << scientific(step_error_estimate) << '\n';
    if (!system.history_line().empty() && run_log.is_open())
      run_log.file() << "  " << system.history_line() << '\n';
  }



  template <int dim>
  void
  MixtureProblem<dim>::reject(const TimeLoop     &loop,
                              const double        t_old,
                              const double        dt,
                              const PhysicsError &error)
  {
    ++summary.failed_steps;
    system.set_state(saved);
    system.set_time(t_old);
    log_line(RunLog::step_failed_line(t_old + dt, dt, error.what()));
    if (loop.cuts() == 3)
      log_line(RunLog::three_cuts_line(par.newton.max_iterations));
  }



  template <int dim>
  double
  MixtureProblem<dim>::step_error(const double dt)
  {
    step_error_estimate = -1.;
    if (!estimates_errors())
      return -1.;
    // Milne's device (base/time_integrator.h): the solution against the extrapolation of the
    // last ones, per field relative to the field's largest norm in the run (Newton's scales).
    const auto norms = [&](const Vector &v, std::vector<double> &n) {
      system.field_norms(v, true, n);
    };
    step_error_estimate = trajectory.error(system.solution(),
                                           integrator.estimator(dt, trajectory.size()),
                                           norms,
                                           system.newton_solver().scales().solution_scale);
    return step_error_estimate;
  }



  template <int dim>
  void
  MixtureProblem<dim>::redo(const TimeLoop &loop,
                            const double    t_old,
                            const double    dt,
                            const double    error)
  {
    ++summary.redone_steps;
    system.set_state(saved);
    system.set_time(t_old);
    if (run_log.is_open())
      run_log.file() << "  redone: error estimate " << scientific(error)
                     << " above Time/Tolerance = " << scientific(par.time.tolerance)
                     << " (dt = " << scientific(dt)
                     << "); dt = " << scientific(loop.stepper().next_step()) << '\n';
  }



  template <int dim>
  std::string
  MixtureProblem<dim>::give_up(const TimeLoop &loop)
  {
    // The last converged state stays: its checkpoint, and its VTU if not written.
    write_checkpoint(loop, "the run cannot go on", clock.wall_time());
    if (vtu_step != loop.step() && par.output.vtu)
      write_vtu(loop.step());
    return "the outputs and the checkpoint hold the last converged state";
  }



  template <int dim>
  void
  MixtureProblem<dim>::write_vtu(const unsigned int step)
  {
    TimerOutput::Scope scope(phases, "output");
    writer.write(step, system.ghosted(), system.step());
    vtu_step = step;
  }



  template class MixtureProblem<2>;
  template class MixtureProblem<3>;
} // namespace thrombosim
