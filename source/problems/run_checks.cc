/**
 * @file
 * The checks of a run's parameters against its mesh (problems/run_checks.h).
 */

#include <deal.II/base/mpi.h>

#include <thrombosim/base/exceptions.h>
#include <thrombosim/problems/run_checks.h>

#include <set>
#include <string>
#include <vector>

namespace thrombosim
{
  using namespace dealii;

  namespace
  {
    /** The boundary ids of the boundary conditions and of Output/Boundary reports. */
    template <int dim>
    void
    check_boundary_ids(const Parameters                                &par,
                       const parallel::distributed::Triangulation<dim> &tria,
                       const BoundaryConditions<dim>                   &bcs)
    {
      const MPI_Comm                               mpi   = tria.get_communicator();
      std::vector<types::boundary_id>              local = tria.get_boundary_ids();
      std::vector<std::vector<types::boundary_id>> all   = Utilities::MPI::all_gather(mpi, local);
      std::set<types::boundary_id>                 ids;
      for (const auto &v : all)
        ids.insert(v.begin(), v.end());
      bcs.check_boundary_ids(ids, !par.mesh.solid_regions.empty());
      for (const unsigned int id : par.output.boundary_reports)
        {
          if (!par.mesh.solid_regions.empty() && id == par.mesh.interface_id)
            throw InputError("Output/Boundary reports: " + std::to_string(id) +
                             " is the mixture/solid interface (Mesh/Interface id), which is "
                             "inside the mesh; only outer boundaries can be reported");
          if (!ids.count(id))
            throw InputError("Output/Boundary reports: the mesh has no boundary id " +
                             std::to_string(id));
        }
    }



    /** Every solid region must name cells of the mesh. */
    template <int dim>
    void
    check_solid_regions(const Parameters                                &par,
                        const parallel::distributed::Triangulation<dim> &tria)
    {
      const MPI_Comm               mpi = tria.get_communicator();
      std::set<types::material_id> materials;
      for (const auto &cell : tria.active_cell_iterators())
        if (cell->is_locally_owned())
          materials.insert(cell->material_id());
      std::set<types::material_id> all_materials;
      for (const auto &v : Utilities::MPI::all_gather(
             mpi, std::vector<types::material_id>(materials.begin(), materials.end())))
        all_materials.insert(v.begin(), v.end());
      for (const unsigned int id : par.mesh.solid_regions)
        if (!all_materials.count(id))
          {
            std::string present;
            for (const auto m : all_materials)
              present += " " + std::to_string(m);
            throw InputError("Mesh/Solid regions: no cell has material id " + std::to_string(id) +
                             " (ids present:" + present + ")");
          }
    }
  } // namespace



  template <int dim>
  void
  check_run_against_mesh(const Parameters                                &par,
                         const parallel::distributed::Triangulation<dim> &tria,
                         const BoundaryConditions<dim>                   &bcs)
  {
    check_boundary_ids(par, tria, bcs);
    check_solid_regions(par, tria);
    // mu = 0 is allowed (a fibre-only material at a point, or lambda alone in confined
    // compression); with lambda = 0 too and no fibres the mixture's solid has no stiffness at
    // all and every displacement mode is free.
    if (par.material.mu == 0. && par.material.lambda == 0. && !par.thrombus.fibres)
      throw InputError("Material/Ground substance: mu = lambda = 0 without fibres "
                       "(Thrombus/Fibres = false) leaves the mixture's solid without stiffness "
                       "(the displacement problem is singular); give mu or lambda a positive "
                       "value, or evaluate the material at a prescribed F with thrombosim point");
  }

  template void
  check_run_against_mesh(const Parameters &,
                         const parallel::distributed::Triangulation<2> &,
                         const BoundaryConditions<2> &);
  template void
  check_run_against_mesh(const Parameters &,
                         const parallel::distributed::Triangulation<3> &,
                         const BoundaryConditions<3> &);
} // namespace thrombosim
