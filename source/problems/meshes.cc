/**
 * @file
 * The meshes of the built-in Mesh/Type values and Gmsh input (problems/meshes.h).
 */

#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_in.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/manifold_lib.h>
#include <deal.II/grid/tria.h>

#include <thrombosim/base/exceptions.h>
#include <thrombosim/base/text.h>
#include <thrombosim/io/parameters.h>
#include <thrombosim/problems/meshes.h>
#include <thrombosim/problems/vessel_mesh.h>

#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <string>
#include <unistd.h>

namespace thrombosim
{
  using namespace dealii;

  namespace
  {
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

    problems::VesselMesh
    vessel_geometry(const Parameters::Mesh &m)
    {
      problems::VesselMesh g;
      g.thrombus_radius      = m.vessel.thrombus_radius;
      g.thrombus_half_length = m.vessel.thrombus_half_length;
      g.wall_thickness       = m.vessel.wall_thickness;
      g.wall_half_length     = m.vessel.wall_half_length;
      g.n_radial_thrombus    = m.vessel.n_radial_thrombus;
      g.n_radial_wall        = m.vessel.n_radial_wall;
      g.n_axial_thrombus     = m.vessel.n_axial_thrombus;
      g.n_axial_wall         = m.vessel.n_axial_wall;
      g.grading              = m.vessel.grading;
      g.check();
      return g;
    }

    /** The coarse cells a built-in Mesh/Type makes, before building it (0: not known). */
    double
    coarse_cells(const Parameters::Mesh &m, const unsigned int dim)
    {
      if (m.type == "box")
        {
          double n = 1.;
          for (const unsigned int s : m.box_subdivisions)
            n *= s;
          return n;
        }
      if (m.type == "annulus")
        return double(m.radial_cells) * m.axial_cells;
      if (m.type == "quarter annulus")
        return 2. * m.radial_cells * m.radial_cells * m.axial_cells;
      if (m.type == "quarter cylinder")
        return 3. * m.radial_cells * m.radial_cells * m.axial_cells;
      if (m.type == "vessel")
        {
          const auto  &v    = m.vessel;
          const double axes = double(v.n_axial_thrombus) + v.n_axial_wall;
          if (dim == 2)
            return double(v.n_radial_thrombus) * v.n_axial_thrombus + v.n_radial_wall * axes;
          return (1.5 * v.n_radial_thrombus * v.n_radial_thrombus) * v.n_axial_thrombus +
                 4. * v.n_radial_thrombus * v.n_radial_wall * axes;
        }
      return 0.;
    }
  } // namespace



  void
  check_problem_size(const Parameters &par, const double n_coarse)
  {
    const unsigned int dim     = par.dim();
    const double       n_cells = n_coarse * std::pow(2., double(dim * par.mesh.refinements));
    const unsigned int N       = par.solutes.list.size();
    const auto         power   = [&](const unsigned int k) { return std::pow(double(k), dim); };
    const double       n_dofs  = n_cells * (dim * power(par.fe.degree_u) + power(par.fe.degree_p) +
                                     N * power(par.fe.degree_c));
    // Matrix entries per row: the neighbourhood of a dof, times the components; the matrix,
    // its direct factorisation and their indices about six times its values.
    const double n_components = dim + 1. + N;
    const double row          = std::pow(2. * par.fe.degree_u + 1., double(dim)) * n_components;
    const double points       = n_cells * power(par.fe.degree_u + 1);
    const double bytes =
      n_dofs * row * 8. * 6. + points * (1000. + (par.thrombus.fibres ? 8000. : 0.));
    const double memory = double(sysconf(_SC_PHYS_PAGES)) * double(sysconf(_SC_PAGE_SIZE));
    if (par.mesh.check_size && (bytes > 0.8 * memory || n_cells > 2e9))
      {
        std::ostringstream s;
        s << std::setprecision(3) << "Mesh: about " << n_cells << " cells and " << n_dofs
          << " dofs (Box subdivisions / cells and Global refinements = " << par.mesh.refinements
          << ") need about " << bytes / 1e9 << " GB; this machine has " << memory / 1e9
          << " GB (set Mesh/Check size = false to go on regardless)";
        throw InputError(s.str());
      }
  }



  template <int dim>
  void
  make_mesh(const Parameters &par, parallel::distributed::Triangulation<dim> &tria)
  {
    Triangulation<dim> coarse;
    const auto        &m            = par.mesh;
    const bool         axisymmetric = par.axisymmetric;
    if (m.type != "gmsh")
      check_problem_size(par, coarse_cells(m, dim));
    if (m.type == "box")
      {
        Point<dim>                p2;
        std::vector<unsigned int> reps(dim);
        for (unsigned int d = 0; d < dim; ++d)
          {
            p2[d]   = m.box_size[d];
            reps[d] = m.box_subdivisions[d];
          }
        GridGenerator::subdivided_hyper_rectangle(coarse, reps, Point<dim>(), p2, true);
      }
    else if (m.type == "annulus")
      {
        Point<dim> p1, p2;
        p1[0] = m.inner_radius;
        p2[0] = m.outer_radius;
        p2[1] = m.length;
        GridGenerator::subdivided_hyper_rectangle(
          coarse, {m.radial_cells, m.axial_cells}, p1, p2, true);
      }
    else if (m.type == "quarter annulus" || m.type == "quarter cylinder")
      {
        if constexpr (dim == 3)
          {
            Triangulation<2> base;
            if (m.type == "quarter annulus")
              {
                // A structured quarter ring: radial_cells x (2 radial_cells) cells.
                const unsigned int       nr = m.radial_cells, nt = 2 * m.radial_cells;
                std::vector<Point<2>>    vertices;
                std::vector<CellData<2>> cells;
                for (unsigned int j = 0; j <= nt; ++j)
                  for (unsigned int i = 0; i <= nr; ++i)
                    {
                      const double r = m.inner_radius + (m.outer_radius - m.inner_radius) * i / nr;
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
                base.create_triangulation(vertices, cells, SubCellData());
              }
            else
              {
                GridGenerator::quarter_hyper_ball(base, Point<2>(), m.outer_radius);
                base.refine_global(
                  static_cast<unsigned int>(std::round(std::log2(std::max(1u, m.radial_cells)))));
                Triangulation<2> flat;
                GridGenerator::flatten_triangulation(base, flat);
                base.clear();
                base.copy_triangulation(flat);
              }
            GridGenerator::extrude_triangulation(base, m.axial_cells + 1, m.length, coarse);
            // Boundary ids by geometry, independent of the generators' conventions.
            const double tol = 1e-8 * m.outer_radius;
            for (const auto &cell : coarse.active_cell_iterators())
              for (const auto f : cell->face_indices())
                if (cell->face(f)->at_boundary())
                  {
                    const Point<dim>   c  = cell->face(f)->center();
                    const double       r  = std::hypot(c[0], c[1]);
                    types::boundary_id id = 1;
                    if (std::abs(c[2]) < tol)
                      id = 4;
                    else if (std::abs(c[2] - m.length) < tol)
                      id = 5;
                    else if (std::abs(c[0]) < tol)
                      id = 2;
                    else if (std::abs(c[1]) < tol)
                      id = 3;
                    else if (r < 0.5 * (m.inner_radius + m.outer_radius))
                      id = 0;
                    cell->face(f)->set_boundary_id(id);
                    if (id == 0 || id == 1)
                      cell->face(f)->set_all_manifold_ids(1); // edges too
                  }
            coarse.set_manifold(1, CylindricalManifold<dim>(2));
          }
      }
    else if (m.type == "vessel")
      problems::make_vessel_mesh<dim>(vessel_geometry(m), coarse);
    else if (m.type == "gmsh")
      {
        std::ifstream in(m.file);
        if (!in)
          throw InputError("Mesh/File: cannot open Gmsh file '" + m.file + "'");
        check_gmsh_counts(m.file);
        GridIn<dim> grid_in(coarse);
        try
          {
            grid_in.read_msh(in);
          }
        catch (const std::exception &e)
          {
            throw InputError("Mesh/File: '" + m.file + "' is not a readable " +
                             std::to_string(dim) + "D Gmsh mesh: " + exception_summary(e.what()));
          }
      }
    if (m.type == "gmsh")
      {
        check_problem_size(par, coarse.n_active_cells());
        // Coordinates that are not finite, or so large that lengths and volumes overflow,
        // would reach the partitioner and the constraints as NaN (a crash there, not a
        // message): refuse them here, naming the vertex; so too a cell of no volume.
        const auto &vertices = coarse.get_vertices();
        for (unsigned int i = 0; i < vertices.size(); ++i)
          for (unsigned int d = 0; d < dim; ++d)
            if (!std::isfinite(vertices[i][d]) || std::abs(vertices[i][d]) > 1e30)
              throw InputError("Mesh/File: '" + m.file + "': vertex " + std::to_string(i + 1) +
                               " has the coordinate " + scientific(vertices[i][d]) +
                               " (not finite, or beyond 1e30 mm)");
        for (const auto &cell : coarse.active_cell_iterators())
          {
            const double v = cell->measure();
            if (!std::isfinite(v) || !(v > 0.))
              throw InputError("Mesh/File: '" + m.file + "': the cell at " +
                               std::to_string(cell->center()[0]) + ", " +
                               std::to_string(cell->center()[1]) + " has the volume " +
                               scientific(v) + " (inverted or degenerate)");
          }
      }
    if (m.distortion > 0.)
      GridTools::distort_random(m.distortion, coarse, true, 12345u);
    if (axisymmetric)
      for (const auto &v : coarse.get_vertices())
        if (v[0] < -1e-12)
          throw InputError("Mesh: axisymmetric meshes need r = x >= 0; found a vertex at x = " +
                           std::to_string(v[0]));
    // Built-in generators may colour cells (subdivided_hyper_rectangle does): start from
    // material id 0 everywhere; Gmsh meshes keep their physical tags.
    if (m.type != "gmsh" && m.type != "vessel")
      for (const auto &cell : coarse.active_cell_iterators())
        cell->set_material_id(0);
    for (const auto &box : m.region_boxes)
      for (const auto &cell : coarse.active_cell_iterators())
        {
          const Point<dim> c      = cell->center();
          bool             inside = true;
          for (unsigned int d = 0; d < dim; ++d)
            inside = inside && c[d] >= box.lo[d] && c[d] <= box.hi[d];
          if (inside)
            cell->set_material_id(box.id);
        }
    tria.copy_triangulation(coarse);
    if (m.type == "quarter annulus" || m.type == "quarter cylinder")
      tria.set_manifold(1, CylindricalManifold<dim>(2));
    if constexpr (dim == 3)
      if (m.type == "vessel")
        {
          // The curved faces follow the cylinders on refinement. The core-ring cells'
          // interiors are interpolated linearly (a transfinite interpolation, as on the serial
          // coarse mesh, cannot be initialised on the distributed copy in deal.II 9.4).
          tria.set_manifold(problems::vessel_ids::cylindrical_manifold,
                            CylindricalManifold<dim>(2));
          tria.reset_manifold(problems::vessel_ids::transfinite_manifold);
        }
    tria.refine_global(m.refinements);
  }

  template void
  make_mesh<2>(const Parameters &, parallel::distributed::Triangulation<2> &);
  template void
  make_mesh<3>(const Parameters &, parallel::distributed::Triangulation<3> &);
} // namespace thrombosim
