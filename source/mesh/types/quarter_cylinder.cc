/**
 * @file
 * Mesh/Type = quarter cylinder: the quarter disk r < Outer radius, x, y >= 0, of
 * quarter_hyper_ball refined to about Radial cells across, extruded over [0, Length]
 * (radial.h); no inner surface.
 */

#include <deal.II/grid/grid_generator.h>

#include <thrombosim/mesh/mesh_type.h>

#include "radial.h"

#include <algorithm>
#include <cmath>

namespace thrombosim::mesh
{
  namespace
  {
    using namespace dealii;

    class QuarterCylinder final : public GeneratorFor<QuarterCylinder>
    {
    public:
      void
      parameters(ParameterVisitor &v) override
      {
        p.parameters(v);
      }

      void
      check(const bool axisymmetric) const override
      {
        if (axisymmetric)
          generators::refuse_axisymmetric("quarter cylinder");
      }

      double
      coarse_cells(const unsigned int) const override
      {
        return 3. * p.radial_cells * p.radial_cells * p.axial_cells;
      }

      std::set<unsigned int>
      boundary_ids(const unsigned int) const override
      {
        return {1, 2, 3, 4, 5};
      }

      template <int dim>
      void
      make(Triangulation<dim> &coarse) const
      {
        if constexpr (dim == 2)
          generators::refuse_axisymmetric("quarter cylinder");
        else
          {
            Triangulation<2> base;
            GridGenerator::quarter_hyper_ball(base, Point<2>(), p.outer_radius);
            base.refine_global(
              static_cast<unsigned int>(std::round(std::log2(std::max(1u, p.radial_cells)))));
            Triangulation<2> flat;
            GridGenerator::flatten_triangulation(base, flat);
            // No inner surface: Inner radius (of the annuli) must not make the outer one id 0.
            generators::RadialParameters solid = p;
            solid.inner_radius                 = 0.;
            generators::extrude_quarter(flat, solid, coarse);
          }
      }

      template <int dim>
      void
      manifolds(Triangulation<dim> &tria) const
      {
        if constexpr (dim == 3)
          generators::attach_quarter_manifold(tria);
      }

    private:
      generators::RadialParameters p;
    };
  } // namespace

  namespace generators
  {
    MeshType
    quarter_cylinder()
    {
      return {"quarter cylinder",
              "quarter cylinder (3D, the quarter disk r < outer radius extruded likewise): ids "
              "as quarter annulus, no inner surface.",
              [] { return std::make_unique<QuarterCylinder>(); }};
    }
  } // namespace generators
} // namespace thrombosim::mesh
