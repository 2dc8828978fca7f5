#pragma once

/**
 * @file
 * A field-split preconditioner for the u-p-c Jacobian (Linear solver/Type = amg): one
 * algebraic-multigrid V-cycle (Trilinos ML through deal.II) per field, applied as a block
 * lower-triangular (Gauss-Seidel) sweep u, then p-tilde, then each solute. Displacements of
 * degree >= 2 get a p-multigrid instead: Chebyshev smoothing on the block around a
 * correction from its vertex (Q1) space, whose Galerkin matrix P^T A_uu P gets two AMG
 * V-cycles (one V-cycle straight on the Q2 block coarsens its 125-node stencils 18-fold and
 * its iterations grow with the mesh; doc/performance.md). The displacement AMG knows the
 * rigid-body modes (dim translations and the rotations, from the nodes' coordinates; without
 * them ML coarsens elasticity badly); the fluid-pressure block is the SIMPLE approximation of
 * the Schur complement,
 *   S = A_pp - A_pu diag(A_uu)^-1 A_up,
 * which stays well conditioned as the step (and with it A_pp, the Darcy term) goes to zero:
 * the undrained limit. The solutes' blocks (diffusion-reaction) get their own AMG. Used by
 * FGMRES (solvers/linear_solver.h); the fields are the contiguous ranges of the field-wise
 * numbering (assembly/discretisation.h).
 */

#include <deal.II/base/index_set.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_vector.h>

#include <memory>
#include <vector>

namespace thrombosim
{
  /** Which field (and which displacement component) each locally owned unknown is. */
  struct FieldLayout
  {
    dealii::IndexSet           owned;
    unsigned int               n_fields = 0;   // u, p-tilde, each solute
    std::vector<unsigned char> field_of_owned; // per owned unknown, in owned order
    /**
     * The owned displacement unknowns (positions in the owned ones) node by node, the dim
     * components of a node in a row: ML's aggregation takes dim consecutive rows as a node.
     */
    std::vector<unsigned int> u_by_node;
    /** The coordinates of those nodes (dim per node): the rigid rotations for the AMG. */
    std::vector<double> u_node_points;
    unsigned int        dim            = 3;     // displacement components
    bool                higher_order_u = false; // Q2 displacements: ML is told
    /**
     * The displacements' vertex (Q1) space, the coarse level of a p-multigrid under the AMG
     * (Displacement degree >= 2; empty otherwise): node n of u_by_node interpolates the
     * vertices of entries u_coarse_start[n] .. u_coarse_start[n + 1] - 1, each with its weight
     * in u_coarse_weight (Q1's shape function at the node) and its dim unknowns' global
     * numbers in u_coarse_dofs (dim per entry). A vertex lists itself alone, with weight 1.
     */
    std::vector<unsigned int>                    u_coarse_start;
    std::vector<dealii::types::global_dof_index> u_coarse_dofs;
    std::vector<double>                          u_coarse_weight;
  };

  class BlockPreconditioner
  {
  public:
    BlockPreconditioner();
    ~BlockPreconditioner();

    /**
     * Extracts the blocks of @p A, forms the Schur approximation, sets up each AMG. With
     * @p p_multigrid and displacements of degree >= 2 (the layout has their vertex space),
     * the displacement block gets the p-multigrid, else one AMG V-cycle.
     */
    void
    initialize(const dealii::TrilinosWrappers::SparseMatrix &A,
               const FieldLayout                            &layout,
               bool                                          p_multigrid = true);

    /** dst = P^-1 src: the lower-triangular sweep over the fields. */
    void
    vmult(dealii::TrilinosWrappers::MPI::Vector       &dst,
          const dealii::TrilinosWrappers::MPI::Vector &src) const;

  private:
    struct Block;
    const dealii::TrilinosWrappers::SparseMatrix *matrix = nullptr;
    std::vector<std::unique_ptr<Block>>           blocks; // one per field present
    /** Scratch: the residual of the sweep. */
    mutable dealii::TrilinosWrappers::MPI::Vector residual;
  };
} // namespace thrombosim
