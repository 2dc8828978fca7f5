#pragma once

/**
 * @file Output files: written completely before they appear under their final name, or grown
 * by whole lines.
 */

#include <string>

namespace thrombosim
{
  /** Writes @p content to "path.tmp", then renames it to @p path. */
  void
  write_atomically(const std::string &path, const std::string &content);

  /**
   * Creates @p dir and its parents and checks that a file can be written in it; InputError
   * naming @p parameter (where the directory came from) otherwise.
   */
  void
  make_directory(const std::string &dir, const std::string &parameter = "Output/Directory (or -o)");

  /**
   * A file that grows by whole lines: @p head (ending in a newline) replaces any earlier
   * file atomically (write_atomically), then append() adds text that was computed. Each piece goes
   * to the file in one write(2), so that a run killed at any moment leaves every line it finished
   * and none torn.
   */
  class AppendedFile
  {
  public:
    /** InputError naming @p parameter if the file cannot be written. */
    AppendedFile(const std::string &path, const std::string &head, const std::string &parameter);
    ~AppendedFile();
    AppendedFile(const AppendedFile &) = delete;
    AppendedFile &
    operator=(const AppendedFile &) = delete;

    /** Appends @p text (whole lines). */
    void
    append(const std::string &text);

  private:
    std::string path;
    std::string parameter;
    int         fd = -1;
  };
} // namespace thrombosim
