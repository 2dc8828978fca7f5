/**
 * @file
 * Mesh/Type = annulus: the axisymmetric r-z rectangle [Inner radius, Outer radius] x
 * [0, Length], boundary ids as the box's, every cell material 0.
 */

#include <deal.II/grid/grid_generator.h>

#include <thrombosim/base/exceptions.h>
#include <thrombosim/mesh/mesh_type.h>

#include "radial.h"

namespace thrombosim::mesh
{
  namespace
  {
    class Annulus final : public GeneratorFor<Annulus>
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
        if (!axisymmetric)
          throw InputError(
            "Mesh/Type = annulus is the axisymmetric r-z mesh; in 3D use quarter annulus");
        p.check_radii();
      }

      double
      coarse_cells(const unsigned int) const override
      {
        return double(p.radial_cells) * p.axial_cells;
      }

      std::set<unsigned int>
      boundary_ids(const unsigned int) const override
      {
        return {0, 1, 2, 3};
      }

      template <int dim>
      void
      make(dealii::Triangulation<dim> &coarse) const
      {
        dealii::Point<dim> p1, p2;
        p1[0] = p.inner_radius;
        p2[0] = p.outer_radius;
        p2[1] = p.length;
        dealii::GridGenerator::subdivided_hyper_rectangle(
          coarse, {p.radial_cells, p.axial_cells}, p1, p2, true);
        // subdivided_hyper_rectangle colours the cells too: material 0 everywhere.
        for (const auto &cell : coarse.active_cell_iterators())
          cell->set_material_id(0);
      }

    private:
      generators::RadialParameters p;
    };
  } // namespace

  namespace generators
  {
    MeshType
    annulus()
    {
      return {"annulus",
              "annulus (axisymmetric rectangle [inner, outer] x [0, length], ids as box).",
              [] { return std::make_unique<Annulus>(); }};
    }
  } // namespace generators
} // namespace thrombosim::mesh
