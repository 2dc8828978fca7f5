#pragma once

/**
 * @file
 * The finite-strain mixture problem of a run (MODEL.md sections 1, 2, 5): a fluid-saturated
 * porous solid with solutes, in Total Lagrangian form, with unknowns u (FE_Q(k_u)^dim),
 * p-tilde (FE_Q(k_p)) and each solute (FE_Q(k_c)), discretised in time by backward Euler and
 * solved by Newton's method with the exact consistent Jacobian. This class wires the parts:
 * the mesh (problems/meshes.h), the spaces (assembly/discretisation.h), the material
 * (physics/mixture_material.h), the boundary conditions and the assembler (assembly/), Newton
 * and the linear solver (solvers/), and the outputs (io/); it owns the state and the time loop.
 *
 * Axisymmetric runs use dim = 2 with x = r, y = z: every point quantity is a 3x3 tensor whose
 * third index is the hoop direction, F_tt = 1 + u_r / R, and integrals carry 2 pi R.
 */

#include <deal.II/base/conditional_ostream.h>
#include <deal.II/base/timer.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_vector.h>

#include <thrombosim/assembly/boundary_conditions.h>
#include <thrombosim/assembly/discretisation.h>
#include <thrombosim/assembly/mixture_assembler.h>
#include <thrombosim/base/load_curve.h>
#include <thrombosim/base/time_stepper.h>
#include <thrombosim/io/checkpoint.h>
#include <thrombosim/io/parameters.h>
#include <thrombosim/io/reports.h>
#include <thrombosim/io/vtu_output.h>
#include <thrombosim/physics/mixture_material.h>
#include <thrombosim/solvers/linear_solver.h>
#include <thrombosim/solvers/newton.h>
#include <thrombosim/thrombosim.h>

#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

namespace thrombosim
{
  template <int dim>
  class MixtureProblem final : public NonlinearSystem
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
    void
    assemble(const bool with_matrix, const Vector &state, Vector &rhs) override;
    void
    solve(Vector &rhs, Vector &update) override;
    void
    field_norms(const Vector        &v,
                const bool           skip_constrained,
                std::vector<double> &norms) const override;
    void
    state_changed(const Vector &state) override;

  private:
    MPI_Comm                                          mpi;
    const Parameters                                  par;
    const bool                                        quiet;
    const std::string                                 prm_text;
    dealii::ConditionalOStream                        pcout;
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

    /** Where the time loop is: what a checkpoint saves besides the state and the tables. */
    struct LoopPosition
    {
      unsigned int step            = 0; // converged steps
      unsigned int cuts            = 0; // failed attempts in a row
      unsigned int vtu_step        = 0; // the step of the last VTU output
      std::size_t  next_stage      = 0;
      double       stage_start     = 0.;
      double       last_checkpoint = 0.; // wall time
    } position;

    /** The step being solved: time, dt, the reaction part of the step, loads. */
    StepData      step_data;
    std::string   history_report; // memory of the fibre history, after each commit
    std::ofstream log;
    RunSummary    summary;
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
    check_boundary_ids() const;
    void
    set_initial_state();
    /** Solute @p k is set by a stage (0 before it). */
    bool
    set_by_stage(const unsigned int k) const;
    double
    initial_concentration(const unsigned int k) const;
    /** The actions of a stage at its start (solutes it sets). */
    void
    start_stage(const Parameters::Stage &stage);
    void
    commit_history();
    /** The VTU of the current state (step position.step). */
    void
    write_vtu();
    /** Makes the output folder and opens the log (a restart continues it); collective. */
    void
    open_output_directory(const bool restart);
    /** A checkpoint of the converged state (problems/mixture_problem_checkpoint.cc). */
    void
    write_checkpoint(const TimeStepper &stepper, const std::string &why, const double wall_time);
    /** Restores the newest valid checkpoint of restart_directory; false if there is none. */
    bool
    resume(TimeStepper &stepper);
    /**
     * After each attempted step: the checkpoints the Checkpoint section asks for, and at a
     * signal (on any rank) a checkpoint, the VTU and Interrupted.
     */
    void
    checkpoint_after_step(const TimeStepper &stepper, const bool converged, const double wall_time);
    /** A line of the log; also on the console (over the progress display on a terminal). */
    void
    log_line(const std::string &s);
    /** A step's line: the progress display on a terminal, a console line otherwise. */
    void
    log_progress(const std::string &s);
    void
    end_progress();
    /** Refuses (InputError) a run that needs more than Time/Maximum steps. */
    void
    check_step_count(const TimeStepper::Settings &ts) const;
    /** The estimated number of steps left (the ETA is that times the wall time per step). */
    double
    remaining_steps(const TimeStepper::Settings &ts, const double dt_next) const;
    /** Progress on a terminal (rank 0, not quiet, Output/Progress). */
    bool        tty = false;
    std::string progress_text;
  };
} // namespace thrombosim
