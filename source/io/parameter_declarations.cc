/**
 * @file
 * The declaration of every parameter (declare_parameters()), one function per top-level
 * section, in the order of the reference listing (doc/parameters.md): the model's sections
 * here, those that drive a run in parameter_declarations_run.cc.
 */

#include <deal.II/base/parameter_handler.h>

#include <thrombosim/io/parameters.h>

#include "parameters_internal.h"

#include <string>
#include <vector>

namespace thrombosim
{
  using dealii::ParameterHandler;
  using dealii::Patterns::Anything;
  using dealii::Patterns::Bool;
  using dealii::Patterns::Double;
  using dealii::Patterns::Integer;
  using dealii::Patterns::Selection;
  using parameters_internal::declare;
  using parameters_internal::declare_boundary_conditions;
  using parameters_internal::declare_checkpoint;
  using parameters_internal::declare_linear_solver;
  using parameters_internal::declare_load_curves;
  using parameters_internal::declare_mesh_type;
  using parameters_internal::declare_mesh_type_parameters;
  using parameters_internal::declare_newton;
  using parameters_internal::declare_output;
  using parameters_internal::declare_point;
  using parameters_internal::declare_stages;
  using parameters_internal::declare_time;
  using parameters_internal::declare_transport_law;
  using parameters_internal::diffusivity_quantity;
  using parameters_internal::enter;
  using parameters_internal::inf;
  using parameters_internal::leave;
  using parameters_internal::max_coefficient;
  using parameters_internal::min_shear_modulus;
  using parameters_internal::permeability_quantity;

  /** Problem: the geometry. */
  static void
  declare_problem(ParameterHandler &prm)
  {
    enter(prm, "Problem");
    declare(prm,
            "Geometry",
            "3d",
            Selection("3d|axisymmetric"),
            "3d, or axisymmetric (r-z plane, x = r >= 0, y = z, hoop terms and 2 pi r "
            "weighting).");
    leave(prm);
  }


  /** Mesh: Type, what every type shares, and each type's own parameters. */
  static void
  declare_mesh(ParameterHandler &prm)
  {
    enter(prm, "Mesh");
    declare_mesh_type(prm);
    declare(prm, "Global refinements", "0", Integer(0, 10), "Uniform refinements.");
    declare(prm,
            "Check size",
            "true",
            Bool(),
            "Estimate the cells, dofs and memory of the mesh before building it and refuse "
            "one that would not fit in this machine's memory (false: go on regardless).");
    declare(prm,
            "Distortion",
            "0",
            Double(0, 0.4),
            "Random vertex displacement as a fraction of the cell size (tests).");
    declare(prm,
            "Region boxes",
            "",
            Anything(),
            "Material ids by box 'id: xmin xmax ymin ymax [zmin zmax]; ...' [mm]: cells whose "
            "centre lies inside get the id (later boxes win). Gmsh meshes carry their own.");
    declare(prm,
            "Solid regions",
            "",
            Anything(),
            "Material ids whose cells are solid only (displacement, no fluid or solutes: a "
            "vessel wall). Their interface with the mixture is impermeable.");
    declare(prm,
            "Interface id",
            "100",
            Integer(0, 255),
            "A boundary id that names the mixture/solid interface in 'Boundary "
            "conditions/Concentration' (e.g. cells entering from the wall).");
    declare_mesh_type_parameters(prm); // the types' own, Mesh/Vessel last
    leave(prm);
  }


  /** Finite element: the polynomial degrees. */
  static void
  declare_finite_element(ParameterHandler &prm)
  {
    enter(prm, "Finite element");
    declare(prm, "Displacement degree", "2", Integer(1, 4), "Polynomial degree of u.");
    declare(prm, "Pressure degree", "1", Integer(1, 4), "Polynomial degree of p-tilde.");
    declare(prm, "Concentration degree", "1", Integer(1, 4), "Polynomial degree of each solute.");
    leave(prm);
  }


  /** Solutes, with a subsection per name in @p solute_names. */
  static void
  declare_solutes(ParameterHandler &prm, const std::vector<std::string> &solute_names)
  {
    enter(prm, "Solutes");
    declare(prm,
            "Names",
            "",
            Anything(),
            "Comma-separated solute names (e.g. plasmin, fibroblast); each gets a subsection "
            "'Solutes/<name>' and an unknown effective concentration. Empty: no solutes. A name is "
            "letters, digits and _, not an output column's (time, ux, uy, uz, ur, p, J, rho_f, "
            "rho_c, phi_s, fluid_volume, mixture_volume, solid_volume, fibrin, collagen).");
    declare(prm, "Gas constant", "8.314e-6", Double(0, inf), "R [N mm/(nmol K)].");
    declare(
      prm, "Temperature", "310", Double(0, inf), "theta [K]; 0 switches the osmotic terms off.");
    declare(prm, "Osmotic coefficient", "1", Double(0, inf), "Phi [-].");
    for (const std::string &name : solute_names)
      {
        enter(prm, name);
        declare(prm, "Molar mass", "80", Double(0, inf), "M [kDa = ug/nmol] (Table 1: 80).");
        declare_transport_law(prm,
                              "Diffusivity law",
                              diffusivity_quantity(),
                              materials::diffusivity_laws(),
                              "The solute's spatial diffusivity (eq. 17, J^-2 b as printed).");
        declare(
          prm,
          "Free diffusivity",
          "0",
          Double(0, max_coefficient),
          "d_free [mm^2/s], at most 1e12; 0 means d0 + d1, the reference-state value (MODEL.md 2).");
        declare(prm, "Initial concentration", "0", Double(0, inf), "c at t = 0 [nmol/mm^3].");
        declare(prm,
                "Initial concentration by region",
                "",
                Anything(),
                "Per material id 'id value; ...' [nmol/mm^3], overriding the uniform value in "
                "those regions' cells (a shared node takes the value of the region listed last).");
        declare(prm,
                "Held fixed",
                "false",
                Bool(),
                "Keep c at its initial value everywhere (the homogeneous scenarios).");
        leave(prm);
      }
    leave(prm);
  }


  /** Material: ground substance, solid region, permeability. */
  static void
  declare_material(ParameterHandler &prm)
  {
    enter(prm, "Material");
    declare(prm,
            "Solid volume fraction",
            "0.2",
            Double(0, 0.999),
            "phi_r0^s, referential solid volume fraction [-] (Table 1: 0.2).");
    enter(prm, "Ground substance");
    declare(prm,
            "mu",
            "0.0038",
            Double(0, max_coefficient),
            "Shear modulus mu [MPa], 0 to 1e12 (Table 1). 0 is well posed where lambda or "
            "the fibres carry every mode (a fibre-only material at a point, lambda alone in "
            "confined compression); an FE run with mu = lambda = 0 and no fibres is refused, "
            "and one whose stiffness is singular otherwise stops at its first step.");
    declare(prm,
            "lambda",
            "0.058",
            Double(0, max_coefficient),
            "Lame parameter lambda [MPa], 0 to 1e12 (Table 1).");
    leave(prm);
    enter(prm, "Solid region");
    declare(prm,
            "mu",
            "0.1",
            Double(min_shear_modulus, max_coefficient),
            "Shear modulus of the solid-only regions [MPa], 1e-12 to 1e12 (Table 1 wall: 0.1).");
    declare(
      prm,
      "lambda",
      "0.4",
      Double(0, max_coefficient),
      "Lame parameter of the solid-only regions [MPa], 0 to 1e12 (Law = neo-Hookean: "
      "compressible; the paper's nearly incompressible wall is Law = decoupled neo-Hookean).");
    declare(prm,
            "Law",
            "neo-Hookean",
            Selection("neo-Hookean|decoupled neo-Hookean"),
            "The solid-only regions' law. neo-Hookean: the compressible law with mu and lambda "
            "(eq. 8). decoupled neo-Hookean: the venous wall of MODEL.md section 7, "
            "W = G/2 (J^-2/3 I1 - 3) + K/2 (ln J)^2 of F F^z with the axial prestretch F^z, "
            "with Shear modulus, Bulk modulus, Axial prestretch and Formulation.");
    {
      materials::DecoupledNeoHookeanParameters defaults;
      parameters_internal::Declarer            declarer(prm);
      defaults.parameters(declarer);
    }
    declare(prm,
            "Formulation",
            "three-field",
            Selection("three-field|displacement"),
            "Element of the decoupled neo-Hookean wall. three-field: u - pbar - Jbar with pbar, "
            "Jbar discontinuous per cell and condensed (P1 with Displacement degree >= 2, P0 "
            "with 1; doc/theory.md), free of locking. displacement: the plain element, which "
            "locks at K/G = 1e4 (for comparison only).");
    leave(prm);
    enter(prm, "Permeability");
    declare_transport_law(prm,
                          "Law",
                          permeability_quantity(),
                          materials::permeability_laws(),
                          "Spatial permeability (eq. 16 as printed; the isochoric alternative of "
                          "MODEL.md section 5).");
    leave(prm);
    leave(prm);
  }


  /** Thrombus: fibres, kinetics, active stress; subsections Fibrin and Collagen. */
  static void
  declare_thrombus(ParameterHandler &prm)
  {
    enter(prm, "Thrombus");
    declare(prm,
            "Fibres",
            "false",
            Bool(),
            "true: every mixture cell is thrombus, with fibrin and collagen on the 45-direction "
            "microsphere (MODEL.md section 3) and their kinetics (section 4); false: ground "
            "substance only.");
    declare(prm,
            "Tension only",
            "true",
            Bool(),
            "Fibres carry tension only (Wbar = 0 for a stretch squared <= 1). Not in the paper, "
            "which is silent; the convention of fibre models.");
    declare(prm,
            "Generation merge tolerance",
            "1e-3",
            Double(0, 1),
            "History compression: a new collagen generation whose IV_g is within this relative "
            "tolerance of the newest stored one of its direction is merged into it (stress "
            "change ~13 tol^2); 0 keeps every generation. Not in the paper (it stored every "
            "step).");
    declare(
      prm,
      "Reaction integration",
      "end of step",
      Selection("end of step|trapezoidal"),
      "How a step integrates the fibrin and collagen ODEs (exactly, for frozen coefficients): "
      "end of step = with IV, J, phi_s and c at the end of the step (MODEL.md section 4; "
      "first order in the step when they change, as when the fibroblast front arrives); "
      "trapezoidal = with the mean of the coefficients at the two ends of the step (second "
      "order; the t_n coefficients are kept per direction in the history). Not in the paper.");
    declare(prm,
            "Reactions start",
            "0",
            Double(-inf, inf),
            "Time from which fibrin degradation and collagen deposition act [s]; before it the "
            "fibres are elastic (the load steps before day 0).");
    declare(prm,
            "Plasmin solute",
            "",
            Anything(),
            "Name (in Solutes/Names) of the solute that degrades fibrin; empty: the constant "
            "Plasmin concentration below.");
    declare(prm,
            "Fibroblast solute",
            "",
            Anything(),
            "Name (in Solutes/Names) of the solute that deposits collagen; empty: the constant "
            "Fibroblast concentration below.");
    declare(prm,
            "Plasmin concentration",
            "0",
            Double(0, inf),
            "c^pl used without a plasmin solute [nmol/mm^3] (Table 1: initial 1.875e-4, blood "
            "2.5e-3).");
    declare(prm,
            "Fibroblast concentration",
            "0",
            Double(0, inf),
            "c^fb used without a fibroblast solute [nmol/mm^3] (Table 1 wall: 1e-8).");
    declare(
      prm,
      "Active stress",
      "0",
      Double(0, max_coefficient),
      "Platelet tension T^a, sigma^a = T^a b [MPa], at most 1e12 (Table 1: 1.6e-4; 0 in the sensitivity "
      "study).");
    declare(
      prm, "Active stress curve", "", Anything(), "Load curve scaling T^a (empty: constant).");
    for (const bool fibrin : {true, false})
      {
        enter(prm, fibrin ? "Fibrin" : "Collagen");
        const std::string m = fibrin ? "f" : "c";
        declare(prm,
                "k1",
                fibrin ? "0.01" : "1.031",
                Double(0, max_coefficient),
                "k1^" + m +
                  " of eq. 10 [MPa], at most 1e12 (Table 1: " + (fibrin ? "0.01" : "1.031") + ").");
        declare(prm,
                "k2",
                fibrin ? "0" : "6.559",
                Double(0, 1000),
                "k2^" + m + " of eq. 10 [-]; 0 is the exact quadratic limit (Table 1: " +
                  (fibrin ? "0" : "6.559") + ").");
        declare(prm,
                "Prestretch",
                fibrin ? "1" : "1.04",
                Double(0.5, 2),
                "Deposition prestretch lambda_p^" + m +
                  " [-] (Table 1: " + (fibrin ? "1.00" : "1.04") + ").");
        declare(prm,
                "Reference density",
                "2",
                Double(0, inf),
                "rho_0^" + m +
                  (fibrin ? ", the initial isotropic fibrin density" :
                            ", the saturation density of collagen") +
                  " and the energy's normaliser [ug/mm^3]. Not in the paper (2, from its text).");
        declare(prm,
                "Rate constant",
                fibrin ? "2.0e-4" : "5.0",
                Double(0, inf),
                "k0^" + m +
                  " of eq. 14 [1/s per nmol/mm^3] (Table 1: " + (fibrin ? "2.0e-4" : "5.0") + ").");
        declare(prm,
                "Gamma",
                "1",
                Integer(0, 10),
                "Mechanosensitivity exponent gamma^" + m + ", rate ~ IV^gamma (Table 1: 1).");
        declare(prm,
                "Molar mass",
                fibrin ? "340" : "285",
                Double(0, inf),
                "M^" + m + " [kDa = ug/nmol] (Table 1: " + (fibrin ? "340" : "285") + ").");
        declare(prm,
                "True density",
                "1350",
                Anything(),
                "rho_T^" + m +
                  " [ug/mm^3], a positive number or inf (no volume effect). Not in the paper "
                  "(protein, 1350).");
        if (!fibrin)
          declare(prm,
                  "Initial density",
                  "0",
                  Double(0, inf),
                  "Collagen present at t = 0 [ug/mm^3], at most the Reference density: one "
                  "isotropic generation in its natural state in the reference configuration "
                  "(stress free there, whatever the Prestretch). 0: collagen starts empty "
                  "(MODEL.md section 3); thrombosim fit sets it for the tested samples.");
        leave(prm);
      }
    leave(prm);
  }


  void
  declare_parameters(ParameterHandler &prm, const std::vector<std::string> &solute_names)
  {
    parameters_internal::catalog().clear();
    parameters_internal::section_path().clear();
    declare_problem(prm);
    declare_mesh(prm);
    declare_finite_element(prm);
    declare_solutes(prm, solute_names);
    declare_material(prm);
    declare_thrombus(prm);
    declare_point(prm);
    declare_time(prm);
    declare_stages(prm);
    declare_newton(prm);
    declare_linear_solver(prm);
    declare_load_curves(prm);
    declare_boundary_conditions(prm);
    declare_output(prm);
    declare_checkpoint(prm);
  }
} // namespace thrombosim
