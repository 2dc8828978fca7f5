#pragma once

/**
 * @file
 * The parameters of the decoupled neo-Hookean wall (materials/decoupled_neo_hookean.h,
 * MODEL.md section 6), light (no deal.II) so that io/parameters.h holds them as they are.
 */

namespace thrombosim
{
  class ParameterVisitor;
}

namespace thrombosim::materials
{
  struct DecoupledNeoHookeanParameters
  {
    /** Shear modulus G (MPa). */
    double G = 0.1;
    /** Bulk modulus K (MPa). */
    double K = 1000.;
    /** Axial prestretch lambda_z of the reference configuration (-); 1 = none. */
    double lambda_z = 1.;

    /**
     * Declares (or reads) them in Material/Solid region (Shear modulus, Bulk modulus, Axial
     * prestretch), each default the member's initial value (base/parameter_visitor.h).
     */
    void
    parameters(ParameterVisitor &v);
  };
} // namespace thrombosim::materials
