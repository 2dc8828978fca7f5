#pragma once

/**
 * @file
 * Permeability laws and steady permeation. Part of problems/analytic.h, which states the setting
 * and the sign conventions.
 */

namespace thrombosim::problems
{
  /**
   * Permeability laws (MODEL.md section 5, the paper's eq. 16), spatial k and referential
   * K = J F^-1 k F^-T:
   *  - constant:   k = p0 I                  K = p0 J C^-1                   (p1 must be 0)
   *  - as_printed: k = p0 I + p1 J^-2 b      K = p0 J C^-1 + p1 J^-1 I       (eq. 16 as printed)
   *  - isochoric:  k = p0 I + p1 J^-2/3 b    K = p0 J C^-1 + p1 J^(1/3) I    (MODEL.md alternative)
   */
  enum class PermeabilityLaw
  {
    constant,
    as_printed,
    isochoric
  };

  /** A permeability law and its coefficients p0, p1 (mm^4/(N s)). */
  struct Permeability
  {
    PermeabilityLaw law = PermeabilityLaw::constant;
    double          p0  = 1e-3;
    double          p1  = 0.;
  };

  /**
   * K_zz for the homogeneous deformation F = diag(ls, ls, lz), J = ls^2 lz:
   * p0 ls^2/lz + p1/(ls^2 lz) (as printed), p0 ls^2/lz + p1 (ls^2 lz)^(1/3) (isochoric),
   * p0 ls^2/lz (constant). Confined compression is ls = 1: K_zz = p0/lz + p1/lz (as printed;
   * so p0 and p1 are interchangeable there) or p0/lz + p1 lz^(1/3) (isochoric). Throws
   * std::invalid_argument for non-positive stretches or a constant law with p1 != 0.
   */
  double
  referential_permeability_zz(const Permeability &permeability,
                              const double        lambda_s,
                              const double        lambda_z);

  /**
   * Steady permeation through a slab homogeneously stretched by F = diag(ls, ls, lz): with the
   * pressure dropping by @p pressure_drop (p at Z = 0 minus p at Z = H) across the referential
   * thickness @p H, Darcy's law W = -K Grad p gives the referential flux (fluid volume per unit
   * reference area and time, along +Z) W_z = K_zz pressure_drop / H. The spatial flux is
   * w_z = W_z / ls^2 (W = J F^-1 w).
   */
  double
  steady_permeation_flux(const Permeability &permeability,
                         const double        lambda_s,
                         const double        lambda_z,
                         const double        pressure_drop,
                         const double        H);
} // namespace thrombosim::problems
