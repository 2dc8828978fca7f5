#pragma once

/**
 * @file
 * The mesh of the Mesh section: the selected type's coarse mesh (mesh/mesh_type.h, one file
 * per type in source/mesh/types/), checked for size, distorted, with the material ids of
 * Mesh/Region boxes, refined Mesh/Global refinements times. Boundary ids: see Mesh/Type.
 */

#include <deal.II/distributed/tria.h>

namespace thrombosim
{
  struct Parameters;

  /**
   * Refuses (InputError) a problem of @p n_coarse coarse cells refined as @p par says whose
   * estimated memory exceeds this machine's, unless Mesh/Check size is false.
   */
  void
  check_problem_size(const Parameters &par, const double n_coarse);

  /**
   * The mesh of @p par's Mesh section in @p tria. Throws InputError on a malformed mesh or
   * one too large for the machine (check_problem_size).
   */
  template <int dim>
  void
  make_mesh(const Parameters &par, dealii::parallel::distributed::Triangulation<dim> &tria);
} // namespace thrombosim
