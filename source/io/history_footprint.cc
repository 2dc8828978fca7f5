/**
 * @file
 * The fibre history's memory over every rank (io/history_footprint.h).
 */

#include <deal.II/base/array_view.h>
#include <deal.II/base/mpi.h>

#include <thrombosim/base/text.h>
#include <thrombosim/io/history_footprint.h>

#include <algorithm>
#include <string>

namespace thrombosim
{
  std::string
  HistoryFootprint::line() const
  {
    return "fibre history: " + scientific(generations_per_point) + " generations and " +
           scientific(bytes_per_point) + " bytes per point, at most " +
           std::to_string(max_generations) + " generations in one direction";
  }



  HistoryFootprint
  history_footprint(const materials::HistoryMemory &memory,
                    const double                    n_points,
                    const MPI_Comm                 &mpi)
  {
    using namespace dealii;
    const double sums[3] = {double(memory.bytes), double(memory.n_generations), n_points};
    double       total[3];
    Utilities::MPI::sum(ArrayView<const double>(sums, 3), mpi, ArrayView<double>(total, 3));
    HistoryFootprint f;
    f.max_generations       = Utilities::MPI::max(memory.max_generations_per_direction, mpi);
    f.bytes_per_point       = total[0] / std::max(total[2], 1.);
    f.generations_per_point = total[1] / std::max(total[2], 1.);
    return f;
  }
} // namespace thrombosim
