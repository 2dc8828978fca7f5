/**
 * @file
 * Boundary conditions/Traction: a dead-load traction t0, a force per unit reference area
 * whose direction and size do not follow the deformation (unlike Pressure), one component
 * per entry: R_u -= int t0 . du dA, so the Jacobian gets nothing. On outer faces of the
 * mixture and of solid regions alike.
 */

#include <thrombosim/assembly/boundary_conditions.h>

namespace thrombosim
{
  namespace
  {
    template <int dim>
    class Traction final : public BoundaryCondition<dim>
    {
    public:
      bool
      has_face_term() const override
      {
        return true;
      }

      void
      face_term(const FaceLoad       &load,
                const FacePoint<dim> &p,
                const bool,
                dealii::FullMatrix<double> &,
                dealii::Vector<double> &cell_rhs) const override
      {
        for (const auto &[direction, t0] : load) // the slot is the direction
          for (unsigned int i = 0; i < p.comp.size(); ++i)
            if (p.comp[i] == direction)
              cell_rhs(i) += p.fv.shape_value(i, p.q) * t0 * p.w;
      }
    };
  } // namespace

  namespace boundary_conditions
  {
    BoundaryConditionType
    traction()
    {
      return {"Traction",
              "Dead-load traction (force per unit reference area, fixed in direction and "
              "size, unlike Pressure) 'id component value [curve]; ...' [MPa]; component "
              "x|y|z (axisymmetric r|z); on outer faces of the mixture and solid regions.",
              BoundaryComponent::direction,
              false,
              &create_2d<Traction>,
              &create_3d<Traction>};
    }
  } // namespace boundary_conditions
} // namespace thrombosim
