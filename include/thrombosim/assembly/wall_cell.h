#pragma once

/**
 * @file
 * The cell kernel of the nearly incompressible venous wall (MODEL.md section 7): a
 * three-field u - pbar - Jbar element with pbar and Jbar discontinuous per cell and condensed,
 * for the decoupled law W = W_iso(C) + U(J) of materials/decoupled_neo_hookean.h.
 *
 * Formulation (Simo, Taylor, Pister, CMAME 51 (1985) 177-208; deal.II step-44). With a
 * discontinuous space Pi_h per cell, the Hu-Washizu functional
 *
 *   Pi(u, pbar, Jbar) = int W_iso(C(u)) dV + int U(Jbar) dV + int pbar (J(u) - Jbar) dV
 *
 * is stationary in Jbar and pbar cell by cell when Jbar = P_h J (the L2 projection of J onto
 * Pi_h) and pbar = P_h U'(Jbar). Both are eliminated exactly, leaving the displacement-only
 * functional
 *
 *   Pi(u) = int W_iso(C(u)) dV + int U(P_h J(u)) dV,
 *
 * whose gradient (the cell residual) and Hessian (the cell tangent) are computed here; the
 * tangent is therefore exact and symmetric. With delta J_i = J F^{-T} : G_i:
 *
 *   r_i  = int (F S_iso + pbar J F^{-T}) : G_i dV,
 *   K_ij = int G_i : [G_j S_iso + F (CC_iso : sym(F^T G_j))
 *                     + pbar J (tr(F^{-1} G_j) F^{-T} - (F^{-1} G_j F^{-1})^T)] dV
 *          + B_i^T M^{-1} H M^{-1} B_j,
 *
 * where psi_a are the basis functions of Pi_h, M_ab = int psi_a psi_b dV,
 * B_ia = int psi_a delta J_i dV, H_ab = int U''(Jbar) psi_a psi_b dV, and "dV" is the
 * quadrature sum with the caller's weights (JxW, times 2 pi R in axisymmetry, so that the
 * projection is the 2 pi R-weighted one). The spaces:
 *
 *  - DilatationSpace::linear: P1 discontinuous in the physical coordinates of the reference
 *    configuration ((r, z) in axisymmetry; like FE_DGP, not mapped from the unit cell),
 *    dim + 1 functions. With Q2 displacements this is the Q2/P1-disc pair of step-44,
 *    inf-sup stable and second order also on distorted cells because P1 is not mapped
 *    (Boffi, Brezzi, Fortin, Mixed FE Methods and Applications (2013), section 8.6.3):
 *    the constraint count per cell (dim + 1) is small against the dim * 3^dim displacement
 *    dofs, and the pressure converges at second order.
 *  - DilatationSpace::constant: P0, the mean-dilatation element, with Q1 displacements
 *    (Q1/P0 is not uniformly inf-sup stable, but free of locking in practice and the classical
 *    choice, Hughes, The FEM (1987) section 4.4; a P1 Jbar with Q1 would put dim + 1
 *    constraints on 2^dim * dim dofs and lock again).
 *  - DilatationSpace::pointwise: no projection (Jbar = J, pbar = U'(J) at every quadrature
 *    point): the plain displacement element, which locks at K/G = 1e4; kept for comparison
 *    (tests/unit/test_wall_cell.cc measures the locking).
 *
 * default_dilatation_space(degree) gives the matched space.
 *
 * Conventions: all tensors are 3x3, with index 2 the hoop direction in axisymmetry
 * (F_thetatheta = 1 + u_r / R; G_j has the hoop entry N_j / R for an r-dof). The residual is
 * the internal force r_i = dPi/du_i (positive sign); the assembler, which stores -r in its
 * right-hand side, subtracts it, and adds K_ij = dr_i/du_j to its matrix. Units: MPa for
 * stresses; r in N (in axisymmetry the force over the whole circumference, since the weights
 * carry 2 pi R).
 * The kernel knows nothing of DoFHandlers or FESystems: the caller maps its displacement dofs
 * to the kernel's 0..n-1 (fill_wall_cell_data does it from an FEValues object).
 */

#include <deal.II/base/point.h>
#include <deal.II/base/symmetric_tensor.h>
#include <deal.II/base/table.h>
#include <deal.II/base/tensor.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/vector.h>

#include <thrombosim/materials/decoupled_neo_hookean.h>

#include <vector>

namespace thrombosim::assembly
{
  /** The discontinuous space of Jbar and pbar in one cell (the file comment says which). */
  enum class DilatationSpace
  {
    /** No projection: the plain displacement element (locks; for comparison). */
    pointwise,
    /** P0: mean dilatation (with Q1 displacements). */
    constant,
    /** P1 discontinuous in the reference coordinates (with Q2 displacements, step-44). */
    linear
  };

  /** The space matched to a displacement degree: 1 -> constant, >= 2 -> linear. */
  DilatationSpace
  default_dilatation_space(const unsigned int displacement_degree);

  /** Number of basis functions of @p space per cell (pointwise: 0). */
  unsigned int
  n_dilatation_functions(const DilatationSpace space, const unsigned int dim);

  /**
   * The input of the kernel on one cell: n displacement shape functions and n_q quadrature
   * points.
   */
  template <int dim>
  struct WallCellData
  {
    /** Sizes the arrays (entries left as they are). */
    void
    reinit(const unsigned int n_dofs, const unsigned int n_q_points);

    unsigned int
    n_dofs() const
    {
      return grad_N.size(0);
    }

    unsigned int
    n_q_points() const
    {
      return F.size();
    }

    /** The 3x3 (embedded) deformation gradient F = I + Grad u at each point. */
    std::vector<dealii::Tensor<2, 3>> F;
    /** Quadrature weight: JxW, times 2 pi R in axisymmetry (mm^3). */
    std::vector<double> weight;
    /** Reference coordinates of the points (the argument of the P1 basis). */
    std::vector<dealii::Point<dim>> x;
    /** grad_N(j, q): the 3x3 embedded gradient G_j of displacement shape function j. */
    dealii::Table<2, dealii::Tensor<2, 3>> grad_N;
  };

  /** The output of the kernel on one cell. */
  struct WallCellResult
  {
    /** Pi = int W_iso + int U(Jbar) (N mm = mJ). */
    double energy = 0.;
    /** r_i = dPi/du_i, the internal force (N). */
    dealii::Vector<double> residual;
    /** K_ij = dr_i/du_j (N/mm), symmetric; left empty unless requested. */
    dealii::FullMatrix<double> tangent;
    /** Per point: Cauchy stress J^{-1} F S_iso F^T + pbar I (MPa), Jbar (-), pbar (MPa). */
    std::vector<dealii::SymmetricTensor<2, 3>> cauchy;
    std::vector<double>                        J_bar;
    std::vector<double>                        p_bar;
  };

  /**
   * The three-field (or plain) wall element on one cell for the law @p law; see the file
   * comment. Thread-safe: evaluate() is const and keeps no state.
   */
  template <int dim>
  class WallCell
  {
  public:
    WallCell(const materials::DecoupledNeoHookean &law, const DilatationSpace space);

    /**
     * Residual, energy and per-point output, and with @p with_tangent the tangent. Throws
     * PhysicsError if J <= 0 at a point or Jbar <= 0 (an inadmissible trial state).
     */
    void
    evaluate(const WallCellData<dim> &data,
             WallCellResult          &result,
             const bool               with_tangent = true) const;

    /** The condensed energy Pi alone (the tests differentiate it). */
    double
    energy(const WallCellData<dim> &data) const;

    DilatationSpace
    space() const
    {
      return dilatation_space;
    }

  private:
    const materials::DecoupledNeoHookean law;
    const DilatationSpace                dilatation_space;
  };

  /**
   * Fills @p data from @p fe_values (reinit'ed on the cell) for the displacement shape
   * functions @p u_dofs (cell-local indices into the FE; displacement component c of dof j is
   * fe.system_to_component_index(u_dofs[j]).first - @p first_u_component, which must be
   * < dim) with the displacement dof values @p u_values (same order): G_j = e_c (x) Grad N_j
   * (+ N_j / R e_2 (x) e_2 for c = 0 in axisymmetry), F = I + sum_j u_j G_j, weight = JxW
   * (times 2 pi R in axisymmetry), x the quadrature points. In axisymmetry the quadrature
   * points must have R = x[0] > 0.
   */
  template <int dim>
  void
  fill_wall_cell_data(const dealii::FEValues<dim>     &fe_values,
                      const std::vector<unsigned int> &u_dofs,
                      const std::vector<double>       &u_values,
                      const bool                       axisymmetric,
                      WallCellData<dim>               &data,
                      const unsigned int               first_u_component = 0);
} // namespace thrombosim::assembly
