#pragma once

/**
 * @file
 * Newton's method with a backtracking line search over a small nonlinear-system interface
 * (as MFEM's NewtonSolver works over an Operator). Per iteration it logs the residual and
 * update norms of each field, normalised as in deal.II step-44, and converges on each field:
 * the residual relative to the largest first residual of the run, the update relative to the
 * largest norm the field has had in the run (a field that decays to zero, the pore pressure
 * after consolidation, must not demand ever more digits).
 */

#include <deal.II/lac/trilinos_vector.h>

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

    /** update = Jacobian^-1 rhs, the constraints distributed. */
    virtual void
    solve(Vector &rhs, Vector &update) = 0;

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
      unsigned int max_iterations     = 0;
      double       residual_tolerance = 0.;
      double       update_tolerance   = 0.;
      double       absolute_residual  = 0.;
      bool         line_search        = true;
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
    const Settings      s;
    const unsigned int  n_fields;
    std::vector<double> solution_scale; // largest field norms of the run
    std::vector<double> residual_run;   // largest first residuals of the run, per field
  };
} // namespace thrombosim
