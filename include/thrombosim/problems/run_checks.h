#pragma once

/**
 * @file
 * The checks of a run's parameters against its mesh, made once the mesh is built and before
 * the spaces are: the boundary conditions' and the Output/Boundary reports' ids are the
 * mesh's, every Mesh/Solid regions id names cells, and the mixture's solid has a stiffness.
 * Each failure is an InputError naming the parameter and the bad value.
 */

#include <deal.II/distributed/tria.h>

#include <thrombosim/assembly/boundary_conditions.h>
#include <thrombosim/io/parameters.h>

namespace thrombosim
{
  /** The checks of @p par against @p tria and @p bcs (built from @p par); collective. */
  template <int dim>
  void
  check_run_against_mesh(const Parameters                                        &par,
                         const dealii::parallel::distributed::Triangulation<dim> &tria,
                         const BoundaryConditions<dim>                           &bcs);
} // namespace thrombosim
