/**
 * @file
 * The Thrombus parameters of the fibres, each declared once (materials/
 * reactive_fibre_parameters.h).
 */

#include <thrombosim/base/parameter_visitor.h>
#include <thrombosim/materials/reactive_fibre_parameters.h>

#include <limits>
#include <string>

namespace thrombosim::materials
{
  using parameter_limits::max_coefficient;

  void
  ReactiveFibreParameters::shared_parameters(ParameterVisitor &v)
  {
    v.boolean("Tension only",
              fibrin.tension_only,
              "Fibres carry tension only (Wbar = 0 for a stretch squared <= 1). Not in the "
              "paper, which is silent; the convention of fibre models.");
    v.real("Generation merge tolerance",
           fibrin.merge_tolerance,
           0.,
           1.,
           "History compression: a new collagen generation whose IV_g is within this relative "
           "tolerance of the newest stored one of its direction is merged into it (stress "
           "change ~13 tol^2); 0 keeps every generation. Not in the paper (it stored every "
           "step).");
    collagen.tension_only    = fibrin.tension_only;
    collagen.merge_tolerance = fibrin.merge_tolerance;
    v.choice<double>(
      "Reaction integration",
      theta,
      {{"end of step", 1.}, {"trapezoidal", 0.5}},
      "How a step integrates the fibrin and collagen ODEs (exactly, for frozen coefficients): "
      "end of step = with IV, J, phi_s and c at the end of the step (MODEL.md section 4; "
      "first order in the step when they change, as when the fibroblast front arrives); "
      "trapezoidal = with the mean of the coefficients at the two ends of the step (second "
      "order; the t_n coefficients are kept per direction in the history). Not in the paper.");
  }

  void
  ReactiveFibreParameters::family_parameters(ParameterVisitor &v)
  {
    const double inf = std::numeric_limits<double>::max();
    for (const bool is_fibrin : {true, false})
      {
        v.enter(is_fibrin ? "Fibrin" : "Collagen");
        FibreFamilyParameters &f     = is_fibrin ? fibrin : collagen;
        double                &k0    = is_fibrin ? fibrin_kinetics.k0 : collagen_kinetics.k0;
        unsigned int          &gamma = is_fibrin ? fibrin_kinetics.gamma : collagen_kinetics.gamma;
        double                &M     = is_fibrin ? fibrin_kinetics.M : collagen_kinetics.M;
        const std::string      m     = is_fibrin ? "f" : "c";
        // The paper's values, quoted in the help (Table 1).
        const std::string table_k1 = is_fibrin ? "0.01" : "1.031";
        const std::string table_k2 = is_fibrin ? "0" : "6.559";
        const std::string table_lp = is_fibrin ? "1.00" : "1.04";
        const std::string table_k0 = is_fibrin ? "2.0e-4" : "5.0";
        const std::string table_M  = is_fibrin ? "340" : "285";
        v.real("k1",
               f.k1,
               0.,
               max_coefficient,
               "k1^" + m + " of eq. 10 [MPa], at most 1e12 (Table 1: " + table_k1 + ").");
        v.real("k2",
               f.k2,
               0.,
               1000.,
               "k2^" + m + " of eq. 10 [-]; 0 is the exact quadratic limit (Table 1: " + table_k2 +
                 ").");
        v.real("Prestretch",
               f.lambda_p,
               0.5,
               2.,
               "Deposition prestretch lambda_p^" + m + " [-] (Table 1: " + table_lp + ").");
        v.real("Reference density",
               f.rho0,
               0.,
               inf,
               "rho_0^" + m +
                 (is_fibrin ? ", the initial isotropic fibrin density" :
                              ", the saturation density of collagen") +
                 " and the energy's normaliser [ug/mm^3]. Not in the paper (2, from its text).");
        v.real("Rate constant",
               k0,
               0.,
               inf,
               "k0^" + m + " of eq. 14 [1/s per nmol/mm^3] (Table 1: " + table_k0 + ").");
        v.integer("Gamma",
                  gamma,
                  0,
                  10,
                  "Mechanosensitivity exponent gamma^" + m + ", rate ~ IV^gamma (Table 1: 1).");
        v.real("Molar mass", M, 0., inf, "M^" + m + " [kDa = ug/nmol] (Table 1: " + table_M + ").");
        v.positive_or_infinity("True density",
                               is_fibrin ? rho_T_f : rho_T_c,
                               "rho_T^" + m +
                                 " [ug/mm^3], a positive number or inf (no volume effect). Not "
                                 "in the paper (protein, 1350).");
        if (!is_fibrin)
          v.real("Initial density",
                 rho_c_initial,
                 0.,
                 inf,
                 "Collagen present at t = 0 [ug/mm^3], at most the Reference density: one "
                 "isotropic generation in its natural state in the reference configuration "
                 "(stress free there, whatever the Prestretch). 0: collagen starts empty "
                 "(MODEL.md section 3); thrombosim fit sets it for the tested samples.");
        v.leave();
      }
  }
} // namespace thrombosim::materials
