#pragma once

/**
 * @file
 * The meshes of the built-in Mesh/Type values (box, annulus, quarter annulus, quarter
 * cylinder) and Gmsh input, with the material ids of Mesh/Region boxes, refined
 * Mesh/Global refinements times. Boundary ids of the built-in types: see Mesh/Type.
 */

#include <deal.II/distributed/tria.h>

namespace thrombosim
{
  struct Parameters;

  /** The mesh of @p par's Mesh section in @p tria. Throws InputError on a malformed mesh. */
  template <int dim>
  void
  make_mesh(const Parameters &par, dealii::parallel::distributed::Triangulation<dim> &tria);
} // namespace thrombosim
