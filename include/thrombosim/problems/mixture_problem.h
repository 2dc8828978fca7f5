/**
 * @file
 * The run of a mixture problem: the discretised mixture (problems/mixture_system.h) stepped
 * by the time loop (base/time_loop.h) through the SteppedSystem hooks, with the integrator's
 * error estimate (solvers/trajectory.h), the outputs as the steps converge (io/reports.h,
 * io/vtu_output.h), what the run says (io/run_log.h, in the folder of io/run_folder.h) and
 * its checkpoints (io/checkpoint.h, when io/checkpoint_policy.h says).
 */

#include <deal.II/base/mpi.h>
#include <deal.II/base/timer.h>
#include <deal.II/lac/trilinos_vector.h>

#include <thrombosim/base/time_integrator.h>
#include <thrombosim/base/time_loop.h>
#include <thrombosim/io/checkpoint.h>
#include <thrombosim/io/checkpoint_policy.h>
#include <thrombosim/io/parameters.h>
#include <thrombosim/io/reports.h>
#include <thrombosim/io/run_log.h>
#include <thrombosim/io/vtu_output.h>
#include <thrombosim/problems/mixture_system.h>
#include <thrombosim/solvers/trajectory.h>
#include <thrombosim/thrombosim.h>

#include <cstddef>
#include <iostream>
#include <memory>
#include <string>

namespace thrombosim
{
  template <int dim>
  class MixtureProblem final : private SteppedSystem
  {
  public:
    MixtureProblem(const Parameters &par, const bool quiet, const std::string &prm_text);
    /** The mixture's set-up (MixtureSystem::setup), its reports and checkpoints. */
    void
    setup();

    /**
     * run() continues from the newest valid checkpoint of @p directory (a run's output
     * folder); with @p if_any it starts from the beginning when there is none; @p force
     * accepts a checkpoint of other parameters or another program version.
     */
    void
    set_restart(const std::string &directory, const bool if_any, const bool force);

    /**
     * The time loop; writes the outputs as it goes, and checkpoints (Checkpoint section, at
     * a signal, when the run cannot go on). Throws Interrupted after a signal's checkpoint.
     */
    RunSummary
    run();

    /** Mesh and dof counts after setup(). */
    const RunSummary &
    setup_summary() const
    {
      return summary;
    }

  private:
    using Vector = dealii::TrilinosWrappers::MPI::Vector;

    MPI_Comm          mpi;
    const Parameters  par;
    const std::string prm_text;
    RunLog            run_log;
    RunSummary        summary;
    /** The run's profile (RunSummary's *_seconds): wall time per phase, never printed. */
    dealii::TimerOutput           phases{std::cout,
                               dealii::TimerOutput::never,
                               dealii::TimerOutput::wall_times};
    MixtureSystem<dim>            system;
    std::unique_ptr<Reports<dim>> reports;
    SolutionWriter<dim>           writer;

    std::unique_ptr<Checkpoints<dim>> checkpoints;
    std::string                       restart_directory;
    bool                              restart_if_any = false, force_restart = false;

    CheckpointPolicy checkpoint_policy{par.checkpoint};
    unsigned int     vtu_step   = 0; // the step of the last VTU output
    unsigned int     first_step = 0; // the first step of this process (a restart's later)
    Vector           saved;          // the state at the start of the step being solved
    TimeIntegrator   integrator{par.time.order};
    /** The solutions at the ends of the last steps on one smooth trajectory. */
    Trajectory    trajectory;
    double        step_error_estimate = -1.; // of the step just solved
    NewtonHistory newton_history;            // ... and its Newton iterations
    dealii::Timer clock;                     // the time loop's wall time

    /** The VTU of the current state, as step @p step. */
    void
    write_vtu(const unsigned int step);
    /** The run's first line: mesh, dofs, ranks, threads, the linear solver. */
    void
    log_start();
    /** The "done:" and "time:" lines; the counts and times into the summary. */
    void
    log_end(const TimeLoop &loop);
    /** A checkpoint of the converged state (problems/mixture_problem_checkpoint.cc). */
    void
    write_checkpoint(const TimeLoop &loop, const std::string &why, const double wall_time);
    /** Restores the newest valid checkpoint of restart_directory; false if there is none. */
    bool
    resume(TimeLoop &loop);
    /** A line of the log; also on the console. */
    void
    log_line(const std::string &s)
    {
      run_log.line(s);
    }

    // SteppedSystem (problems/mixture_problem_steps.cc; a stage's start in mixture_problem.cc,
    // the checkpoints after each attempt, asked for or at a signal, in _checkpoint.cc)
    /** The actions of stage @p k at its start (solutes it sets). */
    void
    enter_stage(const std::size_t k) override;
    unsigned int
    advance(const unsigned int step, const double t_old, const double dt) override;
    void
    accept(const TimeLoop &loop, const unsigned int iterations, const double dt) override;
    void
    reject(const TimeLoop     &loop,
           const double        t_old,
           const double        dt,
           const PhysicsError &error) override;
    std::string
    give_up(const TimeLoop &loop) override;
    void
    after_attempt(const TimeLoop &loop, const bool converged) override;
    double
    step_error(const double dt) override;
    void
    redo(const TimeLoop &loop, const double t_old, const double dt, const double error) override;
    /** Estimates the steps' errors (BDF2, or a tolerance): keeps the trajectory. */
    bool
    estimates_errors() const
    {
      return integrator.order() > 1 || par.time.tolerance > 0.;
    }
  };
} // namespace thrombosim
