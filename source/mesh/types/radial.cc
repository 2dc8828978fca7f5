/**
 * @file
 * What the radial mesh types share (radial.h).
 */

#include "radial.h"

#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/manifold_lib.h>

#include <thrombosim/base/exceptions.h>

#include <cmath>
#include <string>

namespace thrombosim::mesh::generators
{
  using namespace dealii;

  void
  RadialParameters::check_radii() const
  {
    if (inner_radius >= outer_radius)
      throw InputError("Mesh: Inner radius must be smaller than Outer radius");
  }

  void
  refuse_axisymmetric(const std::string &name)
  {
    throw InputError("Mesh/Type = " + name +
                     " is a 3D mesh; use annulus or box for "
                     "Problem/Geometry = axisymmetric");
  }

  void
  extrude_quarter(const Triangulation<2> &base, const RadialParameters &p, Triangulation<3> &coarse)
  {
    GridGenerator::extrude_triangulation(base, p.axial_cells + 1, p.length, coarse);
    // Boundary ids by geometry, independent of the generators' conventions.
    const double tol = 1e-8 * p.outer_radius;
    for (const auto &cell : coarse.active_cell_iterators())
      for (const auto f : cell->face_indices())
        if (cell->face(f)->at_boundary())
          {
            const Point<3>     c  = cell->face(f)->center();
            const double       r  = std::hypot(c[0], c[1]);
            types::boundary_id id = 1;
            if (std::abs(c[2]) < tol)
              id = 4;
            else if (std::abs(c[2] - p.length) < tol)
              id = 5;
            else if (std::abs(c[0]) < tol)
              id = 2;
            else if (std::abs(c[1]) < tol)
              id = 3;
            else if (r < 0.5 * (p.inner_radius + p.outer_radius))
              id = 0;
            cell->face(f)->set_boundary_id(id);
            if (id == 0 || id == 1)
              cell->face(f)->set_all_manifold_ids(1); // edges too
          }
    coarse.set_manifold(1, CylindricalManifold<3>(2));
    for (const auto &cell : coarse.active_cell_iterators())
      cell->set_material_id(0);
  }

  void
  attach_quarter_manifold(Triangulation<3> &tria)
  {
    tria.set_manifold(1, CylindricalManifold<3>(2));
  }
} // namespace thrombosim::mesh::generators
