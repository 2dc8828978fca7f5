#pragma once

/**
 * @file
 * Private to source/mesh/types: what the annulus, quarter annulus and quarter cylinder share,
 * their parameters (declared once, whichever type visits them first) and the extrusion of a
 * quarter cross section along z with its boundary ids.
 */

#include <deal.II/grid/tria.h>

#include <thrombosim/base/parameter_visitor.h>

#include <limits>
#include <set>

namespace thrombosim::mesh::generators
{
  /** Mesh/Inner radius, Outer radius, Length, Radial cells, Axial cells. */
  struct RadialParameters
  {
    double       inner_radius = 0.;
    double       outer_radius = 1.;
    double       length       = 1.;
    unsigned int radial_cells = 4;
    unsigned int axial_cells  = 4;

    void
    parameters(ParameterVisitor &v)
    {
      const double inf = std::numeric_limits<double>::max();
      v.real("Inner radius", inner_radius, 0., inf, "Annulus inner radius [mm].");
      v.real("Outer radius", outer_radius, 0., inf, "Annulus/cylinder outer radius [mm].");
      v.real("Length", length, 0., inf, "Annulus/cylinder length along z [mm].");
      v.integer("Radial cells", radial_cells, 1, 10000, "Cells across the radius.");
      v.integer("Axial cells", axial_cells, 1, 10000, "Cells along the length.");
    }

    /** InputError unless Inner radius < Outer radius. */
    void
    check_radii() const;
  };

  /** InputError: the quarter type @p name is 3D only. */
  [[noreturn]] void
  refuse_axisymmetric(const std::string &name);

  /**
   * @p base (a quarter cross section in x, y >= 0) extruded over [0, length] in axial_cells
   * layers into @p coarse, material 0, boundary ids by geometry: 0 inner surface, 1 outer
   * surface, 2 plane x = 0, 3 plane y = 0, 4 z = 0, 5 z = length; the curved surfaces on a
   * CylindricalManifold about z (manifold id 1).
   */
  void
  extrude_quarter(const dealii::Triangulation<2> &base,
                  const RadialParameters         &p,
                  dealii::Triangulation<3>       &coarse);

  /** The manifold of extrude_quarter() on the refined mesh @p tria. */
  void
  attach_quarter_manifold(dealii::Triangulation<3> &tria);
} // namespace thrombosim::mesh::generators
