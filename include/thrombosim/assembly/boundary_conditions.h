#pragma once

/**
 * @file
 * The boundary conditions of a run at time t (section Boundary conditions): the Dirichlet
 * targets (prescribed displacement, fluid pressure of a bath, concentration, solutes held
 * fixed, u_r = 0 on the axis), the Newton constraints that move the state onto them, and the
 * face loads (follower pressure, fluid and solute fluxes).
 *
 * A prescribed fluid pressure is the bath's gauge pressure p; the bath holds the boundary's
 * concentrations c*, so p-tilde = p - R theta Phi sum c* there (MODEL.md section 7).
 */

#include <deal.II/base/types.h>
#include <deal.II/fe/component_mask.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/trilinos_vector.h>

#include <thrombosim/assembly/discretisation.h>

#include <map>
#include <string>
#include <utility>
#include <vector>

namespace thrombosim
{
  class LoadCurveRegistry;

  /** The face loads at one time. */
  struct FaceLoads
  {
    std::map<dealii::types::boundary_id, double> pressure, fluid_flux;
    /** (boundary, solute) -> prescribed outward solute flux */
    std::map<std::pair<dealii::types::boundary_id, unsigned int>, double> solute_flux;

    bool
    acts_on(const dealii::types::boundary_id b, const unsigned int n_solutes) const;
  };

  template <int dim>
  class BoundaryConditions
  {
  public:
    BoundaryConditions(const Discretisation<dim> &disc,
                       const Parameters          &par,
                       const LoadCurveRegistry   &curves,
                       const double               R_theta_Phi);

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

    /** The concentration of solute @p k in the bath of boundary @p b at time @p t. */
    double
    bath_concentration(const unsigned int               k,
                       const dealii::types::boundary_id b,
                       const double                     t) const;

    /** The index of solute @p name; throws InputError if there is none. */
    unsigned int
    solute_index(const std::string &name) const;

    dealii::AffineConstraints<double>                 constraints; // current Newton constraints
    std::map<dealii::types::global_dof_index, double> dirichlet_targets;

  private:
    const Discretisation<dim> &disc;
    const Parameters          &par;
    const LoadCurveRegistry   &curves;
    const double               R_theta_Phi;

    /** The dofs of boundary @p id in the components of @p mask (cached: the mesh is fixed). */
    const std::vector<dealii::types::global_dof_index> &
    boundary_dofs(const dealii::types::boundary_id id, const dealii::ComponentMask &mask);
    std::map<std::pair<dealii::types::boundary_id, std::vector<bool>>,
             std::vector<dealii::types::global_dof_index>>
      boundary_dof_cache;
  };
} // namespace thrombosim
