#pragma once

/** @file Files that are written completely before they appear under their final name. */

#include <string>

namespace thrombosim
{
  /** Writes @p content to "path.tmp", then renames it to @p path. */
  void
  write_atomically(const std::string &path, const std::string &content);

  /** Creates @p dir and its parents; InputError if that is impossible. */
  void
  make_directory(const std::string &dir);
} // namespace thrombosim
