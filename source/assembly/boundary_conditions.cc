/**
 * @file
 * The boundary conditions of a run at time t (assembly/boundary_conditions.h): the framework
 * over the registered kinds.
 */

#include <deal.II/base/function.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/numerics/vector_tools.h>

#include <thrombosim/assembly/boundary_conditions.h>
#include <thrombosim/base/exceptions.h>
#include <thrombosim/base/load_curve.h>
#include <thrombosim/base/text.h>

#include <algorithm>
#include <cmath>

namespace thrombosim
{
  using namespace dealii;

  bool
  FaceLoads::acts_on(const types::boundary_id b) const
  {
    for (const auto &loads : by_kind)
      if (loads.count(b))
        return true;
    return false;
  }



  template <int dim>
  BoundaryConditions<dim>::BoundaryConditions(const Discretisation<dim>       &disc,
                                              const BoundaryConditionSettings &settings,
                                              const BoundaryContext           &context,
                                              const LoadCurveRegistry         &curves,
                                              const double                     R_theta_Phi)
    : disc(disc)
    , context(context)
    , R_theta_Phi(R_theta_Phi)
    , settings(settings)
    , curves(curves)
  {
    for (const BoundaryConditionType &type : boundary_condition_types())
      {
        std::unique_ptr<BoundaryCondition<dim>> kind;
        if constexpr (dim == 2)
          kind = type.create_2d();
        else
          kind = type.create_3d();
        kind_list.emplace_back(std::move(kind));
      }
  }



  template <int dim>
  void
  BoundaryConditions<dim>::check_curves_and_components() const
  {
    const std::string              allowed = disc.axisymmetric ? "r z" : "x y z";
    const std::vector<std::string> ok      = words(allowed);
    for (const BoundaryConditionType &type : boundary_condition_types())
      for (const BoundaryEntry &e : settings.of(type.name))
        {
          const std::string where = "Boundary conditions/" + type.name + ": entry '" + e.text + "'";
          if (!curves.has(e.curve))
            throw InputError(where + " uses load curve '" + e.curve +
                             "', which 'Load curves/Curves' does not define");
          if (type.component == BoundaryComponent::direction &&
              ok.end() == std::find(ok.begin(), ok.end(), e.component))
            throw InputError(where + ": component '" + e.component + "' of boundary " +
                             std::to_string(e.boundary_id) + " is not one of: " + allowed);
        }
  }



  template <int dim>
  void
  BoundaryConditions<dim>::check_boundary_ids(const std::set<types::boundary_id> &mesh_ids,
                                              const bool with_interface) const
  {
    for (const BoundaryConditionType &type : boundary_condition_types())
      for (const BoundaryEntry &e : settings.of(type.name))
        {
          if (mesh_ids.count(e.boundary_id) ||
              (with_interface && type.on_interface && e.boundary_id == context.interface_id))
            continue;
          std::string present;
          for (const auto id : mesh_ids)
            present += " " + std::to_string(id);
          if (with_interface && type.on_interface)
            present += " " + std::to_string(context.interface_id) + " (the interface)";
          throw InputError("Boundary conditions/" + type.name + ": entry '" + e.text +
                           "': the mesh has no boundary id " + std::to_string(e.boundary_id) +
                           " (ids present:" + present + ")");
        }
  }



  template <int dim>
  unsigned int
  BoundaryConditions<dim>::slot(const BoundaryConditionType &type, const BoundaryEntry &e) const
  {
    switch (type.component)
      {
        case BoundaryComponent::direction:
          return direction_index(e.component);
        case BoundaryComponent::solute:
          return solute_index(e.component);
        default:
          return 0;
      }
  }



  template <int dim>
  double
  BoundaryConditions<dim>::value(const BoundaryEntry &e, const double t) const
  {
    return e.value * curves.get(e.curve).value(t);
  }



  template <int dim>
  double
  BoundaryConditions<dim>::curve_value(const BoundaryEntry &e, const double t) const
  {
    return curves.get(e.curve).value(t);
  }



  template <int dim>
  FaceLoads
  BoundaryConditions<dim>::face_loads(const double time) const
  {
    const auto &types = boundary_condition_types();
    FaceLoads   l;
    l.by_kind.resize(types.size());
    for (unsigned int k = 0; k < types.size(); ++k)
      if (kind_list[k]->has_face_term())
        for (const BoundaryEntry &e : settings.of(types[k].name))
          l.by_kind[k][e.boundary_id][slot(types[k], e)] += value(e, time);
    return l;
  }



  template <int dim>
  void
  BoundaryConditions<dim>::compute_dirichlet_targets(const double t)
  {
    dirichlet_targets.clear();
    const auto &types = boundary_condition_types();
    for (unsigned int k = 0; k < types.size(); ++k)
      for (const BoundaryEntry &e : settings.of(types[k].name))
        kind_list[k]->dirichlet_targets(*this, e, t, dirichlet_targets);
    add_fixed_solutes_and_axis();
  }



  template <int dim>
  void
  BoundaryConditions<dim>::add_fixed_solutes_and_axis()
  {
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
                if (c > dim && context.solutes[c - dim - 1].held_fixed)
                  dirichlet_targets[dofs[i]] = context.solutes[c - dim - 1].initial;
              }
          }
    }
    if (disc.axisymmetric)
      {
        // u_r = 0 on the symmetry axis r = 0.
        const double                         tol = 1e-10 * std::max(1., context.axis_scale);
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
  unsigned int
  BoundaryConditions<dim>::direction_index(const std::string &c) const
  {
    if (disc.axisymmetric)
      return c == "r" ? 0 : 1;
    return c == "x" ? 0 : (c == "y" ? 1 : 2);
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
      if (context.solutes[k].name == name)
        return k;
    throw InputError("unknown solute '" + name + "'");
  }

  template <int dim>
  double
  BoundaryConditions<dim>::bath_concentration(const unsigned int       k,
                                              const types::boundary_id b,
                                              const double             t) const
  {
    const auto &sol = context.solutes[k];
    if (sol.held_fixed)
      return sol.initial;
    for (const BoundaryEntry &e : settings.of("Concentration"))
      if (e.boundary_id == b && e.component == sol.name)
        return value(e, t);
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
