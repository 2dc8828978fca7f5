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

namespace thrombosim
{
  /**
   * The linear solver of a run; auto is told (amg_unsuited) when the solid regions are too
   * nearly incompressible for the field-split AMG.
   */
  LinearSolver::Settings
  linear_solver_settings(const Parameters &par);

  /** Newton's iteration limits, tolerances, line search and Jacobian reuse. */
  NewtonSolver::Settings
  newton_settings(const Parameters &par);
} // namespace thrombosim
