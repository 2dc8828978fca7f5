#pragma once

/**
 * @file
 * When Newton keeps its Jacobian (and the linear solver its factorisation) instead of
 * assembling and factorising it every iteration: modified Newton, x_{k+1} = x_k - J(x_j)^-1
 * R(x_k) with x_j an earlier iterate, refactorised at x_k when the kept Jacobian no longer
 * contracts. The contraction of iteration k is that of the simplified Newton corrections,
 * theta_k = |dx_k| / |dx_{k-1}| per field (Deuflhard, Newton Methods for Nonlinear Problems,
 * 2004, section 2.1.4: the kept J converges linearly with rate theta). This header is light
 * (no deal.II): the parameters (io/parameters.h) hold the struct as it is.
 */

namespace thrombosim
{
  class ParameterVisitor;

  struct JacobianReuse
  {
    enum class Scope
    {
      /** The exact Jacobian, assembled and factorised every iteration. */
      never,
      /** Each step starts on a fresh Jacobian and keeps it while it contracts. */
      within_step,
      /** A step starts on the last step's Jacobian if that step converged on it. */
      across_steps
    } scope = Scope::never;

    /**
     * The largest contraction theta_k of the updates (per field, the fields not yet
     * converged) a kept Jacobian may show; above it, the iterate's Jacobian is assembled and
     * factorised and its update taken instead.
     */
    double max_contraction = 0.25;

    /** Declares (or reads) the parameters, in the enclosing Newton section. */
    void
    parameters(ParameterVisitor &v);
  };
} // namespace thrombosim
