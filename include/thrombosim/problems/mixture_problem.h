#pragma once

/**
 * @file
 * The finite-strain mixture problem of a run (MODEL.md sections 1, 2, 5): a fluid-saturated
 * porous solid with solutes, in Total Lagrangian form, with unknowns u (FE_Q(k_u)^dim),
 * p-tilde (FE_Q(k_p)) and each solute (FE_Q(k_c)), discretised in time by backward Euler and
 * solved by Newton's method with the exact consistent Jacobian. This class wires the parts:
 * the mesh (problems/meshes.h), the spaces (assembly/discretisation.h), the material
 * (physics/mixture_material.h), the boundary conditions and the assembler (assembly/), Newton
 * and the linear solver (solvers/), and the outputs (io/); it owns the state. The time loop
 * (base/time_loop.h) steps it through the SteppedSystem hooks; what the run says goes through
 * io/run_log.h (in the folder of io/run_folder.h), when it checkpoints is
 * io/checkpoint_policy.h's.
 *
 * Axisymmetric runs use dim = 2 with x = r, y = z: every point quantity is a 3x3 tensor whose
 * third index is the hoop direction, F_tt = 1 + u_r / R, and integrals carry 2 pi R.
 */

#include <deal.II/base/mpi.h>
#include <deal.II/base/timer.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_vector.h>

#include <thrombosim/assembly/boundary_conditions.h>
#include <thrombosim/assembly/discretisation.h>
#include <thrombosim/assembly/mixture_assembler.h>
#include <thrombosim/base/load_curve.h>
#include <thrombosim/base/time_integrator.h>
#include <thrombosim/base/time_loop.h>
#include <thrombosim/io/checkpoint.h>
#include <thrombosim/io/checkpoint_policy.h>
#include <thrombosim/io/parameters.h>
#include <thrombosim/io/reports.h>
#include <thrombosim/io/run_log.h>
#include <thrombosim/io/vtu_output.h>
#include <thrombosim/physics/mixture_material.h>
#include <thrombosim/solvers/linear_solver.h>
#include <thrombosim/solvers/newton.h>
#include <thrombosim/thrombosim.h>

#include <cstddef>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

namespace thrombosim
{
  template <int dim>
  class MixtureProblem final : public NonlinearSystem, private SteppedSystem
  {
  public:
    MixtureProblem(const Parameters &par, const bool quiet, const std::string &prm_text);
    /** Releases the direct solver before the matrix it factorised (MUMPS needs it then). */
    ~MixtureProblem()
    {
      linear_solver.release();
    }

    /** The mesh, the spaces, the initial state and the matrix pattern. */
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

    /**
     * After @p steps steps, the largest relative difference (per field block) between the
     * assembled Jacobian and central finite differences of the residual at a randomly
     * perturbed state (one rank); @p report, if given, gets a line per block.
     */
    double
    jacobian_error(const unsigned int steps,
                   const double       perturbation,
                   std::string       *report = nullptr);

    /** Mesh and dof counts after setup(). */
    const RunSummary &
    setup_summary() const
    {
      return summary;
    }

    // NonlinearSystem
    const std::vector<std::string> &
    field_names() const override
    {
      return names;
    }
    void
    set_constraints(const bool homogeneous) override;
    /**
     * Also assembles the Jacobian without @p with_matrix where the constraints have
     * inhomogeneities (a step's first iterate under Jacobian reuse): their share of the rhs
     * comes with the element matrices (AffineConstraints::distribute_local_to_global).
     */
    void
    assemble(const bool with_matrix, const Vector &state, Vector &rhs) override;
    void
    solve(Vector &rhs, Vector &update, const bool refactor) override;
    void
    field_norms(const Vector        &v,
                const bool           skip_constrained,
                std::vector<double> &norms) const override;
    void
    state_changed(const Vector &state) override;

  private:
    MPI_Comm                                          mpi;
    const Parameters                                  par;
    const std::string                                 prm_text;
    LoadCurveRegistry                                 curves;
    dealii::parallel::distributed::Triangulation<dim> tria;
    Discretisation<dim>                               disc;
    const physics::MixtureMaterial                    material;
    BoundaryConditions<dim>                           bcs;
    MixtureAssembler<dim>                             assembler;
    LinearSolver                                      linear_solver;
    NewtonSolver                                      newton;
    std::vector<std::string>                          names;
    std::vector<dealii::types::material_id>           mixture_ids; // material ids of mixture cells
    std::unique_ptr<Reports<dim>>                     reports;
    SolutionWriter<dim>                               writer;

    dealii::TrilinosWrappers::SparseMatrix jacobian;
    Vector                                 solution, solution_ghosted;

    std::unique_ptr<Checkpoints<dim>> checkpoints;
    std::string                       restart_directory;
    bool                              restart_if_any = false, force_restart = false;

    CheckpointPolicy checkpoint_policy{par.checkpoint};
    unsigned int     vtu_step   = 0; // the step of the last VTU output
    unsigned int     first_step = 0; // the first step of this process (a restart's later)
    Vector           saved;          // the state at the start of the step being solved
    TimeIntegrator   integrator{par.time.order};
    /**
     * The solutions at the ends of the last steps, newest first (the step's start first),
     * on one smooth trajectory (base/time_integrator.h), for the error estimate.
     */
    std::vector<Vector> trajectory;
    double              step_error_estimate = -1.; // of the step just solved
    NewtonHistory       newton_history;            // ... and its Newton iterations
    dealii::Timer       clock;                     // the time loop's wall time

    /** The step being solved: time, dt, the reaction part of the step, loads. */
    StepData    step_data;
    std::string history_report; // memory of the fibre history, after each commit
    RunLog      run_log;
    RunSummary  summary;
    /** The run's profile (RunSummary's *_seconds): wall time per phase, never printed. */
    dealii::TimerOutput phases{std::cout,
                               dealii::TimerOutput::never,
                               dealii::TimerOutput::wall_times};

    /** The time of the state (and the loads at it). */
    void
    set_time(const double t);
    /** The step t_old -> t_new of size dt (as the stepper gave it) as the assembly sees it. */
    void
    set_step(const double t_old, const double t_new, const double dt);
    void
    commit_history();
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

    // SteppedSystem (problems/mixture_problem_steps.cc; a stage's start in _setup.cc, the
    // checkpoints after each attempt, asked for or at a signal, in _checkpoint.cc)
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
