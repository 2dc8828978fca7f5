/**
 * @file
 * A run's output folder (io/run_folder.h).
 */

#include <thrombosim/base/exceptions.h>
#include <thrombosim/io/output_files.h>
#include <thrombosim/io/run_folder.h>

#include <exception>
#include <iostream>

namespace thrombosim
{
  void
  open_run_folder(const MPI_Comm     mpi,
                  const std::string &directory,
                  const std::string &prm_text,
                  const bool         restart,
                  RunLog            &log,
                  std::vector<std::string> (*remove_checkpoints)(const std::string &))
  {
    // Rank 0 makes the folder; every rank learns whether it could, so that a failure ends all
    // of them with the same message (and none waits in a barrier).
    std::string failure;
    if (dealii::Utilities::MPI::this_mpi_process(mpi) == 0)
      try
        {
          make_directory(directory);
          write_atomically(directory + "/parameters.prm", prm_text);
          // A restart continues the log; a new run starts it, and the checkpoints of an
          // earlier run in the folder would only mislead a later --resume. Only this
          // program's own checkpoints go; anything else in checkpoints/ stays.
          const std::vector<std::string> kept =
            restart ? std::vector<std::string>() : remove_checkpoints(directory);
          if (!log.open(directory + "/log.txt", restart))
            throw InputError("Output/Directory (or -o): cannot write '" + directory + "/log.txt'");
          if (!kept.empty())
            {
              std::string names;
              for (const auto &k : kept)
                names += (names.empty() ? "" : ", ") + k;
              const std::string what = "kept " + std::to_string(kept.size()) + " entr" +
                                       (kept.size() == 1 ? "y" : "ies") + " of " + directory +
                                       "/checkpoints that are not thrombosim checkpoints: " + names;
              log.file() << what << std::endl;
              std::cout << "thrombosim: " << what << std::endl;
            }
        }
      catch (const std::exception &e)
        {
          failure = e.what();
        }
    failure = dealii::Utilities::MPI::broadcast(mpi, failure, 0);
    if (!failure.empty())
      throw InputError(failure);
  }
} // namespace thrombosim
