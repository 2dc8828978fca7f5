#pragma once

/**
 * @file
 * The adapters from the Linear solver and Newton sections to the solvers' settings
 * (solvers/linear_solver.h, solvers/newton.h), as io/material_parameters.h's are for the
 * material.
 */

#include <thrombosim/io/parameters.h>
#include <thrombosim/solvers/linear_solver.h>
#include <thrombosim/solvers/newton.h>

#include <string>

namespace thrombosim
{
  /**
   * The linear solver of a run; auto is told (amg_unsuited) when the solid regions are too
   * nearly incompressible for the field-split AMG.
   */
  LinearSolver::Settings
  linear_solver_settings(const Parameters &par);

  /** The linear solver a run uses, as its first line names it (io/run_log.h, RunLog::Start). */
  struct LinearSolverChoice
  {
    std::string name; // LinearSolver::name of what Linear solver/Type resolves to
    /** amg_unsuited of linear_solver_settings() where it alone kept auto from amg; "" if not. */
    std::string amg_unsuited;
  };

  /** The choice of linear_solver_settings(@p par) for @p n_dofs unknowns on @p n_ranks ranks. */
  LinearSolverChoice
  linear_solver_choice(const Parameters   &par,
                       const unsigned long n_dofs,
                       const unsigned int  n_ranks);

  /** Newton's iteration limits, tolerances, line search and Jacobian reuse. */
  NewtonSolver::Settings
  newton_settings(const Parameters &par);
} // namespace thrombosim
