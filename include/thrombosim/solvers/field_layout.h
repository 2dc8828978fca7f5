#pragma once

/**
 * @file
 * The field layout of a discretisation (assembly/discretisation.h) as the field-split
 * preconditioner (solvers/block_preconditioner.h) takes it: the field of each owned unknown,
 * the displacement unknowns node by node with the nodes' points (the AMG's rigid modes) and,
 * for displacements of degree >= 2, each node's Q1 interpolation weights (the p-multigrid's
 * coarse space).
 */

#include <thrombosim/assembly/discretisation.h>
#include <thrombosim/solvers/block_preconditioner.h>

namespace thrombosim
{
  /**
   * The layout of the unknowns @p disc distributed, whose displacements are of degree
   * @p degree_u (Finite element/Displacement degree).
   */
  template <int dim>
  FieldLayout
  field_layout(const Discretisation<dim> &disc, const unsigned int degree_u);
} // namespace thrombosim
