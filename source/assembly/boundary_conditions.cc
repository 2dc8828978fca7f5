/**
 * @file
 * The boundary conditions of a run at time t (assembly/boundary_conditions.h).
 */

#include <deal.II/base/function.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_values_extractors.h>
#include <deal.II/numerics/vector_tools.h>

#include <thrombosim/assembly/boundary_conditions.h>
#include <thrombosim/base/exceptions.h>
#include <thrombosim/base/load_curve.h>
#include <thrombosim/io/parameters.h>

#include <cmath>

namespace thrombosim
{
  using namespace dealii;

  bool
  FaceLoads::acts_on(const types::boundary_id b, const unsigned int n_solutes) const
  {
    if (pressure.count(b) || fluid_flux.count(b))
      return true;
    for (unsigned int k = 0; k < n_solutes; ++k)
      if (solute_flux.count({b, k}))
        return true;
    return false;
  }



  template <int dim>
  BoundaryConditions<dim>::BoundaryConditions(const Discretisation<dim> &disc,
                                              const Parameters          &par,
                                              const LoadCurveRegistry   &curves,
                                              const double               R_theta_Phi)
    : disc(disc)
    , par(par)
    , curves(curves)
    , R_theta_Phi(R_theta_Phi)
  {}



  template <int dim>
  FaceLoads
  BoundaryConditions<dim>::face_loads(const double time) const
  {
    FaceLoads l;
    for (const BoundaryEntry &e : par.bc.pressure)
      l.pressure[e.boundary_id] += e.value * curves.get(e.curve).value(time);
    for (const BoundaryEntry &e : par.bc.fluid_flux)
      l.fluid_flux[e.boundary_id] += e.value * curves.get(e.curve).value(time);
    for (const BoundaryEntry &e : par.bc.solute_flux)
      l.solute_flux[{e.boundary_id, solute_index(e.component)}] +=
        e.value * curves.get(e.curve).value(time);
    return l;
  }



  template <int dim>
  void
  BoundaryConditions<dim>::compute_dirichlet_targets(const double t)
  {
    dirichlet_targets.clear();
    const unsigned int               n_components = disc.n_components;
    const unsigned int               n_solutes    = disc.n_solutes;
    const FEValuesExtractors::Scalar pressure(dim);
    auto                             component_of = [&](const std::string &c) -> unsigned int {
      if (disc.axisymmetric)
        return c == "r" ? 0 : 1;
      return c == "x" ? 0 : (c == "y" ? 1 : 2);
    };
    for (const BoundaryEntry &e : par.bc.displacement)
      {
        ComponentMask mask(n_components, false);
        mask.set(component_of(e.component), true);
        const double v = e.value * curves.get(e.curve).value(t);
        for (const auto dof : boundary_dofs(e.boundary_id, mask))
          dirichlet_targets[dof] = v;
      }
    // A prescribed fluid pressure p is continuous with a bath holding the boundary's
    // concentrations c*: p-tilde = p - R theta Phi sum c* (MODEL.md section 7).
    for (const BoundaryEntry &e : par.bc.fluid_pressure)
      {
        double v = e.value * curves.get(e.curve).value(t);
        for (unsigned int k = 0; k < n_solutes; ++k)
          v -= R_theta_Phi * bath_concentration(k, e.boundary_id, t);
        for (const auto dof : boundary_dofs(e.boundary_id, disc.fe.component_mask(pressure)))
          dirichlet_targets[dof] = v;
      }
    // Prescribed concentrations; a load curve at 0 switches the condition off (no flux).
    for (const BoundaryEntry &e : par.bc.concentration)
      {
        const double f = curves.get(e.curve).value(t);
        if (f == 0.)
          continue;
        if (!disc.solid_ids.empty() && e.boundary_id == par.mesh.interface_id)
          {
            // On the mixture/solid interface: the mixture side's face dofs of the solute.
            const unsigned int                   c = dim + 1 + solute_index(e.component);
            std::vector<types::global_dof_index> fdofs;
            for (const auto &cell : disc.dof_handler.active_cell_iterators())
              if (!cell->is_artificial() && !disc.is_solid(cell))
                for (const auto face : cell->face_indices())
                  if (!cell->at_boundary(face) &&
                      disc.solid_ids.count(cell->neighbor(face)->material_id()))
                    {
                      const auto &cfe = cell->get_fe();
                      fdofs.resize(cfe.n_dofs_per_face());
                      cell->face(face)->get_dof_indices(fdofs, cell->active_fe_index());
                      for (unsigned int i = 0; i < fdofs.size(); ++i)
                        if (cfe.face_system_to_component_index(i).first == c)
                          dirichlet_targets[fdofs[i]] = e.value * f;
                    }
            continue;
          }
        ComponentMask mask(n_components, false);
        mask.set(dim + 1 + solute_index(e.component), true);
        for (const auto dof : boundary_dofs(e.boundary_id, mask))
          dirichlet_targets[dof] = e.value * f;
      }
    // Solutes held fixed: every dof of the field.
    {
      std::vector<types::global_dof_index> dofs;
      for (const auto &cell : disc.dof_handler.active_cell_iterators())
        if (!cell->is_artificial())
          {
            const auto &cfe = cell->get_fe();
            dofs.resize(cfe.n_dofs_per_cell());
            cell->get_dof_indices(dofs);
            for (unsigned int i = 0; i < dofs.size(); ++i)
              {
                const unsigned int c = cfe.system_to_component_index(i).first;
                if (c > dim && par.solutes.list[c - dim - 1].held_fixed)
                  dirichlet_targets[dofs[i]] = par.solutes.list[c - dim - 1].initial;
              }
          }
    }
    if (disc.axisymmetric)
      {
        // u_r = 0 on the symmetry axis r = 0.
        const double                         tol = 1e-10 * std::max(1., par.mesh.outer_radius);
        std::vector<types::global_dof_index> dofs;
        for (const auto &cell : disc.dof_handler.active_cell_iterators())
          if (!cell->is_artificial())
            for (const auto f : cell->face_indices())
              if (cell->face(f)->at_boundary())
                {
                  bool on_axis = true;
                  for (const auto v : cell->face(f)->vertex_indices())
                    on_axis = on_axis && std::abs(cell->face(f)->vertex(v)[0]) < tol;
                  if (!on_axis)
                    continue;
                  const auto &cfe = cell->get_fe();
                  dofs.resize(cfe.n_dofs_per_face());
                  cell->face(f)->get_dof_indices(dofs, cell->active_fe_index());
                  for (unsigned int i = 0; i < dofs.size(); ++i)
                    if (cfe.face_system_to_component_index(i).first == 0)
                      dirichlet_targets[dofs[i]] = 0.;
                }
      }
  }

  template <int dim>
  const std::vector<types::global_dof_index> &
  BoundaryConditions<dim>::boundary_dofs(const types::boundary_id id, const ComponentMask &mask)
  {
    std::vector<bool> selected(mask.size());
    for (unsigned int c = 0; c < mask.size(); ++c)
      selected[c] = mask[c];
    auto it = boundary_dof_cache.find({id, selected});
    if (it == boundary_dof_cache.end())
      {
        // The dofs that interpolate_boundary_values sets: with a constant function each gets
        // the constant, so the list is all that depends on the mesh.
        std::map<types::global_dof_index, double> values;
        VectorTools::interpolate_boundary_values(disc.mapping,
                                                 disc.dof_handler,
                                                 id,
                                                 Functions::ConstantFunction<dim>(1., mask.size()),
                                                 values,
                                                 mask);
        std::vector<types::global_dof_index> dofs;
        dofs.reserve(values.size());
        for (const auto &entry : values)
          dofs.push_back(entry.first);
        it = boundary_dof_cache.emplace(std::make_pair(id, selected), std::move(dofs)).first;
      }
    return it->second;
  }

  template <int dim>
  unsigned int
  BoundaryConditions<dim>::solute_index(const std::string &name) const
  {
    for (unsigned int k = 0; k < disc.n_solutes; ++k)
      if (par.solutes.list[k].name == name)
        return k;
    throw InputError("unknown solute '" + name + "'");
  }

  template <int dim>
  double
  BoundaryConditions<dim>::bath_concentration(const unsigned int       k,
                                              const types::boundary_id b,
                                              const double             t) const
  {
    const auto &sol = par.solutes.list[k];
    if (sol.held_fixed)
      return sol.initial;
    for (const BoundaryEntry &e : par.bc.concentration)
      if (e.boundary_id == b && e.component == sol.name)
        return e.value * curves.get(e.curve).value(t);
    return 0.;
  }

  template <int dim>
  void
  BoundaryConditions<dim>::make_constraints(const bool                           homogeneous,
                                            const TrilinosWrappers::MPI::Vector &state)
  {
    constraints.clear();
    constraints.reinit(disc.relevant);
    DoFTools::make_hanging_node_constraints(disc.dof_handler, constraints);
    for (const auto &[dof, target] : dirichlet_targets)
      if (disc.relevant.is_element(dof) && !constraints.is_constrained(dof))
        {
          constraints.add_line(dof);
          if (!homogeneous)
            constraints.set_inhomogeneity(dof, target - state[dof]);
        }
    constraints.close();
  }

  template class BoundaryConditions<2>;
  template class BoundaryConditions<3>;
} // namespace thrombosim
