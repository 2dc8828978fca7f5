#pragma once

/**
 * @file
 * The thrombus material of a run's parameters (section Thrombus) as the reactive fibre matrix
 * of kinetics.h takes it. Shared by the finite-element problem and the material-point driver,
 * so that both evaluate exactly the same material.
 */

#include <thrombosim/io/parameters.h>
#include <thrombosim/materials/kinetics.h>

namespace thrombosim::materials
{
  /** Thrombus/Fibrin, Thrombus/Collagen and Material/Solid volume fraction of @p p. */
  inline ReactiveFibreParameters
  reactive_fibre_parameters(const Parameters &p)
  {
    ReactiveFibreParameters r;
    const auto             &t = p.thrombus;
    for (const bool fibrin : {true, false})
      {
        const Parameters::Fibre &f = fibrin ? t.fibrin : t.collagen;
        FibreFamilyParameters   &m = fibrin ? r.fibrin : r.collagen;
        m.k1                       = f.k1;
        m.k2                       = f.k2;
        m.lambda_p                 = f.prestretch;
        m.rho0                     = f.rho0;
        m.tension_only             = t.tension_only;
        m.merge_tolerance          = t.merge_tolerance;
      }
    r.fibrin_kinetics.k0      = t.fibrin.rate;
    r.fibrin_kinetics.gamma   = t.fibrin.gamma;
    r.collagen_kinetics.k0    = t.collagen.rate;
    r.collagen_kinetics.gamma = t.collagen.gamma;
    r.collagen_kinetics.M     = t.collagen.molar_mass;
    r.rho_T_f                 = t.fibrin.true_density;
    r.rho_T_c                 = t.collagen.true_density;
    r.phi_s0                  = p.material.phi_s0;
    return r;
  }
} // namespace thrombosim::materials
