#pragma once

/**
 * @file
 * The built-in mesh of the occlusive venous thrombus (MODEL.md section 7, issue 11): a
 * cylindrical thrombus filling a vein, centred, half the length modelled (the mid-plane z = 0
 * is a symmetry plane).
 *
 *  - dim = 2, axisymmetric (r, z) = (x, y): the thrombus [0, R] x [0, L_t] and the wall
 *    [R, R + t] x [0, L_w], sharing nodes on r = R, 0 <= z <= L_t (an L-shaped domain: the
 *    blood r < R, z > L_t is not meshed).
 *  - dim = 3, the quarter segment x >= 0, y >= 0 (z the axis): a quarter-disk thrombus (a
 *    square core and a ring around it, so no cell degenerates on the axis) inside the wall
 *    ring, extruded along z over graded slices, with the blood region removed.
 *
 * Ids, the same in both forms where the surface exists:
 *  - material: 0 thrombus, 1 wall;
 *  - boundary: 0 mid-plane z = 0; 1 axis r = 0 (2D only; 3D has 6: x = 0 and 7: y = 0
 *    symmetry planes); 2 thrombus end (blood surface) z = L_t, r < R; 3 inner wall surface
 *    outside the thrombus r = R, z > L_t; 4 outer wall surface r = R + t; 5 wall end z = L_w.
 *
 * Grading: cells shrink geometrically toward the wall r = R (radially, in the thrombus) and
 * toward the blood surface z = L_t (axially, on both sides of it); @p grading is the ratio of
 * the largest to the smallest cell of each graded row (1 = uniform). The wall is uniform
 * through its thickness. In 3D the cylindrical surfaces and the wall cells carry a
 * CylindricalManifold about the z axis (manifold id 1) and the thrombus ring cells a
 * TransfiniteInterpolationManifold (id 2), so that refinement and high-order mappings follow
 * the circles. Lengths in mm.
 */

#include <deal.II/grid/tria.h>

#include <vector>

namespace thrombosim
{
  class ParameterVisitor;
}

namespace thrombosim::mesh
{
  /**
   * The geometry and the cell counts of the vessel mesh (Mesh/Vessel; defaults: MODEL.md
   * section 6).
   */
  struct VesselMesh
  {
    /** Thrombus radius R = inner wall radius (mm). */
    double thrombus_radius = 0.6;
    /** Half the thrombus length, L_t (mm). */
    double thrombus_half_length = 2.0;
    /** Wall thickness t (mm). */
    double wall_thickness = 0.1;
    /** Half the wall length, L_w > L_t (mm). */
    double wall_half_length = 4.0;

    /** Cells along a radius of the thrombus (>= 2 in 3D: core and ring). */
    unsigned int n_radial_thrombus = 6;
    /** Cells through the wall thickness. */
    unsigned int n_radial_wall = 2;
    /** Cells along z in the thrombus, 0 < z < L_t. */
    unsigned int n_axial_thrombus = 8;
    /** Cells along z in the wall beyond the thrombus, L_t < z < L_w. */
    unsigned int n_axial_wall = 4;
    /** Largest over smallest cell of each graded row (>= 1; 1 = uniform). */
    double grading = 1.;

    /**
     * Declares (or reads) them in Mesh/Vessel, each default the member's initial value
     * (base/parameter_visitor.h; source/mesh/types/vessel.cc).
     */
    void
    parameters(ParameterVisitor &v);

    /** Throws InputError naming the bad member unless the geometry and counts make sense. */
    void
    check() const;
  };

  /** Material and boundary ids of the vessel mesh (see the file comment). */
  namespace vessel_ids
  {
    constexpr unsigned int thrombus = 0;
    constexpr unsigned int wall     = 1;

    constexpr unsigned int mid_plane     = 0;
    constexpr unsigned int axis          = 1;
    constexpr unsigned int blood_surface = 2;
    constexpr unsigned int inner_wall    = 3;
    constexpr unsigned int outer_wall    = 4;
    constexpr unsigned int wall_end      = 5;
    constexpr unsigned int symmetry_x    = 6;
    constexpr unsigned int symmetry_y    = 7;

    constexpr unsigned int cylindrical_manifold = 1;
    constexpr unsigned int transfinite_manifold = 2;
  } // namespace vessel_ids

  /**
   * Nodes x_0 = @p x0 < ... < x_n = @p x1 of a geometric progression whose cells shrink
   * toward x1 (@p fine_at_end) or toward x0, the largest @p ratio times the smallest.
   */
  std::vector<double>
  graded_nodes(const double       x0,
               const double       x1,
               const unsigned int n,
               const double       ratio,
               const bool         fine_at_end);

  /** Builds the coarse vessel mesh (2: axisymmetric r-z, 3: quarter segment) into @p coarse. */
  template <int dim>
  void
  make_vessel_mesh(const VesselMesh &geometry, dealii::Triangulation<dim> &coarse);
} // namespace thrombosim::mesh
