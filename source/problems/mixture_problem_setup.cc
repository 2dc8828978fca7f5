/**
 * @file
 * The mixture problem's set-up (problems/mixture_problem.h): the mesh and its checks against
 * the parameters, the spaces and the matrix pattern, the initial state, and the state changes a
 * stage makes at its start.
 */

#include <deal.II/base/function.h>
#include <deal.II/base/mpi.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/hp/fe_values.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/sparsity_tools.h>
#include <deal.II/numerics/vector_tools.h>

#include <thrombosim/base/exceptions.h>
#include <thrombosim/base/text.h>
#include <thrombosim/base/time_loop.h>
#include <thrombosim/io/material_parameters.h>
#include <thrombosim/problems/meshes.h>
#include <thrombosim/problems/mixture_problem.h>

#include <array>
#include <cmath>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace thrombosim
{
  using namespace dealii;

  namespace
  {
    /** The spaces of the Finite element section, the solid regions and the wall's element. */
    template <int dim>
    typename Discretisation<dim>::Spaces
    spaces_of(const Parameters &par)
    {
      typename Discretisation<dim>::Spaces s;
      s.degree_u      = par.fe.degree_u;
      s.degree_p      = par.fe.degree_p;
      s.degree_c      = par.fe.degree_c;
      s.solid_regions = par.mesh.solid_regions;
      s.three_field_wall =
        par.solid_region.formulation == Parameters::SolidRegion::Formulation::three_field;
      return s;
    }
  } // namespace

  template <int dim>
  void
  MixtureProblem<dim>::check_boundary_ids() const
  {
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
    // Every solid region must name cells of the mesh.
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



  template <int dim>
  void
  MixtureProblem<dim>::setup()
  {
    // The time settings are checked here, so that `thrombosim check` refuses what `run` would
    // (the stepper's order of steps, the step-count guard), and before any file is written.
    TimeLoop(loop_settings()).check_step_count(); // its stepper refuses steps out of order
    make_mesh<dim>(par, tria);
    check_boundary_ids();
    // mu = 0 is allowed (a fibre-only material at a point, or lambda alone in confined
    // compression); with lambda = 0 too and no fibres the mixture's solid has no stiffness at
    // all and every displacement mode is free.
    if (par.material.mu == 0. && par.material.lambda == 0. && !par.thrombus.fibres)
      throw InputError("Material/Ground substance: mu = lambda = 0 without fibres "
                       "(Thrombus/Fibres = false) leaves the mixture's solid without stiffness "
                       "(the displacement problem is singular); give mu or lambda a positive "
                       "value, or evaluate the material at a prescribed F with thrombosim point");
    disc.distribute(spaces_of<dim>(par));
    {
      // The fields of the unknowns, for a field-split preconditioner.
      FieldLayout layout;
      layout.owned          = disc.owned;
      layout.n_fields       = disc.n_fields;
      layout.field_of_owned = disc.field_of_owned;
      layout.dim            = dim;
      layout.higher_order_u = par.fe.degree_u > 1;
      std::vector<types::global_dof_index> dofs;
      std::set<types::global_dof_index>    seen;  // nodes listed, by their first component
      const FE_Q<dim>                      q1(1); // the p-multigrid's coarse space
      for (const auto &cell : disc.dof_handler.active_cell_iterators())
        if (cell->is_locally_owned())
          {
            dofs.resize(cell->get_fe().n_dofs_per_cell());
            cell->get_dof_indices(dofs);
            // The u unknowns of one node: the same shape function of the scalar element in
            // each component.
            std::map<unsigned int, std::array<types::global_dof_index, dim>> node;
            for (unsigned int i = 0; i < dofs.size(); ++i)
              {
                const auto [c, shape] = cell->get_fe().system_to_component_index(i);
                if (c < dim && disc.owned.is_element(dofs[i]))
                  node[shape][c] = dofs[i];
              }
            const auto &fe       = cell->get_fe();
            const auto &unit_pts = fe.base_element(0).get_unit_support_points();
            for (const auto &[shape, d] : node)
              if (seen.insert(d[0]).second)
                {
                  for (unsigned int c = 0; c < dim; ++c)
                    layout.u_by_node.push_back(disc.owned.index_within_set(d[c]));
                  const Point<dim> x =
                    disc.mapping[0].transform_unit_to_real_cell(cell, unit_pts[shape]);
                  for (unsigned int c = 0; c < dim; ++c)
                    layout.u_node_points.push_back(x[c]);
                  if (par.fe.degree_u < 2)
                    continue;
                  // The node's Q1 interpolation weights (FE_Q numbers the vertices first, so
                  // Q1's shape v is the one of vertex v; at a vertex they are exactly 1 and 0).
                  layout.u_coarse_start.push_back(layout.u_coarse_weight.size());
                  for (unsigned int v = 0; v < GeometryInfo<dim>::vertices_per_cell; ++v)
                    {
                      const double w = q1.shape_value(v, unit_pts[shape]);
                      if (std::abs(w) < 1e-12)
                        continue;
                      layout.u_coarse_weight.push_back(w);
                      for (unsigned int c = 0; c < dim; ++c)
                        layout.u_coarse_dofs.push_back(dofs[fe.component_to_system_index(c, v)]);
                    }
                }
          }
      if (par.fe.degree_u >= 2)
        layout.u_coarse_start.push_back(layout.u_coarse_weight.size());
      linear_solver.set_layout(layout);
    }
    solution.reinit(disc.owned, mpi);
    solution_ghosted.reinit(disc.owned, disc.relevant, mpi);
    set_initial_state();

    // The sparsity pattern must hold every Dirichlet coupling that any constraint set makes.
    bcs.compute_dirichlet_targets(0.);
    bcs.make_constraints(false, solution_ghosted);
    DynamicSparsityPattern dsp(disc.relevant);
    DoFTools::make_sparsity_pattern(disc.dof_handler, dsp, bcs.constraints, true);
    SparsityTools::distribute_sparsity_pattern(dsp, disc.owned, mpi, disc.relevant);
    linear_solver.release(); // its factorisation refers to the old matrix
    jacobian.reinit(disc.owned, disc.owned, dsp, mpi);

    std::vector<double> c0;
    for (unsigned int k = 0; k < disc.n_solutes; ++k)
      c0.push_back(initial_concentration(k));
    assembler.setup_history(c0);
    set_time(0.);
    step_data.reaction_dt = 0.;
    commit_history(); // the storage terms of the initial state, region values included
    {
      std::set<types::material_id> local_ids;
      for (const auto &cell : disc.dof_handler.active_cell_iterators())
        if (cell->is_locally_owned() && !disc.is_solid(cell))
          local_ids.insert(cell->material_id());
      std::set<types::material_id> all_ids;
      for (const auto &v : Utilities::MPI::all_gather(
             mpi, std::vector<types::material_id>(local_ids.begin(), local_ids.end())))
        all_ids.insert(v.begin(), v.end());
      mixture_ids.assign(all_ids.begin(), all_ids.end());
    }
    {
      hp::FEValues<dim> fv(disc.mapping,
                           disc.fe,
                           disc.quadrature,
                           update_quadrature_points | update_JxW_values);
      double            volume = 0.;
      for (const auto &cell : disc.dof_handler.active_cell_iterators())
        if (cell->is_locally_owned())
          {
            fv.reinit(cell);
            const auto &v = fv.get_present_fe_values();
            for (unsigned int q = 0; q < v.n_quadrature_points; ++q)
              volume += v.JxW(q) * disc.weight(v.quadrature_point(q));
          }
      summary.reference_volume = Utilities::MPI::sum(volume, mpi);
    }
    summary.n_dofs  = disc.dof_handler.n_dofs();
    summary.n_cells = tria.n_global_active_cells();
    reports = std::make_unique<Reports<dim>>(disc, assembler, material, par, mixture_ids, summary);
    checkpoints = std::make_unique<Checkpoints<dim>>(disc, assembler, par, prm_text);
  }



  template <int dim>
  void
  MixtureProblem<dim>::set_initial_state()
  {
    // Initial state: u = 0, c = the initial concentrations, and p-tilde such that the fluid
    // pressure p = p-tilde + R theta Phi sum c is zero.
    {
      std::vector<double> initial(disc.n_components, 0.);
      for (unsigned int k = 0; k < disc.n_solutes; ++k)
        {
          initial[dim + 1 + k] = initial_concentration(k);
          initial[dim] -= material.transport().R_theta_Phi * initial_concentration(k);
        }
      VectorTools::interpolate(disc.mapping,
                               disc.dof_handler,
                               Functions::ConstantFunction<dim>(initial),
                               solution);
      // Per-region initial concentrations (and the matching p-tilde), cell by cell; a dof shared
      // by several cells of the region is corrected once.
      std::vector<types::global_dof_index>                       dofs;
      std::set<std::pair<types::global_dof_index, unsigned int>> corrected;
      for (unsigned int k = 0; k < disc.n_solutes; ++k)
        for (const auto &[id, value] : set_by_stage(k) ?
                                         std::vector<std::pair<unsigned int, double>>() :
                                         par.solutes.list[k].initial_by_region)
          for (const auto &cell : disc.dof_handler.active_cell_iterators())
            if (cell->is_locally_owned() && cell->material_id() == id && !disc.is_solid(cell))
              {
                const auto &cfe = cell->get_fe();
                dofs.resize(cfe.n_dofs_per_cell());
                cell->get_dof_indices(dofs);
                for (unsigned int i = 0; i < dofs.size(); ++i)
                  if (disc.owned.is_element(dofs[i]))
                    {
                      const unsigned int c = cfe.system_to_component_index(i).first;
                      if (c == dim + 1 + k)
                        solution[dofs[i]] = value;
                      else if (c == dim && corrected.insert({dofs[i], k}).second)
                        solution[dofs[i]] =
                          double(solution[dofs[i]]) -
                          material.transport().R_theta_Phi * (value - par.solutes.list[k].initial);
                    }
              }
      solution.compress(VectorOperation::insert);
      solution_ghosted = solution;
    }
  }



  template <int dim>
  bool
  MixtureProblem<dim>::set_by_stage(const unsigned int k) const
  {
    for (const Parameters::Stage &st : par.stages)
      for (const std::string &name : st.set_solutes)
        if (name == par.solutes.list[k].name)
          return true;
    return false;
  }



  template <int dim>
  double
  MixtureProblem<dim>::initial_concentration(const unsigned int k) const
  {
    return set_by_stage(k) ? 0. : par.solutes.list[k].initial;
  }



  template <int dim>
  void
  MixtureProblem<dim>::start_stage(const Parameters::Stage &stage)
  {
    log_line("stage " + stage.name + " from t = " + scientific(step_data.time) + " s");
    if (stage.set_solutes.empty())
      return;
    // Each solute the stage sets goes from 0 to its initial (or region) concentration in the
    // mixture cells, at constant fluid pressure p = p-tilde + R theta Phi sum c.
    std::vector<types::global_dof_index> dofs;
    std::set<types::global_dof_index>    done;
    for (const std::string &name : stage.set_solutes)
      {
        const unsigned int k   = bcs.solute_index(name);
        const auto        &sol = par.solutes.list[k];
        done.clear();
        for (const auto &cell : disc.dof_handler.active_cell_iterators())
          if (cell->is_locally_owned() && !disc.is_solid(cell))
            {
              double value = sol.initial;
              for (const auto &[id, v] : sol.initial_by_region)
                if (cell->material_id() == id)
                  value = v;
              const auto &cfe = cell->get_fe();
              dofs.resize(cfe.n_dofs_per_cell());
              cell->get_dof_indices(dofs);
              for (unsigned int i = 0; i < dofs.size(); ++i)
                if (disc.owned.is_element(dofs[i]) && done.insert(dofs[i]).second)
                  {
                    const unsigned int c = cfe.system_to_component_index(i).first;
                    if (c == dim + 1 + k)
                      solution[dofs[i]] = value;
                    else if (c == dim)
                      // Written, not added: mixing add and set on a Trilinos vector makes a
                      // rank assemble (collectively) when the mode switches: a deadlock.
                      solution[dofs[i]] =
                        double(solution[dofs[i]]) - material.transport().R_theta_Phi * value;
                  }
            }
      }
    solution.compress(VectorOperation::insert);
    solution_ghosted = solution;
    // The storage terms of the new state: the step after it sees no jump.
    commit_history();
  }



  template class MixtureProblem<2>;
  template class MixtureProblem<3>;
} // namespace thrombosim
