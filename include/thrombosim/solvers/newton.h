#pragma once

/**
 * @file
 * Newton's method with a backtracking line search over a small nonlinear-system interface
 * (as MFEM's NewtonSolver works over an Operator). Per iteration it logs the residual and
 * update norms of each field, normalised as in deal.II step-44, and converges on each field:
 * the residual relative to the largest first residual of the run, the update relative to the
 * largest norm the field has had in the run (a field that decays to zero, the pore pressure
 * after consolidation, must not demand ever more digits). With Jacobian reuse
 * (solvers/jacobian_reuse.h) it assembles only the residual and solves with a kept
 * factorisation while the updates contract, and assembles and factorises the iterate's
 * Jacobian when they do not: the tests of convergence are the same.
 */

#include <deal.II/lac/trilinos_vector.h>

#include <thrombosim/solvers/jacobian_reuse.h>
#include <thrombosim/thrombosim.h>

#include <ostream>
#include <string>
#include <vector>

namespace thrombosim
{
  /** What Newton needs of a discretised problem. */
  class NonlinearSystem
  {
  public:
    using Vector = dealii::TrilinosWrappers::MPI::Vector;

    virtual ~NonlinearSystem() = default;

    /** One name per field (u, p, each solute): the norms are kept per field. */
    virtual const std::vector<std::string> &
    field_names() const = 0;

    /** The constraints of the next solve: onto the Dirichlet targets, or homogeneous. */
    virtual void
    set_constraints(const bool homogeneous) = 0;

    /** rhs = -R(state) with the constraints (and the Jacobian if @p with_matrix). */
    virtual void
    assemble(const bool with_matrix, const Vector &state, Vector &rhs) = 0;

    /**
     * update = J^-1 rhs, the constraints distributed. J: the Jacobian of the last assembly
     * with the matrix, factorised for this solve if @p refactor; else the factorisation (or
     * preconditioner) of an earlier solve is used again, if there is one.
     */
    virtual void
    solve(Vector &rhs, Vector &update, const bool refactor) = 0;

    /** The 2-norm of each field of @p v (without the constrained dofs if asked). */
    virtual void
    field_norms(const Vector &v, const bool skip_constrained, std::vector<double> &norms) const = 0;

    /** The state is now @p state (the system may keep ghosted copies). */
    virtual void
    state_changed(const Vector &state) = 0;
  };

  class NewtonSolver
  {
  public:
    struct Settings
    {
      unsigned int  max_iterations     = 0;
      double        residual_tolerance = 0.;
      double        update_tolerance   = 0.;
      double        absolute_residual  = 0.;
      bool          line_search        = true;
      JacobianReuse jacobian_reuse;
    };

    NewtonSolver(const Settings &settings, const unsigned int n_fields);

    /**
     * Solves R(solution) = 0 from @p solution; returns the iterations. Throws PhysicsError
     * if it does not converge (the state is then the last iterate).
     */
    unsigned int
    solve(NonlinearSystem         &system,
          NonlinearSystem::Vector &solution,
          NewtonHistory           &history,
          std::ostream            *log);

    /** The run's scales the tolerances refer to (a checkpoint stores them). */
    struct Scales
    {
      std::vector<double> solution_scale, residual_run;
    };

    Scales
    scales() const
    {
      return {solution_scale, residual_run};
    }

    void
    restore(const Scales &scales)
    {
      solution_scale = scales.solution_scale;
      residual_run   = scales.residual_run;
    }

  private:
    /** The norms of one solve, per field. */
    struct Norms
    {
      explicit Norms(const unsigned int n_fields);
      /** The first residuals of the solve (the larger of iterations 0 and 1). */
      std::vector<double> ref;
      std::vector<double> residual, solution;
      /** The last update taken (times the line search's step); infinite before one. */
      std::vector<double> update;
    };

    /** The residual's norms into @p n (the first ones also into the references). */
    void
    measure_residual(const NonlinearSystem         &system,
                     const NonlinearSystem::Vector &rhs,
                     const unsigned int             it,
                     Norms                         &n);

    /** Every field converged (residual and update); the run's solution scales updated. */
    bool
    converged(const Norms &n);

    /** The iteration's relative norms into @p history and @p log; the worst field. */
    unsigned int
    record(const std::vector<std::string> &names,
           const Norms                    &n,
           const unsigned int              it,
           NewtonHistory                  &history,
           std::ostream                   *log) const;

    /**
     * The update from @p rhs, with the kept factorisation unless @p fresh; one that does not
     * contract is replaced by the iterate's own (@p fresh then set). Its norms into @p n.
     */
    void
    find_update(NonlinearSystem               &system,
                const NonlinearSystem::Vector &solution,
                NonlinearSystem::Vector       &rhs,
                NonlinearSystem::Vector       &update,
                bool                          &fresh,
                Norms                         &n,
                std::ostream                  *log);

    /** The largest contraction |du_f| / |du_f, last| of the fields not yet converged. */
    double
    contraction(const std::vector<double> &update, const Norms &n) const;

    /**
     * solution += alpha update, alpha halved from 1 until the merit falls (if @p search);
     * returns alpha. @p rhs_current: whether @p rhs is then -R(solution) (the residual of the
     * step accepted, with the homogeneous constraints).
     */
    double
    line_search(NonlinearSystem               &system,
                NonlinearSystem::Vector       &solution,
                const NonlinearSystem::Vector &update,
                NonlinearSystem::Vector       &rhs,
                const Norms                   &n,
                const bool                     search,
                bool                          &rhs_current,
                std::ostream                  *log) const;

    const Settings      s;
    const unsigned int  n_fields;
    std::vector<double> solution_scale; // largest field norms of the run
    std::vector<double> residual_run;   // largest first residuals of the run, per field
    /** Jacobian reuse: the last solve converged on a factorisation the next one may keep. */
    bool kept_jacobian = false;
  };
} // namespace thrombosim
