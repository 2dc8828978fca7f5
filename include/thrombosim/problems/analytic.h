#pragma once

/**
 * @file
 * Independent reference solutions for one-dimensional confined compression of a biphasic
 * (solid + fluid) column, against which the finite-element tests are checked. Standard C++17
 * only: nothing here uses deal.II or any other part of thrombosim, so that an error in the FE
 * code cannot leak into its own reference.
 *
 * Setting (all classes and functions of the headers below). A column of height h along z; the
 * bottom z = 0 is fixed (u = 0) and impermeable (zero fluid flux); the top z = h is loaded, either
 * by a prescribed total traction or by a prescribed displacement, and is free draining (p = 0).
 * Lateral displacements are zero (confined compression).
 *
 * Sign conventions (all of the headers below):
 *  - z, and its referential counterpart Z, point upward, from the bottom to the loaded top.
 *  - The axial displacement u is positive upward: compression gives u(h, t) < 0.
 *    The settlement s = -u(h, t) is positive in compression.
 *  - Stresses are the total axial stress sigma_zz = sigma^e_zz - p (solid effective part minus
 *    pore pressure), positive in tension, negative in compression. A "traction" t_z is the
 *    total axial stress at the top (outward normal +e_z): t_z < 0 pushes the top down. In 1D
 *    confined compression the first Piola (nominal) and Cauchy axial stresses coincide, because
 *    the lateral stretches are 1.
 *  - The pore pressure p is a gauge pressure, positive when the fluid is compressed; p = 0 at
 *    the top.
 *  - Only the Terzaghi class takes a magnitude: its @p compressive_traction T >= 0 corresponds to
 *    a top traction t_z = -T.
 *
 * Linear theory (small strain): aggregate modulus H_A = lambda + 2 mu, permeability k in
 * mm^4/(N s), consolidation coefficient c = H_A k (mm^2/s), time factor tau = c t / h^2.
 * Equilibrium makes the total stress uniform, sigma(t) = H_A u_z - p; fluid mass and Darcy give
 * u_zt = k p_zz (Mow, Kuei, Lai, Armstrong, J. Biomech. Eng. 102 (1980) 73-84).
 *
 * The finite-strain reference solver (FiniteStrainConfinedCompression) discretises the
 * referential form of MODEL.md section 2 with cell-centred finite volumes: a different method
 * from the FE code, so that agreement tests both.
 *
 * One reference per header, under problems/analytic/; this header includes them all.
 */

#include <thrombosim/problems/analytic/common.h>
#include <thrombosim/problems/analytic/finite_strain_1d.h>
#include <thrombosim/problems/analytic/linear_displacement_control.h>
#include <thrombosim/problems/analytic/permeation.h>
#include <thrombosim/problems/analytic/prestretched_tube.h>
#include <thrombosim/problems/analytic/terzaghi.h>
