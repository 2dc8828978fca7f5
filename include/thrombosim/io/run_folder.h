#pragma once

/**
 * @file
 * A run's output folder (Output/Directory, doc/running.md): made with the parameters the run
 * used (parameters.prm) and its log (log.txt, continued by a restart); a new run removes the
 * checkpoints an earlier run left there, and says what else it found in checkpoints/.
 */

#include <deal.II/base/mpi.h>

#include <thrombosim/io/run_log.h>

#include <string>
#include <vector>

namespace thrombosim
{
  /**
   * Makes the folder @p directory on rank 0 with parameters.prm (@p prm_text) and opens
   * @p log in it (continued if @p restart); a new run first removes the earlier run's
   * checkpoints with @p remove_checkpoints (Checkpoints::remove_all_own: it returns the
   * entries it kept). Collective: every rank throws the same InputError if rank 0 could not.
   */
  void
  open_run_folder(const MPI_Comm     mpi,
                  const std::string &directory,
                  const std::string &prm_text,
                  const bool         restart,
                  RunLog            &log,
                  std::vector<std::string> (*remove_checkpoints)(const std::string &));
} // namespace thrombosim
