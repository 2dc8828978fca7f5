/**
 * @file
 * Mesh/Type = quarter annulus: the quarter ring Inner radius < r < Outer radius, x, y >= 0,
 * structured (Radial cells x 2 Radial cells cells), extruded over [0, Length] (radial.h).
 */

#include <deal.II/base/numbers.h>

#include <thrombosim/mesh/mesh_type.h>

#include "radial.h"

#include <cmath>
#include <vector>

namespace thrombosim::mesh
{
  namespace
  {
    using namespace dealii;

    class QuarterAnnulus final : public GeneratorFor<QuarterAnnulus>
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
          generators::refuse_axisymmetric("quarter annulus");
        p.check_radii();
      }

      double
      coarse_cells(const unsigned int) const override
      {
        return 2. * p.radial_cells * p.radial_cells * p.axial_cells;
      }

      std::set<unsigned int>
      boundary_ids(const unsigned int) const override
      {
        return {0, 1, 2, 3, 4, 5};
      }

      template <int dim>
      void
      make(Triangulation<dim> &coarse) const
      {
        if constexpr (dim == 2)
          generators::refuse_axisymmetric("quarter annulus");
        else
          {
            // A structured quarter ring: radial_cells x (2 radial_cells) cells.
            const unsigned int       nr = p.radial_cells, nt = 2 * p.radial_cells;
            std::vector<Point<2>>    vertices;
            std::vector<CellData<2>> cells;
            for (unsigned int j = 0; j <= nt; ++j)
              for (unsigned int i = 0; i <= nr; ++i)
                {
                  const double r = p.inner_radius + (p.outer_radius - p.inner_radius) * i / nr;
                  const double t = 0.5 * numbers::PI * j / nt;
                  vertices.emplace_back(r * std::cos(t), r * std::sin(t));
                }
            for (unsigned int j = 0; j < nt; ++j)
              for (unsigned int i = 0; i < nr; ++i)
                {
                  CellData<2> c;
                  c.vertices[0] = j * (nr + 1) + i;
                  c.vertices[1] = j * (nr + 1) + i + 1;
                  c.vertices[2] = (j + 1) * (nr + 1) + i;
                  c.vertices[3] = (j + 1) * (nr + 1) + i + 1;
                  cells.push_back(c);
                }
            Triangulation<2> base;
            base.create_triangulation(vertices, cells, SubCellData());
            generators::extrude_quarter(base, p, coarse);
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
    quarter_annulus()
    {
      return {"quarter annulus",
              "quarter annulus (3D, x,y >= 0, z in [0, length]): 0 inner "
              "surface, 1 outer surface, 2 plane x = 0, 3 plane y = 0, 4 z = 0, 5 z = length.",
              [] { return std::make_unique<QuarterAnnulus>(); }};
    }
  } // namespace generators
} // namespace thrombosim::mesh
