#pragma once

/**
 * @file
 * The comparison of an assembled Jacobian with its central finite differences, block by
 * block of the fields (the Jacobian check of thrombosim.h's jacobian_error()).
 */

#include <deal.II/lac/full_matrix.h>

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
} // namespace thrombosim
