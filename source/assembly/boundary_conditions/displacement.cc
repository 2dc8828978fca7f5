/**
 * @file
 * Boundary conditions/Displacement: a prescribed displacement component (Dirichlet).
 */

#include <thrombosim/assembly/boundary_conditions.h>

namespace thrombosim
{
  namespace
  {
    template <int dim>
    class Displacement final : public BoundaryCondition<dim>
    {
    public:
      void
      dirichlet_targets(BoundaryConditions<dim>                           &bcs,
                        const BoundaryEntry                               &e,
                        const double                                       t,
                        std::map<dealii::types::global_dof_index, double> &targets) const override
      {
        dealii::ComponentMask mask(bcs.disc.n_components, false);
        mask.set(bcs.direction_index(e.component), true);
        const double v = bcs.value(e, t);
        for (const auto dof : bcs.boundary_dofs(e.boundary_id, mask))
          targets[dof] = v;
      }
    };
  } // namespace

  namespace boundary_conditions
  {
    BoundaryConditionType
    displacement()
    {
      return {"Displacement",
              "Prescribed displacement 'id component value [curve]; ...' [mm]; "
              "component x|y|z (axisymmetric r|z). In axisymmetric runs u_r = 0 on the "
              "axis is added automatically.",
              BoundaryComponent::direction,
              false,
              &create_2d<Displacement>,
              &create_3d<Displacement>};
    }
  } // namespace boundary_conditions
} // namespace thrombosim
