/**
 * @file
 * Mesh/Type = box: the rectangle or brick [0, size] of subdivided_hyper_rectangle, boundary ids
 * by face (colorize), every cell material 0.
 */

#include <deal.II/grid/grid_generator.h>

#include <thrombosim/base/exceptions.h>
#include <thrombosim/base/parameter_visitor.h>
#include <thrombosim/base/text.h>
#include <thrombosim/mesh/mesh_type.h>

namespace thrombosim::mesh
{
  namespace
  {
    class Box final : public GeneratorFor<Box>
    {
    public:
      void
      parameters(ParameterVisitor &v) override
      {
        v.text("Box size", size_text, "Box edge lengths in x, y(, z) [mm].");
        v.text("Box subdivisions", subdivisions_text, "Cells per box edge.");
      }

      void
      read_done() override
      {
        size = parse_numbers(size_text, "Mesh/Box size");
        subdivisions.clear();
        for (const double s : parse_numbers(subdivisions_text, "Mesh/Box subdivisions"))
          {
            if (s < 1 || s != static_cast<unsigned int>(s))
              throw InputError("Mesh/Box subdivisions: '" + std::to_string(s) +
                               "' must be a positive integer");
            subdivisions.push_back(static_cast<unsigned int>(s));
          }
        for (const double s : size)
          if (!(s > 0))
            throw InputError("Mesh/Box size: every edge length must be positive");
      }

      void
      check(const bool axisymmetric) const override
      {
        const unsigned int dim = axisymmetric ? 2 : 3;
        if (size.size() != dim || subdivisions.size() != dim)
          throw InputError("Mesh/Box size and Box subdivisions need " + std::to_string(dim) +
                           " values each for this geometry");
      }

      double
      coarse_cells(const unsigned int) const override
      {
        double n = 1.;
        for (const unsigned int s : subdivisions)
          n *= s;
        return n;
      }

      std::set<unsigned int>
      boundary_ids(const unsigned int dim) const override
      {
        if (dim == 2)
          return {0, 1, 2, 3};
        return {0, 1, 2, 3, 4, 5};
      }

      template <int dim>
      void
      make(dealii::Triangulation<dim> &coarse) const
      {
        dealii::Point<dim>        p2;
        std::vector<unsigned int> reps(dim);
        for (unsigned int d = 0; d < dim; ++d)
          {
            p2[d]   = size[d];
            reps[d] = subdivisions[d];
          }
        dealii::GridGenerator::subdivided_hyper_rectangle(
          coarse, reps, dealii::Point<dim>(), p2, true);
        // subdivided_hyper_rectangle colours the cells too: material 0 everywhere.
        for (const auto &cell : coarse.active_cell_iterators())
          cell->set_material_id(0);
      }

    private:
      std::string               size_text         = "1, 1, 1";
      std::string               subdivisions_text = "1, 1, 4";
      std::vector<double>       size;
      std::vector<unsigned int> subdivisions;
    };
  } // namespace

  namespace generators
  {
    MeshType
    box()
    {
      return {"box",
              "box: boundary ids 0/1 at x min/max, 2/3 at y min/max, 4/5 at z min/max "
              "(axisymmetric: 0/1 at r min/max, 2/3 at z min/max).",
              [] { return std::make_unique<Box>(); }};
    }
  } // namespace generators
} // namespace thrombosim::mesh
