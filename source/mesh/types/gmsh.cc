/**
 * @file
 * Mesh/Type = gmsh: the mesh of a Gmsh file (Mesh/File), its physical tags the boundary and
 * material ids. A damaged file is refused with its name and line, or the vertex or cell at
 * fault, before deal.II could crash on it.
 */

#include <deal.II/grid/grid_in.h>

#include <thrombosim/base/exceptions.h>
#include <thrombosim/base/parameter_visitor.h>
#include <thrombosim/base/text.h>
#include <thrombosim/mesh/mesh_type.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

namespace thrombosim::mesh
{
  namespace
  {
    using namespace dealii;

    /**
     * The counts a Gmsh file declares for its nodes and elements must be non-negative integers
     * that the file could hold (each entry takes at least two bytes): GridIn::read_msh would
     * otherwise try to allocate what a count like -1 (read as 2^32 - 1) says, and die of it.
     */
    void
    check_gmsh_counts(const std::string &file)
    {
      std::ifstream in(file, std::ios::binary | std::ios::ate);
      const auto    bytes = static_cast<long long>(in.tellg());
      in.seekg(0);
      std::string  line;
      unsigned int line_no = 0;
      while (std::getline(in, line))
        {
          ++line_no;
          if (!line.empty() && line.back() == '\r')
            line.pop_back();
          if (line != "$Nodes" && line != "$Elements")
            continue;
          const std::string section = line;
          if (!std::getline(in, line))
            break;
          ++line_no;
          // Gmsh 2: the count; Gmsh 4: blocks, count, smallest and largest tag (tags may be
          // sparse: only their form is checked).
          std::istringstream words(line);
          unsigned int       k = 0;
          for (std::string w; words >> w; ++k)
            {
              const bool digits = !w.empty() && w.size() <= 18 &&
                                  w.find_first_not_of("0123456789") == std::string::npos;
              if (!digits || (k < 2 && std::stoll(w) > bytes / 2))
                throw InputError("Mesh/File: '" + file + "' line " + std::to_string(line_no) +
                                 ": the " + section.substr(1) + " section declares '" + w +
                                 "', not a count the file (" + std::to_string(bytes) +
                                 " bytes) can hold");
            }
        }
    }

    /**
     * Coordinates that are not finite, or so large that lengths and volumes overflow, would
     * reach the partitioner and the constraints as NaN (a crash there, not a message): refuse
     * them, naming the vertex; so too a cell of no volume.
     */
    template <int dim>
    void
    check_geometry(const std::string &file, const Triangulation<dim> &coarse)
    {
      const auto &vertices = coarse.get_vertices();
      for (unsigned int i = 0; i < vertices.size(); ++i)
        for (unsigned int d = 0; d < dim; ++d)
          if (!std::isfinite(vertices[i][d]) || std::abs(vertices[i][d]) > 1e30)
            throw InputError("Mesh/File: '" + file + "': vertex " + std::to_string(i + 1) +
                             " has the coordinate " + scientific(vertices[i][d]) +
                             " (not finite, or beyond 1e30 mm)");
      for (const auto &cell : coarse.active_cell_iterators())
        {
          const double v = cell->measure();
          if (!std::isfinite(v) || !(v > 0.))
            throw InputError("Mesh/File: '" + file + "': the cell at " +
                             std::to_string(cell->center()[0]) + ", " +
                             std::to_string(cell->center()[1]) + " has the volume " +
                             scientific(v) + " (inverted or degenerate)");
        }
    }

    class Gmsh final : public GeneratorFor<Gmsh>
    {
    public:
      void
      parameters(ParameterVisitor &v) override
      {
        v.text("File",
               file,
               "Gmsh .msh file (Type = gmsh); physical tags become boundary and material ids. "
               "A relative path is relative to the folder of the parameter file.");
      }

      void
      check(const bool) const override
      {
        if (file.empty())
          throw InputError("Mesh/File: Type = gmsh needs a file name");
      }

      double
      coarse_cells(const unsigned int) const override
      {
        return 0.; // known once read: make_mesh counts the cells read
      }

      std::set<unsigned int>
      boundary_ids(const unsigned int) const override
      {
        return {}; // the file's physical tags
      }

      template <int dim>
      void
      make(Triangulation<dim> &coarse) const
      {
        std::ifstream in(file);
        if (!in)
          throw InputError("Mesh/File: cannot open Gmsh file '" + file + "'");
        check_gmsh_counts(file);
        GridIn<dim> grid_in(coarse);
        try
          {
            grid_in.read_msh(in);
          }
        catch (const std::exception &e)
          {
            throw InputError("Mesh/File: '" + file + "' is not a readable " + std::to_string(dim) +
                             "D Gmsh mesh: " + exception_summary(e.what()));
          }
        check_geometry(file, coarse);
      }

    private:
      std::string file;
    };
  } // namespace

  namespace generators
  {
    MeshType
    gmsh()
    {
      return {"gmsh",
              "gmsh (Mesh/File): the file's physical tags are the boundary and material ids.",
              [] { return std::make_unique<Gmsh>(); }};
    }
  } // namespace generators
} // namespace thrombosim::mesh
