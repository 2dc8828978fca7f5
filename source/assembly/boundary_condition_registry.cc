/**
 * @file
 * The registry of boundary-condition kinds (assembly/boundary_condition_settings.h). A kind
 * is one file under boundary_conditions/ that defines its BoundaryConditionType function, and
 * one line below. The order is that of the parameters in section "Boundary conditions" and of
 * the Dirichlet targets (a later kind's target wins on a shared dof).
 */

#include <thrombosim/assembly/boundary_condition_settings.h>

#include <stdexcept>

namespace thrombosim
{
  namespace boundary_conditions
  {
// The registration lines: the kind's function (boundary_conditions/<file>.cc).
#define THROMBOSIM_BOUNDARY_CONDITIONS(KIND) \
  KIND(displacement)                         \
  KIND(pressure)                             \
  KIND(fluid_pressure)                       \
  KIND(concentration)                        \
  KIND(solute_flux)                          \
  KIND(fluid_flux)                           \
  KIND(traction)

#define THROMBOSIM_DECLARE_KIND(function) BoundaryConditionType function();
    THROMBOSIM_BOUNDARY_CONDITIONS(THROMBOSIM_DECLARE_KIND)
#undef THROMBOSIM_DECLARE_KIND

    std::vector<BoundaryConditionType> &
    registry()
    {
      static std::vector<BoundaryConditionType> types = {
#define THROMBOSIM_ADD_KIND(function) function(),
        THROMBOSIM_BOUNDARY_CONDITIONS(THROMBOSIM_ADD_KIND)
#undef THROMBOSIM_ADD_KIND
      };
      return types;
    }
  } // namespace boundary_conditions

  const std::vector<BoundaryConditionType> &
  boundary_condition_types()
  {
    return boundary_conditions::registry();
  }

  void
  register_boundary_condition(const BoundaryConditionType &type)
  {
    for (const BoundaryConditionType &other : boundary_conditions::registry())
      if (other.name == type.name)
        throw std::logic_error("boundary condition '" + type.name + "' is registered twice");
    if (type.create_2d == nullptr || type.create_3d == nullptr)
      throw std::logic_error("boundary condition '" + type.name + "' has no creators");
    boundary_conditions::registry().push_back(type);
  }
} // namespace thrombosim
