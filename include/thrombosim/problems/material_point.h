#pragma once

/**
 * @file
 * The material-point driver (thrombosim point): one material point of the thrombus, drained
 * (p = 0), no mesh and no fluid, under a prescribed deformation and prescribed solute
 * concentrations over time, with the fibre library of materials/kinetics.h (MODEL.md sections
 * 3 and 4).
 *
 * Deformation: either the full F(t) = I + f(t) (F - I) (Point/Deformation gradient), or a
 * diagonal F = diag(lambda_x, lambda_y, lambda_z) where each axis a has either a prescribed
 * stretch lambda_a = 1 + f_a(t) (value - 1) or a prescribed Cauchy normal stress
 * sigma_aa = f_a(t) value of the total solid stress (ground substance, fibres and active
 * stress; p = 0), enforced by Newton's method on the unknown stretches. Concentrations:
 * c(t) = c_base f(t), c_base the initial concentration of the named solute, or the constant of
 * the Thrombus section. Time steps: those of a finite-element run of the same parameters.
 *
 * Files (output directory, rank 0): Point/Output file (point.csv) with the columns of
 * PointSummary::point, and beside it <stem>_fibrin.csv, <stem>_collagen.csv,
 * <stem>_fibrin_rate.csv, <stem>_collagen_rate.csv: three comment lines '# nx,...', '# ny,...',
 * '# nz,...' with the microsphere direction of each column (12 digits), the header
 * time,d01,...,d45 and one row per output time; and parameters.prm. A relative Output file
 * is in the output directory, an absolute one where it names (its folder is created). The CSV
 * files grow as the steps are computed, each row appended whole in one write, so that a run
 * that stops (killed, or a step that cannot be solved) leaves every row it finished.
 *
 * This header is light on purpose (no deal.II): the application and the tests include it.
 */

#include <thrombosim/thrombosim.h>

#include <cstddef>

namespace thrombosim
{
  /** What the material-point driver computed (also written as CSV files). */
  struct PointSummary
  {
    /**
     * One row at t = 0 and one per step: time, t_over_tau_f, t_over_tau_c (t / tau, tau of
     * MODEL.md section 4 at the base concentrations; 0 if that is 0), lambda_x,
     * lambda_y, lambda_z (diagonal of F), J, sigma_xx .. sigma_yz (Cauchy), S_xx, S_yy, S_zz
     * (second Piola-Kirchhoff), rho_f, rho_c (total apparent densities), phi_s, c_pl, c_fb,
     * generations (collagen, all directions), bytes (history memory of the point).
     */
    Table point;
    /** Per direction: time, d01 .. d45; densities rho^beta (ug/mm^3). */
    Table fibrin, collagen;
    /** Per direction: time, d01 .. d45; rates d rho^beta/dt at the end-of-step state. */
    Table        fibrin_rate, collagen_rate;
    unsigned int steps = 0;
    /** The longest collagen history of one direction at the end. */
    std::size_t max_generations = 0;
    double      wall_seconds    = 0.;
  };

  /**
   * Runs the material-point driver on the parameters of @p options (files in the output
   * directory unless it is empty). Throws InputError on bad input, PhysicsError if a step
   * cannot be solved even with the minimum time step.
   */
  PointSummary
  run_material_point(const RunOptions &options);
} // namespace thrombosim
