/**
 * @file
 * The sections whose parameters io/parameters.h's structs own: each parameters() visits
 * every parameter once (name, member, range, help with the unit; base/parameter_visitor.h),
 * and serves both declare_parameters() and parse_parameters().
 */

#include <thrombosim/base/parameter_visitor.h>
#include <thrombosim/io/parameters.h>

#include "parameters_internal.h"

#include <limits>
#include <string>

namespace thrombosim
{
  namespace
  {
    const double inf = std::numeric_limits<double>::max();
  } // namespace

  void
  Parameters::Thrombus::parameters(ParameterVisitor &v)
  {
    v.enter("Thrombus");
    v.boolean("Fibres",
              fibres,
              "true: every mixture cell is thrombus, with fibrin and collagen on the "
              "45-direction microsphere (MODEL.md section 3) and their kinetics (section 4); "
              "false: ground substance only.");
    matrix.shared_parameters(v);
    v.real("Reactions start",
           reactions_start,
           -inf,
           inf,
           "Time from which fibrin degradation and collagen deposition act [s]; before it the "
           "fibres are elastic (the load steps before day 0).");
    v.text("Plasmin solute",
           plasmin_solute,
           "Name (in Solutes/Names) of the solute that degrades fibrin; empty: the constant "
           "Plasmin concentration below.");
    v.text("Fibroblast solute",
           fibroblast_solute,
           "Name (in Solutes/Names) of the solute that deposits collagen; empty: the constant "
           "Fibroblast concentration below.");
    v.real("Plasmin concentration",
           plasmin_concentration,
           0.,
           inf,
           "c^pl used without a plasmin solute [nmol/mm^3] (Table 1: initial 1.875e-4, blood "
           "2.5e-3).");
    v.real("Fibroblast concentration",
           fibroblast_concentration,
           0.,
           inf,
           "c^fb used without a fibroblast solute [nmol/mm^3] (Table 1 wall: 1e-8).");
    v.real("Active stress",
           active_stress,
           0.,
           parameter_limits::max_coefficient,
           "Platelet tension T^a, sigma^a = T^a b [MPa], at most 1e12 (Table 1: 1.6e-4; 0 in "
           "the sensitivity study).");
    v.text("Active stress curve", active_stress_curve, "Load curve scaling T^a (empty: constant).");
    matrix.family_parameters(v);
    v.leave();
  }
} // namespace thrombosim

namespace thrombosim
{
  using parameter_limits::max_coefficient;
  using parameter_limits::min_shear_modulus;

  void
  Parameters::problem_parameters(ParameterVisitor &v)
  {
    v.enter("Problem");
    v.choice<bool>("Geometry",
                   axisymmetric,
                   {{"3d", false}, {"axisymmetric", true}},
                   "3d, or axisymmetric (r-z plane, x = r >= 0, y = z, hoop terms and 2 pi r "
                   "weighting).");
    v.leave();
  }

  void
  Parameters::FiniteElement::parameters(ParameterVisitor &v)
  {
    v.enter("Finite element");
    v.integer("Displacement degree", degree_u, 1, 4, "Polynomial degree of u.");
    v.integer("Pressure degree", degree_p, 1, 4, "Polynomial degree of p-tilde.");
    v.integer("Concentration degree", degree_c, 1, 4, "Polynomial degree of each solute.");
    v.leave();
  }

  void
  Parameters::Solutes::parameters(ParameterVisitor &v)
  {
    // Names is a list, empty by default; parse_solutes() reads it (io/parameter_parsing.cc).
    std::string names;
    v.text("Names",
           names,
           "Comma-separated solute names (e.g. plasmin, fibroblast); each gets a subsection "
           "'Solutes/<name>' and an unknown effective concentration. Empty: no solutes. A name "
           "is letters, digits and _, not an output column's (time, ux, uy, uz, ur, p, J, "
           "rho_f, rho_c, phi_s, fluid_volume, mixture_volume, solid_volume, fibrin, collagen).");
    v.real("Gas constant", gas_constant, 0., inf, "R [N mm/(nmol K)].");
    v.real("Temperature", temperature, 0., inf, "theta [K]; 0 switches the osmotic terms off.");
    v.real("Osmotic coefficient", osmotic_coefficient, 0., inf, "Phi [-].");
  }

  void
  Parameters::Solute::parameters(ParameterVisitor &v)
  {
    v.enter(name);
    v.real("Molar mass", molar_mass, 0., inf, "M [kDa = ug/nmol] (Table 1: 80).");
    parameters_internal::transport_law(
      v,
      "Diffusivity law",
      parameters_internal::diffusivity_quantity(),
      materials::diffusivity_laws(),
      "The solute's spatial diffusivity (eq. 17, J^-2 b as printed).",
      diffusivity);
    v.real("Free diffusivity",
           d_free,
           0.,
           max_coefficient,
           "d_free [mm^2/s], at most 1e12; 0 means d0 + d1, the reference-state value "
           "(MODEL.md 2).");
    v.real("Initial concentration", initial, 0., inf, "c at t = 0 [nmol/mm^3].");
    // A list, empty by default; parse_solutes() reads it (io/parameter_parsing.cc).
    std::string by_region;
    v.text("Initial concentration by region",
           by_region,
           "Per material id 'id value; ...' [nmol/mm^3], overriding the uniform value in "
           "those regions' cells (a shared node takes the value of the region listed last).");
    v.boolean("Held fixed",
              held_fixed,
              "Keep c at its initial value everywhere (the homogeneous scenarios).");
    v.leave();
  }

  void
  Parameters::Material::parameters(ParameterVisitor &v)
  {
    v.real("Solid volume fraction",
           phi_s0,
           0.,
           0.999,
           "phi_r0^s, referential solid volume fraction [-] (Table 1: 0.2).");
    v.enter("Ground substance");
    v.real("mu",
           mu,
           0.,
           max_coefficient,
           "Shear modulus mu [MPa], 0 to 1e12 (Table 1). 0 is well posed where lambda or "
           "the fibres carry every mode (a fibre-only material at a point, lambda alone in "
           "confined compression); an FE run with mu = lambda = 0 and no fibres is refused, "
           "and one whose stiffness is singular otherwise stops at its first step.");
    v.real(
      "lambda", lambda, 0., max_coefficient, "Lame parameter lambda [MPa], 0 to 1e12 (Table 1).");
    v.leave();
  }

  void
  Parameters::Material::permeability_parameters(ParameterVisitor &v)
  {
    v.enter("Permeability");
    parameters_internal::transport_law(v,
                                       "Law",
                                       parameters_internal::permeability_quantity(),
                                       materials::permeability_laws(),
                                       "Spatial permeability (eq. 16 as printed; the isochoric "
                                       "alternative of MODEL.md section 5).",
                                       permeability);
    v.leave();
  }

  void
  Parameters::SolidRegion::parameters(ParameterVisitor &v)
  {
    v.enter("Solid region");
    v.real("mu",
           mu,
           min_shear_modulus,
           max_coefficient,
           "Shear modulus of the solid-only regions [MPa], 1e-12 to 1e12 (Table 1 wall: 0.1).");
    v.real("lambda",
           lambda,
           0.,
           max_coefficient,
           "Lame parameter of the solid-only regions [MPa], 0 to 1e12 (Law = neo-Hookean: "
           "compressible; the paper's nearly incompressible wall is Law = decoupled "
           "neo-Hookean).");
    v.choice<Law>(
      "Law",
      law,
      {{"neo-Hookean", Law::neo_hookean}, {"decoupled neo-Hookean", Law::decoupled_neo_hookean}},
      "The solid-only regions' law. neo-Hookean: the compressible law with mu and lambda "
      "(eq. 8). decoupled neo-Hookean: the venous wall of MODEL.md section 7, "
      "W = G/2 (J^-2/3 I1 - 3) + K/2 (ln J)^2 of F F^z with the axial prestretch F^z, "
      "with Shear modulus, Bulk modulus, Axial prestretch and Formulation.");
    decoupled.parameters(v);
    v.choice<Formulation>(
      "Formulation",
      formulation,
      {{"three-field", Formulation::three_field}, {"displacement", Formulation::displacement}},
      "Element of the decoupled neo-Hookean wall. three-field: u - pbar - Jbar with pbar, "
      "Jbar discontinuous per cell and condensed (P1 with Displacement degree >= 2, P0 "
      "with 1; doc/theory.md), free of locking. displacement: the plain element, which "
      "locks at K/G = 1e4 (for comparison only).");
    v.leave();
  }

  void
  Parameters::Newton::parameters(ParameterVisitor &v)
  {
    v.enter("Newton");
    v.integer("Max iterations", max_iterations, 1, 1000, "Newton iterations per step.");
    v.real("Residual tolerance",
           residual_tolerance,
           0.,
           1.,
           "Per field: residual norm relative to the largest residual of the run so far "
           "(the first two iterations of each step count).");
    v.real("Update tolerance",
           update_tolerance,
           0.,
           1.,
           "Per field: update norm relative to the field's solution norm.");
    v.real("Absolute residual",
           absolute_residual,
           0.,
           1.,
           "Per field: a residual below this is converged whatever its first value "
           "[N for u, mm^3 for p-tilde].");
    v.boolean("Line search", line_search, "Backtracking on the residual norm.");
    jacobian_reuse.parameters(v);
    v.leave();
  }

  void
  Parameters::LinearSolver::parameters(ParameterVisitor &v)
  {
    v.enter("Linear solver");
    v.selection(
      "Type",
      type,
      {"auto", "direct", "mumps", "klu", "amg", "iterative"},
      "auto: direct up to Amg above unknowns (40000 in 3D, Amg above axisymmetric = 1000000 in "
      "axisymmetry), amg above them (where amg becomes the faster, "
      "doc/performance.md), except with a nearly incompressible solid region (K/G >= 100: direct "
      "at every size: amg does not converge there); the direct solver also takes "
      "over where amg does not converge; direct: KLU for systems below 2000 unknowns on one "
      "rank, MUMPS otherwise; mumps: "
      "MUMPS, the multifrontal sparse LU, distributed over the ranks (through Trilinos "
      "Amesos); klu: KLU (Amesos; the matrix gathered on rank 0); amg: FGMRES with a "
      "field-split preconditioner, one algebraic multigrid V-cycle (Trilinos ML) per "
      "field, the fluid pressure's on the SIMPLE Schur complement (doc/performance.md; "
      "for large 3D meshes); iterative: GMRES with an ILU preconditioner.");
    v.real("Tolerance", tolerance, 0., 1., "amg, iterative: relative residual.");
    v.integer("Max iterations", max_iterations, 1, 1000000, "amg, iterative: iterations.");
    v.integer("Amg above",
              amg_above,
              0,
              2000000000,
              "auto, 3D: the number of unknowns above which amg is used instead of direct (3D "
              "consolidation, one rank: amg/MUMPS time 1.09, 0.88, 0.82 at 25k, 42k, 69k "
              "unknowns; doc/performance.md).");
    v.integer("Amg above axisymmetric",
              amg_above_axisymmetric,
              0,
              2000000000,
              "auto, axisymmetric: the same for r-z meshes, where MUMPS is the faster far longer "
              "(amg/MUMPS time 1.37, 1.27, 1.12, 1.01 at 49k, 135k, 403k, 951k unknowns, amg in "
              "0.40x the memory at 951k; doc/performance.md).");
    v.boolean("Amg reuse",
              amg_reuse,
              "amg: keep the multigrid hierarchies from one solve to the next while they work "
              "(rebuilt when a solve needs over 1.5 times + 2 the iterations of the first one "
              "after the last build, or fails); false: rebuilt for every solve.");
    v.choice<bool>(
      "Amg displacements",
      amg_p_multigrid,
      {{"p-multigrid", true}, {"amg", false}},
      "amg, Displacement degree >= 2: the displacement block's preconditioner. "
      "p-multigrid: Chebyshev smoothing on the element around two AMG V-cycles on its "
      "vertices' (Q1) Galerkin problem, iterations flat under refinement; amg: one AMG "
      "V-cycle on the block itself, whose iterations grow with the mesh "
      "(doc/performance.md). Degree 1: amg either way.");
    v.leave();
  }

  void
  Parameters::Output::parameters(ParameterVisitor &v)
  {
    v.enter("Output");
    v.text("Directory",
           directory,
           "Output folder (created; not empty); -o DIR on the command line replaces it.");
    v.boolean("VTU", vtu, "Write the PVD/VTU time series.");
    v.integer("VTU every",
              vtu_every,
              1,
              1000000,
              "Write VTU every n-th step and at "
              "must-points.");
    // Lists, empty by default; parse_output() reads them (io/parameter_parsing.cc).
    std::string list;
    v.text("Probes",
           list,
           "Named points 'name: x y z; ...' [mm] (axisymmetric: r z) whose u, p-tilde "
           "and J go to probes.csv; a name is letters, digits, '_' and '-', each name once.");
    v.text("Boundary reports",
           list,
           "Boundary ids whose reaction force [N] and fluid outflow [mm^3/s] go to "
           "boundaries.csv.");
    v.boolean("Progress", progress, "One-line progress display on a terminal.");
    v.leave();
  }

  void
  Parameters::Checkpoint::parameters(ParameterVisitor &v)
  {
    v.enter("Checkpoint");
    v.integer("Every steps",
              every_steps,
              0,
              100000000,
              "Write a checkpoint (Output/Directory/checkpoints) after every n-th step; 0: not "
              "by step count.");
    v.real("Every seconds",
           every_seconds,
           0.,
           1e9,
           "Write a checkpoint after the first step that ends this much wall time [s] after "
           "the last one; 0: not by wall time. A signal (SIGINT, SIGTERM, SIGUSR1) and a "
           "run that cannot go on always write one.");
    v.boolean("At must points",
              must_points,
              "Write a checkpoint at every must-point (stage ends, Time/Must points): with the "
              "default Every seconds a killed run loses at most one must-point interval or 15 "
              "minutes of work, whichever is less.");
    v.integer("Keep",
              keep,
              2,
              1000,
              "How many of the newest checkpoints are kept (2 or more: a damaged newest one "
              "leaves an older one to restart from).");
    v.leave();
  }

  void
  Parameters::PointDriver::parameters(ParameterVisitor &v)
  {
    v.enter("Point");
    const char *axes[3] = {"x", "y", "z"};
    for (unsigned int a = 0; a < 3; ++a)
      {
        // Written from the members; parse_point() reads it back (io/parameter_parsing.cc).
        std::string entry = mode[a] + " " + parameters_internal::shortest(value[a]) +
                            (curve[a].empty() ? "" : " " + curve[a]);
        v.text(std::string("Axis ") + axes[a],
               entry,
               std::string("Material-point driver, diagonal F: 'stretch VALUE [curve]' prescribes "
                           "the stretch along ") +
                 axes[a] +
                 " (1 + curve (VALUE - 1)), 'stress VALUE [curve]' the Cauchy normal stress "
                 "[MPa] (traction free: 'stress 0').");
      }
    // A list, empty by default; parse_point() reads it.
    std::string list;
    v.text("Deformation gradient",
           list,
           "Material-point driver: the full F (9 values, row-major) reached as I + curve (F - I); "
           "replaces the Axis entries when given.");
    v.text("Deformation curve", deformation_curve, "Load curve of the Deformation gradient.");
    v.text("Plasmin curve",
           plasmin_curve,
           "Load curve scaling c^pl of the material point (the plasmin solute's initial "
           "concentration, or Thrombus/Plasmin concentration).");
    v.text("Fibroblast curve", fibroblast_curve, "Load curve scaling c^fb, likewise.");
    v.text("Output file",
           output_file,
           "CSV of the material-point driver: a relative path is in the output directory, an "
           "absolute one is used as it is; its folder is created. Per-direction tables go "
           "beside it.");
    v.leave();
  }

  void
  Parameters::Time::parameters(ParameterVisitor &v)
  {
    v.enter("Time");
    v.real("End time", end_time, 0., inf, "End of the simulation [s].");
    v.real("Initial step", initial_step, 0., inf, "First time step [s].");
    v.real("Minimum step", min_step, 0., inf, "Smallest step before giving up [s].");
    v.real("Maximum step", max_step, 0., inf, "Largest step [s].");
    v.real("Growth factor", growth, 1., 10., "Step growth after an easy step.");
    v.real("Cutback factor", cutback, 0.01, 0.99, "Step reduction after a failure.");
    v.integer("Easy iterations",
              easy_iterations,
              0,
              100,
              "A step that converged in at most this many Newton iterations grows.");
    // A list, empty by default; parse_time() reads it (io/parameter_parsing.cc).
    std::string list;
    v.text("Must points", list, "Times that are hit exactly [s], comma separated.");
    v.integer("Maximum steps",
              max_steps,
              1,
              std::numeric_limits<int>::max(),
              "A run that would need more time steps (at Maximum step, or taken) stops with "
              "a message: a guard against an End time or a Maximum step off by orders.");
    v.choice<unsigned int>(
      "Integrator",
      order,
      {{"backward Euler", 1u}, {"BDF2", 2u}},
      "The time integration of the storage terms (J - phi_s, (J - phi_s) c): backward Euler "
      "(first order; the paper's and FEBio's) or BDF2 with variable steps (second order, "
      "L-stable; its first step, and the first after a stage sets solutes, is backward "
      "Euler; a step is at most twice the one before). With BDF2 use Thrombus/Reaction "
      "integration = trapezoidal, so that the fibres are second order too. Not in the paper.");
    v.real("Tolerance",
           tolerance,
           0.,
           1.,
           "The error a run may make, relative to each field's largest norm in the run (as "
           "Newton's norms), estimated each step by Milne's device (the solution against the "
           "extrapolation of the last ones): a step to t may make tolerance dt / (t - start), "
           "about 2.3 tolerance per decade of time; a step above it is redone smaller, the "
           "next step follows from it, growing at most by the Growth factor, from the Initial "
           "step. 0: the step is chosen by Newton's iterations (Growth factor, Easy "
           "iterations, Cutback factor). Not in the paper.");
    v.boolean("Reset step at must points",
              reset_at_must_points,
              "After a must-point (load-curve points included) restart from the initial "
              "step: loads change their rate there.");
    v.leave();
  }

  void
  Parameters::Mesh::shared_parameters(ParameterVisitor &v)
  {
    v.integer("Global refinements", refinements, 0, 10, "Uniform refinements.");
    v.boolean("Check size",
              check_size,
              "Estimate the cells, dofs and memory of the mesh before building it and refuse "
              "one that would not fit in this machine's memory (false: go on regardless).");
    v.real("Distortion",
           distortion,
           0.,
           0.4,
           "Random vertex displacement as a fraction of the cell size (tests).");
    // Lists, empty by default; parse_mesh() reads them (io/parameter_parsing.cc).
    std::string list;
    v.text("Region boxes",
           list,
           "Material ids by box 'id: xmin xmax ymin ymax [zmin zmax]; ...' [mm]: cells whose "
           "centre lies inside get the id (later boxes win). Gmsh meshes carry their own.");
    v.text("Solid regions",
           list,
           "Material ids whose cells are solid only (displacement, no fluid or solutes: a "
           "vessel wall). Their interface with the mixture is impermeable.");
    v.integer("Interface id",
              interface_id,
              0,
              255,
              "A boundary id that names the mixture/solid interface in 'Boundary "
              "conditions/Concentration' (e.g. cells entering from the wall).");
  }
} // namespace thrombosim
