#pragma once

/**
 * @file
 * Private to source/io/checkpoint*.cc: the first words of every rank file and the rule that
 * tells this program's checkpoint folders from anything else in RUN/checkpoints (the rank
 * files' format: io/checkpoint.h).
 */

#include <filesystem>
#include <string>

namespace thrombosim::checkpoint_internal
{
  /** The first line of every rank file starts with it. */
  inline const std::string magic = "thrombosim checkpoint";

  /**
   * Whether @p folder is one of this program's checkpoints, complete or interrupted
   * (checkpoint_folders.cc has the rule).
   */
  bool
  is_own_checkpoint(const std::filesystem::path &folder);
} // namespace thrombosim::checkpoint_internal
