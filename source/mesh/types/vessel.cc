/**
 * @file
 * Mesh/Type = vessel: the occlusive thrombus in its vein (mesh/vessel_mesh.h), its parameters
 * in the subsection Mesh/Vessel.
 */

#include <deal.II/grid/manifold_lib.h>

#include <thrombosim/base/parameter_visitor.h>
#include <thrombosim/mesh/mesh_type.h>
#include <thrombosim/mesh/vessel_mesh.h>

#include <limits>

namespace thrombosim::mesh
{
  void
  VesselMesh::parameters(ParameterVisitor &v)
  {
    const double inf = std::numeric_limits<double>::max();
    v.enter("Vessel");
    v.real("Thrombus radius", thrombus_radius, 0., inf, "= inner wall radius [mm] (Table 1).");
    v.real("Thrombus half length",
           thrombus_half_length,
           0.,
           inf,
           "Half the thrombus length, the mid-plane at z = 0 [mm] (Table 1: length 4).");
    v.real("Wall thickness", wall_thickness, 0., inf, "[mm] (Table 1).");
    v.real("Wall half length",
           wall_half_length,
           0.,
           inf,
           "Half the modelled vein length [mm] (Table 1: length 8).");
    v.integer("Thrombus radial cells", n_radial_thrombus, 1, 10000, "Cells along a radius.");
    v.integer("Wall radial cells", n_radial_wall, 1, 10000, "Cells through the wall.");
    v.integer("Thrombus axial cells", n_axial_thrombus, 1, 10000, "Cells along z in the thrombus.");
    v.integer(
      "Wall axial cells", n_axial_wall, 1, 10000, "Cells along z in the wall beyond the thrombus.");
    v.real("Grading",
           grading,
           1.,
           1000.,
           "Largest over smallest cell of each graded row: cells shrink toward the wall and "
           "toward the blood surface (1: uniform).");
    v.leave();
  }

  namespace
  {
    class Vessel final : public GeneratorFor<Vessel>
    {
    public:
      void
      parameters(ParameterVisitor &v) override
      {
        g.parameters(v);
      }

      double
      coarse_cells(const unsigned int dim) const override
      {
        const double axes = double(g.n_axial_thrombus) + g.n_axial_wall;
        if (dim == 2)
          return double(g.n_radial_thrombus) * g.n_axial_thrombus + g.n_radial_wall * axes;
        return (1.5 * g.n_radial_thrombus * g.n_radial_thrombus) * g.n_axial_thrombus +
               4. * g.n_radial_thrombus * g.n_radial_wall * axes;
      }

      /** The thrombus is centred on z = 0, the symmetry plane of the half length modelled. */
      bool
      midplane_section() const override
      {
        return true;
      }

      std::set<unsigned int>
      boundary_ids(const unsigned int dim) const override
      {
        using namespace vessel_ids;
        if (dim == 2)
          return {mid_plane, axis, blood_surface, inner_wall, outer_wall, wall_end};
        return {mid_plane, blood_surface, inner_wall, outer_wall, wall_end, symmetry_x, symmetry_y};
      }

      template <int dim>
      void
      make(dealii::Triangulation<dim> &coarse) const
      {
        make_vessel_mesh<dim>(g, coarse);
      }

      template <int dim>
      void
      manifolds(dealii::Triangulation<dim> &tria) const
      {
        // 3D: the curved faces follow the cylinders on refinement. The core-ring cells'
        // interiors are interpolated linearly (a transfinite interpolation, as on the serial
        // coarse mesh, cannot be initialised on the distributed copy in deal.II 9.4).
        if constexpr (dim == 3)
          {
            tria.set_manifold(vessel_ids::cylindrical_manifold, dealii::CylindricalManifold<3>(2));
            tria.reset_manifold(vessel_ids::transfinite_manifold);
          }
      }

    private:
      VesselMesh g;
    };
  } // namespace

  namespace generators
  {
    MeshType
    vessel()
    {
      return {"vessel",
              "vessel (the occlusive thrombus: subsection Vessel; axisymmetric r-z half "
              "section, or the 3D quarter segment): material 0 thrombus, 1 wall; 0 mid-plane "
              "z = 0, 1 axis r = 0 (axisymmetric), 2 blood surface of the thrombus, 3 inner wall "
              "surface beyond the thrombus, 4 outer wall surface, 5 wall end, 6/7 planes x = 0 / "
              "y = 0 (3D).",
              [] { return std::make_unique<Vessel>(); }};
    }
  } // namespace generators
} // namespace thrombosim::mesh
