#pragma once

/**
 * @file
 * The comparison of an assembled Jacobian with its central finite differences, block by
 * block of the fields (the Jacobian check of thrombosim.h's jacobian_error()): the state
 * perturbed, the differences of a residual, and the block-wise comparison.
 */

#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_vector.h>

#include <functional>
#include <string>
#include <vector>

namespace thrombosim
{
  /**
   * The largest relative difference between @p K and @p K_fd over the field-pair blocks
   * (@p field_of: the field of each row and column; @p names: each field's name). Each block's
   * largest difference is divided by the larger of its largest analytic and finite-difference
   * entries, but at least 1e-3 of its row field's largest entry; @p report, if given, gets a
   * line per block.
   */
  double
  jacobian_block_error(const dealii::FullMatrix<double> &K,
                       const dealii::FullMatrix<double> &K_fd,
                       const std::vector<unsigned char> &field_of,
                       const std::vector<std::string>   &names,
                       std::string                      *report = nullptr);

  namespace jacobian_check
  {
    using Vector = dealii::TrilinosWrappers::MPI::Vector;
    /** @p rhs(x, r) puts the right-hand side -R(x) of the residual R at @p x into @p r. */
    using Rhs = std::function<void(const Vector &x, Vector &r)>;

    /**
     * Moves each entry x_i of @p x by @p perturbation d max(1e-3, |x_i|), d uniform in
     * [-1, 1] and drawn in the order of the entries from a fixed seed (a Jacobian must be
     * right away from equilibrium too; the same draw every time).
     */
    void
    perturb(Vector &x, const double perturbation);

    /**
     * The central finite differences of R at @p x (one rank): column j is
     * -(rhs(x + h e_j) - rhs(x - h e_j)) / 2h, h = 1e-6 max(1e-3, |x_j|).
     */
    dealii::FullMatrix<double>
    finite_differences(const Vector &x, const Rhs &rhs);

    /** @p K as a dense matrix (one rank). */
    dealii::FullMatrix<double>
    dense(const dealii::TrilinosWrappers::SparseMatrix &K);

    /**
     * jacobian_block_error() of the Jacobian @p K assembled at @p x against the finite
     * differences of @p rhs there; one rank only (throws otherwise).
     */
    double
    error(const dealii::TrilinosWrappers::SparseMatrix &K,
          const Vector                                 &x,
          const Rhs                                    &rhs,
          const std::vector<unsigned char>             &field_of,
          const std::vector<std::string>               &names,
          std::string                                  *report = nullptr);
  } // namespace jacobian_check
} // namespace thrombosim
