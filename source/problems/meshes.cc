/**
 * @file
 * The mesh of the selected Mesh/Type (mesh/mesh_type.h) with what every type shares: the
 * size check, distortion, region boxes, refinement (problems/meshes.h).
 */

#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/tria.h>

#include <thrombosim/base/exceptions.h>
#include <thrombosim/io/parameters.h>
#include <thrombosim/mesh/mesh_type.h>
#include <thrombosim/problems/meshes.h>

#include <cmath>
#include <iomanip>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <unistd.h>
#include <vector>

namespace thrombosim
{
  using namespace dealii;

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



  namespace
  {
    /**
     * A generator whose mesh has other boundary ids than it declares is a programming error
     * (the help and the checks of the boundary conditions would be wrong): refuse it.
     */
    template <int dim>
    void
    check_declared_ids(const std::string            &type,
                       const std::set<unsigned int> &declared,
                       const Triangulation<dim>     &coarse)
    {
      if (declared.empty())
        return;
      const std::vector<types::boundary_id> built = coarse.get_boundary_ids();
      if (std::set<unsigned int>(built.begin(), built.end()) != declared)
        {
          std::string ids;
          for (const auto id : built)
            ids += " " + std::to_string(id);
          throw std::logic_error("Mesh/Type = " + type + ": the mesh has the boundary ids" + ids +
                                 ", not those its type declares");
        }
    }
  } // namespace



  template <int dim>
  void
  make_mesh(const Parameters &par, parallel::distributed::Triangulation<dim> &tria)
  {
    const auto &m = par.mesh;
    if (!m.generator)
      throw std::logic_error("make_mesh: Parameters::Mesh without a generator (not parsed)");
    Triangulation<dim>     coarse;
    const mesh::Generator &generator = *m.generator;
    const double           estimate  = generator.coarse_cells(dim);
    if (estimate > 0.)
      check_problem_size(par, estimate);
    generator.build(coarse);
    if (!(estimate > 0.))
      check_problem_size(par, coarse.n_active_cells());
    check_declared_ids(m.type, generator.boundary_ids(dim), coarse);
    if (m.distortion > 0.)
      GridTools::distort_random(m.distortion, coarse, true, 12345u);
    if (par.axisymmetric)
      for (const auto &v : coarse.get_vertices())
        if (v[0] < -1e-12)
          throw InputError("Mesh: axisymmetric meshes need r = x >= 0; found a vertex at x = " +
                           std::to_string(v[0]));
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
    generator.attach_manifolds(tria);
    tria.refine_global(m.refinements);
  }

  template void
  make_mesh<2>(const Parameters &, parallel::distributed::Triangulation<2> &);
  template void
  make_mesh<3>(const Parameters &, parallel::distributed::Triangulation<3> &);
} // namespace thrombosim
