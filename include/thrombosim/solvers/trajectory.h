#pragma once

/**
 * @file
 * The solutions at the ends of the last steps, newest first, on one smooth trajectory: what
 * Milne's device of base/time_integrator.h extrapolates to estimate a step's local error. The
 * caller clears it where the state jumps (a stage that sets solutes, a must-point where the
 * loads may change); a checkpoint stores each solution's owned entries.
 */

#include <deal.II/base/index_set.h>
#include <deal.II/base/mpi.h>
#include <deal.II/lac/trilinos_vector.h>

#include <thrombosim/base/time_integrator.h>

#include <functional>
#include <vector>

namespace thrombosim
{
  class Trajectory
  {
  public:
    using Vector = dealii::TrilinosWrappers::MPI::Vector;
    /** The norm of each field of a vector (NonlinearSystem::field_norms, constrained skipped). */
    using FieldNorms = std::function<void(const Vector &, std::vector<double> &)>;

    /** At most @p capacity solutions (BDF2's estimate needs three). */
    explicit Trajectory(const unsigned int capacity = 3);

    /** @p y, the end of an accepted step, as the newest; the oldest beyond the capacity goes. */
    void
    push(const Vector &y);
    void
    clear();
    unsigned int
    size() const;

    /**
     * The local error of the step that ended at @p y: est.factor times the largest over the
     * fields of |y - sum_i est.c[i] y_i| / scale[field] (fields of scale 0 skipped); -1 when
     * the estimator has no points.
     */
    double
    error(const Vector                    &y,
          const TimeIntegrator::Estimator &est,
          const FieldNorms                &norms,
          const std::vector<double>       &scale) const;

    /** Each solution's entries of @p owned, newest first (a checkpoint's). */
    std::vector<std::vector<double>>
    owned_entries(const dealii::IndexSet &owned) const;
    /** The solutions of owned_entries() again, ghost-free vectors on @p owned. */
    void
    restore(const std::vector<std::vector<double>> &entries,
            const dealii::IndexSet                 &owned,
            const MPI_Comm                          mpi);

  private:
    unsigned int        capacity;
    std::vector<Vector> solutions; // newest first
  };
} // namespace thrombosim
