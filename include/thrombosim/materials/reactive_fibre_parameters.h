#pragma once

/**
 * @file
 * The parameters of the thrombus's fibres and their kinetics (MODEL.md sections 3, 4 and 6,
 * Table 1), light (no deal.II) so that io/parameters.h holds them as they are. Each default is
 * written here once, as a member initialiser or in FibreFamilyParameters::fibrin() /
 * collagen(), and ReactiveFibreParameters::parameters() declares (or reads) them in the
 * Thrombus section and its subsections Fibrin and Collagen (base/parameter_visitor.h).
 */

namespace thrombosim
{
  class ParameterVisitor;
}

namespace thrombosim::materials
{
  /** The elastic law of one fibre family, eq. 10 (fibre_family.h). */
  struct FibreFamilyParameters
  {
    /** k1 (MPa). */
    double k1 = 0.;
    /** k2 (-); 0 gives the exact quadratic limit. */
    double k2 = 0.;
    /** Deposition prestretch lambda_p (-). */
    double lambda_p = 1.;
    /** Reference density rho_0 normalising the energy (ug/mm^3); not in the paper. */
    double rho0 = 2.;
    /** Fibres carry tension only: Wbar = 0 for x <= 1. */
    bool tension_only = true;
    /** Relative IV_g tolerance delta of the history compression; 0 keeps every generation. */
    double merge_tolerance = 1e-3;

    /** Table 1 fibrin: k1 = 0.01 MPa, k2 = 0, lambda_p = 1. */
    static FibreFamilyParameters
    fibrin();

    /** Table 1 collagen: k1 = 1.031 MPa, k2 = 6.559, lambda_p = 1.04. */
    static FibreFamilyParameters
    collagen();
  };

  /** Fibrin degradation (MODEL.md section 4, Table 1). */
  struct FibrinKinetics
  {
    /** k0^f (1/s per nmol/mm^3). */
    double k0 = 2.0e-4;
    /** Mechanosensitivity exponent gamma^f >= 0. */
    unsigned int gamma = 1;
    /**
     * Molar mass M^f (kDa = ug/nmol), Table 1. Eq. 14 does not use it (the degradation is first
     * order in rho^f); it is read for the parameter table's completeness.
     */
    double M = 340.;
  };

  /** Collagen deposition (MODEL.md section 4, Table 1). */
  struct CollagenKinetics
  {
    /** k0^c (1/s per nmol/mm^3). */
    double k0 = 5.0;
    /** Mechanosensitivity exponent gamma^c >= 0. */
    unsigned int gamma = 1;
    /** Molar mass M^c (kDa = ug/nmol). */
    double M = 285.;
  };

  /** Parameters of the reactive fibre matrix of the thrombus (MODEL.md sections 3, 4, 6). */
  struct ReactiveFibreParameters
  {
    FibreFamilyParameters fibrin   = FibreFamilyParameters::fibrin();
    FibreFamilyParameters collagen = FibreFamilyParameters::collagen();
    FibrinKinetics        fibrin_kinetics;
    CollagenKinetics      collagen_kinetics;
    /** True densities rho_T^f, rho_T^c (ug/mm^3); infinity switches the volume effect off. */
    double rho_T_f = 1350.;
    double rho_T_c = 1350.;
    /**
     * Initial referential solid volume fraction phi_r0^s (-): Material/Solid volume fraction,
     * which owns the parameter and its default; io/material_parameters.cc copies it here.
     */
    double phi_s0 = 0.2;
    /**
     * Collagen present at t = 0 (ug/mm^3): one isotropic generation with IV_g = lambda_p^2,
     * i.e. in its natural state (IVbar = 1) in the reference configuration. 0: none.
     */
    double rho_c_initial = 0.;
    /**
     * Weight of the end-of-step rate coefficients in a step (rate_laws.h): 1 = all at the
     * end (MODEL.md section 4, first order when they vary), 1/2 = the trapezoidal rule.
     */
    double theta = 1.;

    /**
     * Declares (or reads) the options shared by both families in the current subsection
     * (Thrombus): Tension only, Generation merge tolerance, Reaction integration.
     */
    void
    shared_parameters(ParameterVisitor &v);

    /** Declares (or reads) the subsections Fibrin and Collagen of the current subsection. */
    void
    family_parameters(ParameterVisitor &v);
  };
} // namespace thrombosim::materials
