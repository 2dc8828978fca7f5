/**
 * @file
 * The mixture problem as the time loop steps it (problems/mixture_problem.h, the SteppedSystem
 * hooks of base/time_loop.h): one backward-Euler step solved by Newton, what a converged step
 * records (tables, fibre history, VTU, the progress line), the return to the last converged
 * state after a failed one, and what stays when the run cannot go on. A stage's start is in
 * mixture_problem_setup.cc, the checkpoints after each attempt in mixture_problem_checkpoint.cc.
 */

#include <deal.II/base/timer.h>

#include <thrombosim/base/exceptions.h>
#include <thrombosim/base/interruption.h>
#include <thrombosim/base/text.h>
#include <thrombosim/io/history_footprint.h>
#include <thrombosim/problems/mixture_problem.h>

#include <string>

namespace thrombosim
{
  using namespace dealii;

  template <int dim>
  unsigned int
  MixtureProblem<dim>::advance(const unsigned int step, const double t_old, const double dt)
  {
    set_step(t_old, t_old + dt, dt);
    saved               = solution;
    newton_history      = NewtonHistory();
    newton_history.time = step_data.time;
    if (run_log.is_open())
      run_log.file() << "step " << step << ": t = " << step_data.time << " dt = " << dt << '\n';
    solution_ghosted = solution;
    bcs.compute_dirichlet_targets(step_data.time);
    const unsigned int its =
      newton.solve(*this, solution, newton_history, run_log.is_open() ? &run_log.file() : nullptr);
    fault_site("step");
    return its;
  }



  template <int dim>
  void
  MixtureProblem<dim>::accept(const TimeLoop &loop, const unsigned int iterations, const double dt)
  {
    set_time(loop.time());
    summary.newton_iterations += iterations;
    summary.newton.push_back(newton_history);
    // before the commit: the reactions need the old state
    {
      TimerOutput::Scope scope(phases, "output");
      reports->record(solution, solution_ghosted, step_data);
    }
    commit_history();
    integrator.accepted(dt);
    if (estimates_errors())
      {
        // Three solutions serve BDF2's estimate. A must-point where the loads may change
        // ends the trajectory; its own state is the one before the change.
        trajectory.insert(trajectory.begin(), solution);
        if (trajectory.size() > 3)
          trajectory.pop_back();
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
    line.time       = step_data.time;
    line.dt         = dt;
    line.newton     = iterations;
    line.elapsed    = clock.wall_time();
    line.steps_left = loop.remaining_steps();
    line.steps_done = step - first_step;
    run_log.progress(RunLog::step_line(line));
    if (step_error_estimate >= 0. && run_log.is_open())
      run_log.file() << "  local error estimate " << scientific(step_error_estimate) << '\n';
    if (!history_report.empty() && run_log.is_open())
      run_log.file() << "  " << history_report << '\n';
  }



  template <int dim>
  void
  MixtureProblem<dim>::reject(const TimeLoop     &loop,
                              const double        t_old,
                              const double        dt,
                              const PhysicsError &error)
  {
    ++summary.failed_steps;
    solution         = saved;
    solution_ghosted = solution;
    set_time(t_old);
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
    const TimeIntegrator::Estimator est = integrator.estimator(dt, trajectory.size());
    if (est.points == 0)
      return -1.;
    Vector difference(solution);
    for (unsigned int i = 0; i < est.points; ++i)
      difference.add(-est.c[i], trajectory[i]);
    std::vector<double> norms;
    field_norms(difference, true, norms);
    const std::vector<double> &scale = newton.scales().solution_scale;
    double                     error = 0.;
    for (unsigned int f = 0; f < norms.size(); ++f)
      if (scale[f] > 0.)
        error = std::max(error, est.factor * norms[f] / scale[f]);
    step_error_estimate = error;
    return error;
  }



  template <int dim>
  void
  MixtureProblem<dim>::redo(const TimeLoop &loop,
                            const double    t_old,
                            const double    dt,
                            const double    error)
  {
    ++summary.redone_steps;
    solution         = saved;
    solution_ghosted = solution;
    set_time(t_old);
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
  MixtureProblem<dim>::commit_history()
  {
    TimerOutput::Scope             scope(phases, "history");
    double                         n_points = 0.;
    const materials::HistoryMemory memory =
      assembler.commit_history(solution_ghosted, step_data.reaction_dt, step_data.T_a, n_points);
    if (!material.fibres())
      return;
    const HistoryFootprint footprint = history_footprint(memory, n_points, mpi);
    summary.max_generations          = footprint.max_generations;
    summary.history_bytes_per_point  = footprint.bytes_per_point;
    history_report                   = footprint.line();
  }



  template <int dim>
  void
  MixtureProblem<dim>::write_vtu(const unsigned int step)
  {
    TimerOutput::Scope scope(phases, "output");
    writer.write(step, solution_ghosted, step_data);
    vtu_step = step;
  }



  template class MixtureProblem<2>;
  template class MixtureProblem<3>;
} // namespace thrombosim
