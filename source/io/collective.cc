/**
 * @file
 * Output that cannot leave a rank behind (io/collective.h).
 */

#include <deal.II/base/mpi.h>

#include <thrombosim/base/exceptions.h>
#include <thrombosim/io/collective.h>

#include <string>
#include <vector>

namespace thrombosim
{
  void
  write_collectively(const MPI_Comm &comm, const bool root_only, const std::function<void()> &write)
  {
    std::string failure;
    const bool  root = dealii::Utilities::MPI::this_mpi_process(comm) == 0;
    if (root || !root_only)
      try
        {
          write();
        }
      catch (const std::exception &e)
        {
          failure = e.what();
          if (failure.empty())
            failure = "an output file could not be written";
        }
    if (dealii::Utilities::MPI::n_mpi_processes(comm) > 1)
      for (const std::string &f : dealii::Utilities::MPI::all_gather(comm, failure))
        if (!f.empty())
          {
            failure = f;
            break;
          }
    if (!failure.empty())
      throw InputError(failure);
  }
} // namespace thrombosim
