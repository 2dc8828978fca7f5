/**
 * @file
 * Boundary conditions/Solute flux: a prescribed outward referential flux of a solute,
 * R_c += dt int dc q_c dA (no dependence on the state).
 */

#include <thrombosim/assembly/boundary_conditions.h>

namespace thrombosim
{
  namespace
  {
    template <int dim>
    class SoluteFlux final : public BoundaryCondition<dim>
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
        for (unsigned int i = 0; i < p.comp.size(); ++i)
          if (p.comp[i] > dim)
            {
              const auto it = load.find(p.comp[i] - dim - 1); // the slot is the solute
              if (it != load.end())
                cell_rhs(i) -= p.dt * p.fv.shape_value(i, p.q) * it->second * p.w;
            }
      }
    };
  } // namespace

  namespace boundary_conditions
  {
    BoundaryConditionType
    solute_flux()
    {
      return {"Solute flux",
              "Prescribed outward referential solute flux 'id solute value [curve]; ...' "
              "[nmol/(mm^2 s)].",
              BoundaryComponent::solute,
              true,
              &create_2d<SoluteFlux>,
              &create_3d<SoluteFlux>};
    }
  } // namespace boundary_conditions
} // namespace thrombosim
