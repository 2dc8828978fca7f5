#pragma once

/**
 * @file
 * The discretised mixture of a run (MODEL.md sections 1, 2, 5) as Newton sees it: a
 * fluid-saturated porous solid with solutes, in Total Lagrangian form, with unknowns u
 * (FE_Q(k_u)^dim), p-tilde (FE_Q(k_p)) and each solute (FE_Q(k_c)), one time step of the
 * integrator (base/time_integrator.h) with the exact consistent Jacobian. It wires the mesh
 * (problems/meshes.h), the spaces (assembly/discretisation.h), the material
 * (physics/mixture_material.h), the boundary conditions and the assembler (assembly/), and
 * Newton with the linear solver (solvers/); it owns the state and the step's data. The run
 * around it, the time loop and the outputs, is problems/mixture_problem.h's.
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
#include <thrombosim/io/parameters.h>
#include <thrombosim/io/run_log.h>
#include <thrombosim/physics/mixture_material.h>
#include <thrombosim/solvers/linear_solver.h>
#include <thrombosim/solvers/newton.h>
#include <thrombosim/thrombosim.h>

#include <string>
#include <vector>

namespace thrombosim
{
  template <int dim>
  class MixtureSystem final : public NonlinearSystem
  {
  public:
    /**
     * The parts of @p par. @p log gets the linear solver's notes and iterations, @p summary
     * the mesh's counts, the Jacobian assemblies and the fibre history's footprint, @p phases
     * the times of the assembly, the solves and the history commits.
     */
    MixtureSystem(const Parameters    &par,
                  RunLog              &log,
                  RunSummary          &summary,
                  dealii::TimerOutput &phases);
    /** Releases the direct solver before the matrix it factorised (MUMPS needs it then). */
    ~MixtureSystem()
    {
      linear_solver.release();
    }

    /** The mesh and its checks, the spaces, the initial state, the matrix pattern, history. */
    void
    setup();

    /** The time of the state (and the loads at it). */
    void
    set_time(const double t);
    /** The state at @p t before any step: the loads at t, a step of @p dt without reactions. */
    void
    start_at(const double t, const double dt);
    /**
     * The step @p t_old -> @p t_new as the assembly sees it, with the weights @p w of the
     * integrator (its dt_eff in place of the step) and the part of it with reactions on.
     */
    void
    set_step(const double t_old, const double t_new, const TimeIntegrator::Weights &w);
    /**
     * Newton from the current state at the step set by set_step() (its Dirichlet values at
     * its end); the iterations into @p history, lines into @p log if given.
     */
    unsigned int
    solve_step(NewtonHistory &history, std::ostream *log);
    /** The converged step into the points' history (storage terms, fibres). */
    void
    commit_history();
    /**
     * Each solute of @p names from 0 to its initial (or region) concentration in the mixture
     * cells at constant fluid pressure (a stage's start), and the storage terms of that state.
     */
    void
    set_solutes(const std::vector<std::string> &names);

    /** After @p steps steps, the Jacobian against finite differences (thrombosim.h). */
    double
    jacobian_error(const unsigned int steps, const double perturbation, std::string *report);

    /** The state (owned entries; after a change, update_ghosted()). */
    Vector &
    solution()
    {
      return solution_owned;
    }
    /** The state with the ghost entries the assembly and the outputs read. */
    const Vector &
    ghosted() const
    {
      return solution_ghosted;
    }
    void
    update_ghosted()
    {
      solution_ghosted = solution_owned;
    }
    /** @p v as the state. */
    void
    set_state(const Vector &v)
    {
      solution_owned   = v;
      solution_ghosted = solution_owned;
    }

    const StepData &
    step() const
    {
      return step_data;
    }
    /** The fibre history's line after the last commit ("" without fibres). */
    const std::string &
    history_line() const
    {
      return history_report;
    }
    const LoadCurveRegistry &
    load_curves() const
    {
      return curves;
    }
    const Discretisation<dim> &
    discretisation() const
    {
      return disc;
    }
    const MixtureAssembler<dim> &
    mixture_assembler() const
    {
      return assembler;
    }
    MixtureAssembler<dim> &
    mixture_assembler()
    {
      return assembler;
    }
    const physics::MixtureMaterial &
    mixture_material() const
    {
      return material;
    }
    /** Material ids of the mixture's cells. */
    const std::vector<dealii::types::material_id> &
    mixture_material_ids() const
    {
      return mixture_ids;
    }
    NewtonSolver &
    newton_solver()
    {
      return newton;
    }
    const LinearSolver &
    linear() const
    {
      return linear_solver;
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
    const Parameters                                 &par;
    RunLog                                           &run_log;
    RunSummary                                       &summary;
    dealii::TimerOutput                              &phases;
    LoadCurveRegistry                                 curves;
    dealii::parallel::distributed::Triangulation<dim> tria;
    Discretisation<dim>                               disc;
    const physics::MixtureMaterial                    material;
    BoundaryConditions<dim>                           bcs;
    MixtureAssembler<dim>                             assembler;
    LinearSolver                                      linear_solver;
    NewtonSolver                                      newton;
    std::vector<std::string>                          names;
    std::vector<dealii::types::material_id>           mixture_ids;

    dealii::TrilinosWrappers::SparseMatrix jacobian;
    Vector                                 solution_owned, solution_ghosted;
    /** The step being solved: time, dt, the reaction part of the step, loads. */
    StepData    step_data;
    std::string history_report; // memory of the fibre history, after each commit
  };
} // namespace thrombosim
