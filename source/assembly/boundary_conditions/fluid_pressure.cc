/**
 * @file
 * Boundary conditions/Fluid pressure: the gauge pressure p of a bath (Dirichlet on p-tilde).
 * The bath holds the boundary's concentrations c*, so p-tilde = p - R theta Phi sum c* there
 * (MODEL.md section 7).
 */

#include <deal.II/fe/fe_values_extractors.h>

#include <thrombosim/assembly/boundary_conditions.h>

namespace thrombosim
{
  namespace
  {
    template <int dim>
    class FluidPressure final : public BoundaryCondition<dim>
    {
    public:
      void
      dirichlet_targets(BoundaryConditions<dim>                           &bcs,
                        const BoundaryEntry                               &e,
                        const double                                       t,
                        std::map<dealii::types::global_dof_index, double> &targets) const override
      {
        const dealii::FEValuesExtractors::Scalar pressure(dim);
        double                                   v = bcs.value(e, t);
        for (unsigned int k = 0; k < bcs.disc.n_solutes; ++k)
          v -= bcs.R_theta_Phi * bcs.bath_concentration(k, e.boundary_id, t);
        for (const auto dof :
             bcs.boundary_dofs(e.boundary_id, bcs.disc.fe.component_mask(pressure)))
          targets[dof] = v;
      }
    };
  } // namespace

  namespace boundary_conditions
  {
    BoundaryConditionType
    fluid_pressure()
    {
      return {"Fluid pressure",
              "Prescribed fluid pressure p of a bath 'id value [curve]; ...' [MPa] (gauge, not "
              "p-tilde): the boundary's p-tilde is set to p - R theta Phi sum c*, c* the "
              "boundary's prescribed (or held) concentrations (MODEL.md section 7); 0 = free "
              "draining.",
              BoundaryComponent::none,
              false,
              &create_2d<FluidPressure>,
              &create_3d<FluidPressure>};
    }
  } // namespace boundary_conditions
} // namespace thrombosim
