#pragma once

/**
 * @file
 * Queries of a discretisation (assembly/discretisation.h), in the manner of deal.II's
 * DoFTools: the material ids of its mixture cells, the volume of its reference configuration,
 * the per-field norms of a vector of its unknowns, and the pattern of its matrix. Each is
 * collective.
 */

#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_vector.h>

#include <thrombosim/assembly/discretisation.h>

#include <vector>

namespace thrombosim
{
  /** The material ids of the mixture (not solid) cells of @p disc, of every rank, sorted. */
  template <int dim>
  std::vector<dealii::types::material_id>
  mixture_material_ids(const Discretisation<dim> &disc);

  /**
   * The volume of the reference configuration of @p disc (with 2 pi r in axisymmetry), by
   * the cells' quadrature.
   */
  template <int dim>
  double
  reference_volume(const Discretisation<dim> &disc);

  /**
   * The l2 norm of each field's entries of @p v (owned, summed over the ranks), without the
   * dofs @p skip constrains if it is given.
   */
  template <int dim>
  void
  field_norms(const Discretisation<dim>                   &disc,
              const dealii::TrilinosWrappers::MPI::Vector &v,
              const dealii::AffineConstraints<double>     *skip,
              std::vector<double>                         &norms);

  /**
   * @p matrix with the couplings of @p disc's dofs under @p constraints, the constrained
   * entries kept (so the pattern holds the couplings of every constraint set that makes no
   * more), rows and columns the owned dofs.
   */
  template <int dim>
  void
  reinit_matrix(const Discretisation<dim>               &disc,
                const dealii::AffineConstraints<double> &constraints,
                dealii::TrilinosWrappers::SparseMatrix  &matrix);
} // namespace thrombosim
