#include <thrombosim/problems/analytic/permeation.h>

#include "analytic_internal.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace thrombosim::problems
{
  using analytic_internal::require_positive;

  // ------------------------------------------------------------------------------------------
  // Permeability

  double
  referential_permeability_zz(const Permeability &permeability,
                              const double        lambda_s,
                              const double        lambda_z)
  {
    require_positive(lambda_s, "lateral stretch", "referential_permeability_zz");
    require_positive(lambda_z, "axial stretch", "referential_permeability_zz");
    const double J         = lambda_s * lambda_s * lambda_z;
    const double isotropic = permeability.p0 * lambda_s * lambda_s / lambda_z; // p0 J C^-1_zz
    switch (permeability.law)
      {
        case PermeabilityLaw::constant:
          if (permeability.p1 != 0.)
            throw std::invalid_argument(
              "thrombosim::problems::referential_permeability_zz: the constant law k = p0 I "
              "takes no p1, got p1 = " +
              std::to_string(permeability.p1) + ".");
          return isotropic;
        case PermeabilityLaw::as_printed:
          return isotropic + permeability.p1 / J;
        case PermeabilityLaw::isochoric:
          return isotropic + permeability.p1 * std::cbrt(J);
      }
    throw std::invalid_argument(
      "thrombosim::problems::referential_permeability_zz: unknown permeability law.");
  }


  double
  steady_permeation_flux(const Permeability &permeability,
                         const double        lambda_s,
                         const double        lambda_z,
                         const double        pressure_drop,
                         const double        H)
  {
    require_positive(H, "referential thickness", "steady_permeation_flux");
    return referential_permeability_zz(permeability, lambda_s, lambda_z) * pressure_drop / H;
  }
} // namespace thrombosim::problems
