#pragma once

/**
 * @file
 * The memory the fibre history takes on every rank (materials::HistoryMemory summed over the
 * ranks): the run summary's history_bytes_per_point and max_generations, and the line log.txt
 * gets after each converged step.
 */

#include <thrombosim/materials/fibre_family.h>

#include <cstddef>
#include <mpi.h>
#include <string>

namespace thrombosim
{
  /** The fibre history of a run, per quadrature point over every rank. */
  struct HistoryFootprint
  {
    double      generations_per_point = 0.; // mean, all directions
    double      bytes_per_point       = 0.; // mean
    std::size_t max_generations       = 0;  // the longest list of one direction anywhere

    /** "fibre history: G generations and B bytes per point, at most M ... in one direction" */
    std::string
    line() const;
  };

  /** The footprint of @p memory over @p n_points points, each rank's own. Collective. */
  HistoryFootprint
  history_footprint(const materials::HistoryMemory &memory,
                    const double                    n_points,
                    const MPI_Comm                 &mpi);
} // namespace thrombosim
