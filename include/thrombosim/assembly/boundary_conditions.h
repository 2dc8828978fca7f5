#pragma once

/**
 * @file
 * The boundary conditions of a run at time t (section Boundary conditions): the framework
 * over the registered kinds (assembly/boundary_condition_settings.h), which checks every
 * entry, collects the Dirichlet targets of the Dirichlet kinds (and the solutes held fixed and
 * u_r = 0 on the axis, which no entry names), the Newton constraints that move the state onto
 * them, and the face loads of the face kinds at time t.
 *
 * A prescribed fluid pressure is the bath's gauge pressure p; the bath holds the boundary's
 * concentrations c*, so p-tilde = p - R theta Phi sum c* there (MODEL.md section 7).
 */

#include <deal.II/base/types.h>
#include <deal.II/fe/component_mask.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/trilinos_vector.h>

#include <thrombosim/assembly/boundary_condition.h>
#include <thrombosim/assembly/boundary_condition_settings.h>
#include <thrombosim/assembly/discretisation.h>

#include <map>
#include <memory>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace thrombosim
{
  class LoadCurveRegistry;

  /** The face loads at one time: per kind of the registry (empty for a Dirichlet kind). */
  struct FaceLoads
  {
    std::vector<std::map<dealii::types::boundary_id, FaceLoad>> by_kind;

    /** True if a kind has a load on boundary @p b. */
    bool
    acts_on(const dealii::types::boundary_id b) const;
  };

  /** What the boundary conditions need from the rest of the run besides their entries. */
  struct BoundaryContext
  {
    struct Solute
    {
      std::string name;
      bool        held_fixed = false; // every dof held at the initial value
      double      initial    = 0.;
    };
    std::vector<Solute> solutes;
    unsigned int        interface_id = 0;  // the mixture/solid interface, with solid regions
    double              axis_scale   = 1.; // the length that scales the axis tolerance
  };

  template <int dim>
  class BoundaryConditions
  {
  public:
    BoundaryConditions(const Discretisation<dim>       &disc,
                       const BoundaryConditionSettings &settings,
                       const BoundaryContext           &context,
                       const LoadCurveRegistry         &curves,
                       const double                     R_theta_Phi);

    /**
     * The checks of every entry of every kind, with InputError naming the kind and the entry:
     * its load curve is defined, its direction is one of the geometry's, and its boundary id
     * is one of @p mesh_ids (or the mixture/solid interface, for a kind on_interface).
     */
    void
    check_curves_and_components() const;
    void
    check_boundary_ids(const std::set<dealii::types::boundary_id> &mesh_ids,
                       const bool                                  with_interface) const;

    /** The Dirichlet targets at time @p t. */
    void
    compute_dirichlet_targets(const double t);

    /**
     * Hanging nodes and the Dirichlet dofs; inhomogeneous (target - current value of
     * @p state_ghosted) unless @p homogeneous.
     */
    void
    make_constraints(const bool homogeneous, const dealii::TrilinosWrappers::MPI::Vector &state);

    FaceLoads
    face_loads(const double t) const;

    /** The registered kinds, in the order of boundary_condition_types(). */
    const std::vector<std::unique_ptr<const BoundaryCondition<dim>>> &
    kinds() const
    {
      return kind_list;
    }

    /** The concentration of solute @p k in the bath of boundary @p b at time @p t. */
    double
    bath_concentration(const unsigned int               k,
                       const dealii::types::boundary_id b,
                       const double                     t) const;

    /** The index of solute @p name; throws InputError if there is none. */
    unsigned int
    solute_index(const std::string &name) const;

    /** The index of direction @p c (x, y, z; axisymmetric r, z). */
    unsigned int
    direction_index(const std::string &c) const;

    /** The value of @p e at time @p t: its value times its load curve. */
    double
    value(const BoundaryEntry &e, const double t) const;

    /** The load curve of @p e at time @p t. */
    double
    curve_value(const BoundaryEntry &e, const double t) const;

    /** The dofs of boundary @p id in the components of @p mask (cached: the mesh is fixed). */
    const std::vector<dealii::types::global_dof_index> &
    boundary_dofs(const dealii::types::boundary_id id, const dealii::ComponentMask &mask);

    const Discretisation<dim> &disc;
    const BoundaryContext      context;
    const double               R_theta_Phi;

    dealii::AffineConstraints<double>                 constraints; // current Newton constraints
    std::map<dealii::types::global_dof_index, double> dirichlet_targets;

  private:
    const BoundaryConditionSettings                           &settings;
    const LoadCurveRegistry                                   &curves;
    std::vector<std::unique_ptr<const BoundaryCondition<dim>>> kind_list;
    std::map<std::pair<dealii::types::boundary_id, std::vector<bool>>,
             std::vector<dealii::types::global_dof_index>>
      boundary_dof_cache;

    /** The slot of @p e in its kind's face load: its direction, its solute or 0. */
    unsigned int
    slot(const BoundaryConditionType &type, const BoundaryEntry &e) const;

    /** The targets no entry names: solutes held fixed, u_r = 0 on the axis. */
    void
    add_fixed_solutes_and_axis();
  };
} // namespace thrombosim
