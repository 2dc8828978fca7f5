/**
 * @file
 * The wall law's parameters (materials/decoupled_neo_hookean_parameters.h).
 */

#include <thrombosim/base/parameter_visitor.h>
#include <thrombosim/materials/decoupled_neo_hookean_parameters.h>

namespace thrombosim::materials
{
  void
  DecoupledNeoHookeanParameters::parameters(ParameterVisitor &v)
  {
    using parameter_limits::max_coefficient;
    using parameter_limits::min_shear_modulus;
    v.real("Shear modulus",
           G,
           min_shear_modulus,
           max_coefficient,
           "G of the decoupled neo-Hookean wall [MPa], 1e-12 to 1e12 (Table 1 wall: 0.1).");
    v.real("Bulk modulus",
           K,
           min_shear_modulus,
           max_coefficient,
           "K of the decoupled neo-Hookean wall [MPa], 1e-12 to 1e12 (Table 1 wall: 1000, "
           "K/G = 1e4).");
    v.real("Axial prestretch",
           lambda_z,
           0.1,
           10.,
           "lambda^z of the decoupled neo-Hookean wall's reference configuration [-]: the "
           "stress is that of F F^z, F^z = lambda^z N N + (lambda^z)^-1/2 (I - N N), N the "
           "vessel axis (z; y of the axisymmetric r-z plane). 1: none; Table 1: 1.7.");
  }
} // namespace thrombosim::materials
