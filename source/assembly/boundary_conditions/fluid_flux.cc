/**
 * @file
 * Boundary conditions/Fluid flux: a prescribed outward referential fluid flux W.N = q_f,
 * R_f += dt int df q_f dA (no dependence on the state).
 */

#include <thrombosim/assembly/boundary_conditions.h>

namespace thrombosim
{
  namespace
  {
    template <int dim>
    class FluidFlux final : public BoundaryCondition<dim>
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
        const double q_f = load.begin()->second;
        for (unsigned int i = 0; i < p.comp.size(); ++i)
          if (p.comp[i] == dim)
            cell_rhs(i) -= p.dt * p.fv.shape_value(i, p.q) * q_f * p.w;
      }
    };
  } // namespace

  namespace boundary_conditions
  {
    BoundaryConditionType
    fluid_flux()
    {
      return {"Fluid flux",
              "Prescribed outward referential fluid flux W.N 'id value [curve]; ...' "
              "[mm/s]. Boundaries without a fluid condition are impermeable.",
              BoundaryComponent::none,
              false,
              &create_2d<FluidFlux>,
              &create_3d<FluidFlux>};
    }
  } // namespace boundary_conditions
} // namespace thrombosim
