#pragma once

/**
 * @file
 * Output that cannot leave a rank behind: a write that fails on one rank (a full disk, a
 * folder removed mid-run) ends every rank with the same message, instead of one rank throwing
 * while the others wait in the next collective operation.
 */

#include <functional>
#include <mpi.h>

namespace thrombosim
{
  /**
   * Runs @p write on rank 0 (@p root_only) or on every rank, then tells every rank whether
   * it failed anywhere: if so, each throws InputError with the first failure's message.
   * Collective: every rank must call it.
   */
  void
  write_collectively(const MPI_Comm              &comm,
                     const bool                   root_only,
                     const std::function<void()> &write);
} // namespace thrombosim
