/**
 * @file
 * The checkpoint folders of a run (io/checkpoint.h): which entries of RUN/checkpoints are this
 * program's, the list of the complete ones, and the removal of all of them.
 */

#include <thrombosim/io/checkpoint.h>

#include "checkpoint_internal.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace thrombosim
{
  namespace checkpoint_internal
  {
    /**
     * Whether @p folder is one of this program's checkpoints, complete (step-NNNNNNNN) or
     * interrupted (step-NNNNNNNN.partial): nothing in it but rank files (rank-RRRR.ckpt), at
     * least one of them with the checkpoint header (the others may be damaged: reading says
     * so), or, for an interrupted write, rank files still empty. Anything else in checkpoints/
     * is not ours and is never removed.
     */
    bool
    is_own_checkpoint(const std::filesystem::path &folder)
    {
      std::error_code ec;
      std::string     name = folder.filename().string();
      const bool partial   = name.size() > 8 && name.compare(name.size() - 8, 8, ".partial") == 0;
      if (partial)
        name.resize(name.size() - 8);
      if (name.size() != 13 || name.rfind("step-", 0) != 0 ||
          name.find_first_not_of("0123456789", 5) != std::string::npos ||
          std::filesystem::is_symlink(folder, ec) || !std::filesystem::is_directory(folder, ec))
        return false;
      bool headed = false, all_empty = true;
      for (const auto &e : std::filesystem::directory_iterator(folder, ec))
        {
          const std::string f = e.path().filename().string();
          if (e.is_symlink(ec) || !e.is_regular_file(ec) || f.size() != 14 ||
              f.rfind("rank-", 0) != 0 || e.path().extension() != ".ckpt" ||
              f.find_first_not_of("0123456789", 5) != 9)
            return false;
          std::ifstream in(e.path(), std::ios::binary);
          std::string   first;
          std::getline(in, first);
          headed    = headed || first.rfind(magic, 0) == 0;
          all_empty = all_empty && e.file_size(ec) == 0;
        }
      return !ec && (headed || (partial && all_empty));
    }
  } // namespace checkpoint_internal



  using checkpoint_internal::is_own_checkpoint;



  template <int dim>
  std::vector<std::string>
  Checkpoints<dim>::list(const std::string &run_dir)
  {
    std::vector<std::string> found;
    std::error_code          ec;
    const std::string        base = run_dir + "/checkpoints";
    if (!std::filesystem::is_directory(base, ec))
      return found;
    for (const auto &e : std::filesystem::directory_iterator(base, ec))
      {
        if (e.path().extension() != ".partial" && is_own_checkpoint(e.path()))
          found.push_back(e.path().string());
      }
    std::sort(found.rbegin(), found.rend());
    return found;
  }



  template <int dim>
  std::uintmax_t
  Checkpoints<dim>::newest_bytes(const std::string &run_dir)
  {
    std::uintmax_t  bytes = 0;
    std::error_code ec;
    const auto      all = list(run_dir);
    if (!all.empty())
      for (const auto &e : std::filesystem::directory_iterator(all.front(), ec))
        bytes += e.file_size(ec);
    return bytes;
  }



  void
  RunState::restore_summary(RunSummary &to) const
  {
    to.steps                   = summary.steps;
    to.failed_steps            = summary.failed_steps;
    to.newton_iterations       = summary.newton_iterations;
    to.redone_steps            = summary.redone_steps;
    to.error_estimate          = summary.error_estimate;
    to.probes                  = summary.probes;
    to.boundaries              = summary.boundaries;
    to.amounts                 = summary.amounts;
    to.newton                  = summary.newton;
    to.direction_tables        = summary.direction_tables;
    to.max_generations         = summary.max_generations;
    to.history_bytes_per_point = summary.history_bytes_per_point;
  }



  template <int dim>
  std::vector<std::string>
  Checkpoints<dim>::remove_all_own(const std::string &run_dir)
  {
    std::vector<std::string>    kept;
    std::error_code             ec;
    const std::filesystem::path base = run_dir + "/checkpoints";
    if (!std::filesystem::is_directory(base, ec))
      return kept;
    std::vector<std::filesystem::path> own;
    for (const auto &e : std::filesystem::directory_iterator(base, ec))
      if (is_own_checkpoint(e.path()))
        own.push_back(e.path());
      else
        kept.push_back(e.path().filename().string());
    for (const auto &p : own)
      std::filesystem::remove_all(p, ec);
    if (kept.empty())
      std::filesystem::remove(base, ec);
    std::sort(kept.begin(), kept.end());
    return kept;
  }



  template class Checkpoints<2>;
  template class Checkpoints<3>;
} // namespace thrombosim
