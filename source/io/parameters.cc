#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/types.h>

#include <thrombosim/base/exceptions.h>
#include <thrombosim/base/text.h>
#include <thrombosim/io/parameters.h>
#include <thrombosim/io/stages.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

namespace thrombosim
{
  using dealii::ParameterHandler;
  using dealii::Patterns::Anything;
  using dealii::Patterns::Bool;
  using dealii::Patterns::Double;
  using dealii::Patterns::Integer;
  using dealii::Patterns::Selection;

  namespace
  {
    const double inf = Double::max_double_value;

    /**
     * The largest modulus, stress or transport coefficient accepted [MPa, mm^4/(N s),
     * mm^2/s]: 1e12 MPa is a thousand times diamond's shear modulus, and a product of two such
     * values (the tangent times a length scale squared) still fits a double.
     */
    const double max_coefficient = 1e12;
    /**
     * The smallest shear modulus [MPa]: with mu -> 0 the deviatoric stiffness vanishes and the
     * linear system is singular (1e-400 reads as 0).
     */
    const double min_shear_modulus = 1e-12;

    /** The largest boundary id: numbers::internal_face_boundary_id is reserved by deal.II. */
    const unsigned long max_boundary_id = dealii::numbers::internal_face_boundary_id - 1ul;
    /** The largest material id: numbers::invalid_material_id is reserved by deal.II. */
    const unsigned long max_material_id = dealii::numbers::invalid_material_id - 1ul;

    /**
     * One id: decimal digits only (no sign, point or exponent), at most @p max. InputError
     * naming @p where otherwise.
     */
    unsigned int
    parse_id(const std::string &word, const std::string &where, const unsigned long max)
    {
      const std::string w  = trim(word);
      bool              ok = !w.empty() && w.size() <= 10;
      for (const char c : w)
        ok = ok && std::isdigit(static_cast<unsigned char>(c));
      if (ok)
        ok = std::stoul(w) <= max;
      if (!ok)
        throw InputError(where + ": '" + w + "' is not an id (allowed: an integer 0 to " +
                         std::to_string(max) + ")");
      return static_cast<unsigned int>(std::stoul(w));
    }

    /** Ids separated by commas or blanks, each as parse_id(), none twice. */
    std::vector<unsigned int>
    parse_id_list(const std::string &text, const std::string &where, const unsigned long max)
    {
      std::string t = text;
      for (char &c : t)
        if (c == ',')
          c = ' ';
      std::vector<unsigned int> out;
      for (const std::string &w : words(t))
        {
          const unsigned int id = parse_id(w, where, max);
          for (const unsigned int other : out)
            if (other == id)
              throw InputError(where + ": id " + w + " is listed twice");
          out.push_back(id);
        }
      return out;
    }

    /** "id component value [curve]" entries separated by ';'. */
    std::vector<BoundaryEntry>
    parse_entries(const std::string &text, const std::string &name, const bool with_component)
    {
      std::vector<BoundaryEntry> out;
      for (const std::string &entry : split(text, ';'))
        {
          const std::vector<std::string> w = words(entry);
          const std::size_t              n = with_component ? 3 : 2;
          if (w.size() < n || w.size() > n + 1)
            throw InputError("Boundary conditions/" + name + ": entry '" + entry + "' must read '" +
                             (with_component ? "id component value [curve]" : "id value [curve]") +
                             "'");
          BoundaryEntry e;
          e.boundary_id =
            parse_id(w[0], "Boundary conditions/" + name + ": boundary id", max_boundary_id);
          if (with_component)
            e.component = w[1];
          e.value = parse_numbers(w[n - 1], "Boundary conditions/" + name + " value")[0];
          if (w.size() == n + 1)
            e.curve = w[n];
          out.push_back(e);
        }
      return out;
    }
  } // namespace

  namespace
  {
    /** What declare_parameters() declared, in order, for the reference listing. */
    std::vector<ParameterDescription> &
    catalog()
    {
      static std::vector<ParameterDescription> c;
      return c;
    }

    std::vector<std::string> &
    section_path()
    {
      static std::vector<std::string> p;
      return p;
    }

    void
    enter(ParameterHandler &prm, const std::string &name)
    {
      prm.enter_subsection(name);
      section_path().push_back(name);
    }

    void
    leave(ParameterHandler &prm)
    {
      prm.leave_subsection();
      section_path().pop_back();
    }

    void
    declare(ParameterHandler                    &prm,
            const std::string                   &name,
            const std::string                   &default_value,
            const dealii::Patterns::PatternBase &pattern,
            const std::string                   &help)
    {
      prm.declare_entry(name, default_value, pattern, help);
      std::string section;
      for (const auto &s : section_path())
        section += (section.empty() ? "" : "/") + s;
      catalog().push_back({section,
                           name,
                           default_value,
                           pattern.description(dealii::Patterns::PatternBase::OutputStyle::Text),
                           help});
    }
  } // namespace

  void
  declare_parameters(ParameterHandler &prm, const std::vector<std::string> &solute_names)
  {
    catalog().clear();
    section_path().clear();
    enter(prm, "Problem");
    declare(prm,
            "Geometry",
            "3d",
            Selection("3d|axisymmetric"),
            "3d, or axisymmetric (r-z plane, x = r >= 0, y = z, hoop terms and 2 pi r "
            "weighting).");
    leave(prm);

    enter(prm, "Mesh");
    declare(prm,
            "Type",
            "box",
            Selection("box|annulus|quarter annulus|quarter cylinder|vessel|gmsh"),
            "Built-in generator or a Gmsh file. box: boundary ids 0/1 at x min/max, "
            "2/3 at y min/max, 4/5 at z min/max (axisymmetric: 0/1 at r min/max, 2/3 "
            "at z min/max). annulus (axisymmetric rectangle [inner, outer] x "
            "[0, length], ids as box). quarter annulus / quarter cylinder (3D, "
            "x,y >= 0, z in [0, length]): 0 inner surface, 1 outer surface, 2 plane "
            "x = 0, 3 plane y = 0, 4 z = 0, 5 z = length. vessel (the occlusive thrombus: "
            "subsection Vessel; axisymmetric r-z half section, or the 3D quarter segment): "
            "material 0 thrombus, 1 wall; 0 mid-plane z = 0, 1 axis r = 0 (axisymmetric), 2 "
            "blood surface of the thrombus, 3 inner wall surface beyond the thrombus, 4 outer "
            "wall surface, 5 wall end, 6/7 planes x = 0 / y = 0 (3D).");
    declare(prm,
            "File",
            "",
            Anything(),
            "Gmsh .msh file (Type = gmsh); physical tags become boundary and material ids. A "
            "relative path is relative to the folder of the parameter file.");
    declare(prm, "Box size", "1, 1, 1", Anything(), "Box edge lengths in x, y(, z) [mm].");
    declare(prm, "Box subdivisions", "1, 1, 4", Anything(), "Cells per box edge.");
    declare(prm, "Inner radius", "0", Double(0, inf), "Annulus inner radius [mm].");
    declare(prm, "Outer radius", "1", Double(0, inf), "Annulus/cylinder outer radius [mm].");
    declare(prm, "Length", "1", Double(0, inf), "Annulus/cylinder length along z [mm].");
    declare(prm, "Radial cells", "4", Integer(1, 10000), "Cells across the radius.");
    declare(prm, "Axial cells", "4", Integer(1, 10000), "Cells along the length.");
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
    enter(prm, "Vessel");
    declare(prm, "Thrombus radius", "0.6", Double(0, inf), "= inner wall radius [mm] (Table 1).");
    declare(prm,
            "Thrombus half length",
            "2",
            Double(0, inf),
            "Half the thrombus length, the mid-plane at z = 0 [mm] (Table 1: length 4).");
    declare(prm, "Wall thickness", "0.1", Double(0, inf), "[mm] (Table 1).");
    declare(prm,
            "Wall half length",
            "4",
            Double(0, inf),
            "Half the modelled vein length [mm] (Table 1: length 8).");
    declare(prm, "Thrombus radial cells", "6", Integer(1, 10000), "Cells along a radius.");
    declare(prm, "Wall radial cells", "2", Integer(1, 10000), "Cells through the wall.");
    declare(prm, "Thrombus axial cells", "8", Integer(1, 10000), "Cells along z in the thrombus.");
    declare(prm,
            "Wall axial cells",
            "4",
            Integer(1, 10000),
            "Cells along z in the wall beyond the thrombus.");
    declare(prm,
            "Grading",
            "1",
            Double(1, 1000),
            "Largest over smallest cell of each graded row: cells shrink toward the wall and "
            "toward the blood surface (1: uniform).");
    leave(prm);
    leave(prm);

    enter(prm, "Finite element");
    declare(prm, "Displacement degree", "2", Integer(1, 4), "Polynomial degree of u.");
    declare(prm, "Pressure degree", "1", Integer(1, 4), "Polynomial degree of p-tilde.");
    declare(prm, "Concentration degree", "1", Integer(1, 4), "Polynomial degree of each solute.");
    leave(prm);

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
        declare(prm,
                "d0",
                "0",
                Double(0, max_coefficient),
                "d0 of d = d0 I + d1 J^-2 b [mm^2/s], at most 1e12 (eq. 17).");
        declare(prm, "d1", "0", Double(0, max_coefficient), "d1 [mm^2/s], at most 1e12 (eq. 17).");
        declare(prm,
                "Diffusivity law",
                "J^-2 b",
                Selection("J^-2 b|isochoric"),
                "d = d0 I + d1 J^-2 b (eq. 17 as printed) or d0 I + d1 J^-2/3 b.");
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
            Double(min_shear_modulus, max_coefficient),
            "Shear modulus mu [MPa], 1e-12 to 1e12 (Table 1).");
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
    declare(prm,
            "Shear modulus",
            "0.1",
            Double(min_shear_modulus, max_coefficient),
            "G of the decoupled neo-Hookean wall [MPa], 1e-12 to 1e12 (Table 1 wall: 0.1).");
    declare(prm,
            "Bulk modulus",
            "1000",
            Double(min_shear_modulus, max_coefficient),
            "K of the decoupled neo-Hookean wall [MPa], 1e-12 to 1e12 (Table 1 wall: 1000, "
            "K/G = 1e4).");
    declare(prm,
            "Axial prestretch",
            "1.0",
            Double(0.1, 10),
            "lambda^z of the decoupled neo-Hookean wall's reference configuration [-]: the "
            "stress is that of F F^z, F^z = lambda^z N N + (lambda^z)^-1/2 (I - N N), N the "
            "vessel axis (z; y of the axisymmetric r-z plane). 1: none; Table 1: 1.7.");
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
    declare(prm,
            "Law",
            "J^-2 b",
            Selection("J^-2 b|isochoric"),
            "Spatial permeability k = p0 I + p1 J^-2 b (eq. 16 as printed) or the "
            "isochoric alternative k = p0 I + p1 J^-2/3 b (MODEL.md section 5).");
    declare(
      prm, "p0", "0", Double(0, max_coefficient), "p0 [mm^4/(N s)], at most 1e12 (Table 1: 0).");
    declare(prm,
            "p1",
            "0.91",
            Double(0, max_coefficient),
            "p1 [mm^4/(N s)], at most 1e12 (Table 1: 0.91).");
    leave(prm);
    leave(prm);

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
        leave(prm);
      }
    leave(prm);

    enter(prm, "Point");
    for (const char *axis : {"x", "y", "z"})
      declare(prm,
              std::string("Axis ") + axis,
              std::string(axis) == "z" ? "stress 0" : "stretch 1",
              Anything(),
              std::string("Material-point driver, diagonal F: 'stretch VALUE [curve]' prescribes "
                          "the stretch along ") +
                axis +
                " (1 + curve (VALUE - 1)), 'stress VALUE [curve]' the Cauchy normal stress "
                "[MPa] (traction free: 'stress 0').");
    declare(prm,
            "Deformation gradient",
            "",
            Anything(),
            "Material-point driver: the full F (9 values, row-major) reached as I + curve (F - I); "
            "replaces the Axis entries when given.");
    declare(prm, "Deformation curve", "", Anything(), "Load curve of the Deformation gradient.");
    declare(prm,
            "Plasmin curve",
            "",
            Anything(),
            "Load curve scaling c^pl of the material point (the plasmin solute's initial "
            "concentration, or Thrombus/Plasmin concentration).");
    declare(prm, "Fibroblast curve", "", Anything(), "Load curve scaling c^fb, likewise.");
    declare(prm,
            "Output file",
            "point.csv",
            Anything(),
            "CSV of the material-point driver: a relative path is in the output directory, an "
            "absolute one is used as it is; its folder is created. Per-direction tables go "
            "beside it.");
    leave(prm);

    enter(prm, "Time");
    declare(prm, "End time", "1", Double(0, inf), "End of the simulation [s].");
    declare(prm, "Initial step", "0.1", Double(0, inf), "First time step [s].");
    declare(prm, "Minimum step", "1e-6", Double(0, inf), "Smallest step before giving up [s].");
    declare(prm, "Maximum step", "1", Double(0, inf), "Largest step [s].");
    declare(prm, "Growth factor", "1.5", Double(1, 10), "Step growth after an easy step.");
    declare(prm, "Cutback factor", "0.5", Double(0.01, 0.99), "Step reduction after a failure.");
    declare(prm,
            "Easy iterations",
            "4",
            Integer(0, 100),
            "A step that converged in at most this many Newton iterations grows.");
    declare(prm, "Must points", "", Anything(), "Times that are hit exactly [s], comma separated.");
    declare(prm,
            "Maximum steps",
            "1000000",
            Integer(1),
            "A run that would need more time steps (at Maximum step, or taken) stops with "
            "a message: a guard against an End time or a Maximum step off by orders.");
    declare(prm,
            "Reset step at must points",
            "true",
            Bool(),
            "After a must-point (load-curve points included) restart from the initial "
            "step: loads change their rate there.");
    leave(prm);

    enter(prm, "Stages");
    declare(prm,
            "List",
            "",
            Anything(),
            "Load stages run one after the other before t = 0 (reactions off unless said): "
            "'name: duration[, step INITIAL MAX][, ramp CURVE TIME][, on CURVE][, set "
            "SOLUTE][, reactions]; ...' [s]. A stage defines the load curves it ramps (0 "
            "before it, 1 after the ramp) or switches on (0 -> 1 at its start); 'set' puts a "
            "solute at its initial concentration in the mixture at the stage start (0 "
            "before). Must-points at every stage boundary. Empty: no stages.");
    leave(prm);

    enter(prm, "Newton");
    declare(prm, "Max iterations", "15", Integer(1, 1000), "Newton iterations per step.");
    declare(prm,
            "Residual tolerance",
            "1e-8",
            Double(0, 1),
            "Per field: residual norm relative to the largest residual of the run so far "
            "(the first two iterations of each step count).");
    declare(prm,
            "Update tolerance",
            "1e-8",
            Double(0, 1),
            "Per field: update norm relative to the field's solution norm.");
    declare(prm,
            "Absolute residual",
            "1e-13",
            Double(0, 1),
            "Per field: a residual below this is converged whatever its first value "
            "[N for u, mm^3 for p-tilde].");
    declare(prm, "Line search", "true", Bool(), "Backtracking on the residual norm.");
    leave(prm);

    enter(prm, "Linear solver");
    declare(prm,
            "Type",
            "direct",
            Selection("direct|iterative"),
            "direct: sparse LU (Trilinos Amesos KLU, any number of ranks); "
            "iterative: GMRES with an ILU preconditioner.");
    declare(prm, "Tolerance", "1e-10", Double(0, 1), "Iterative: relative residual.");
    declare(prm, "Max iterations", "2000", Integer(1, 1000000), "Iterative: iterations.");
    leave(prm);

    enter(prm, "Load curves");
    declare(prm,
            "Curves",
            "",
            Anything(),
            "Piecewise-linear curves 'name: t v, t v, ...; name2: ...' [s, -]; held "
            "constant outside their points, whose times are must-points.");
    leave(prm);

    enter(prm, "Boundary conditions");
    declare(prm,
            "Displacement",
            "",
            Anything(),
            "Prescribed displacement 'id component value [curve]; ...' [mm]; "
            "component x|y|z (axisymmetric r|z). In axisymmetric runs u_r = 0 on the "
            "axis is added automatically.");
    declare(prm,
            "Pressure",
            "",
            Anything(),
            "Normal pressure (follower load, traction -p n) 'id value [curve]; ...' [MPa].");
    declare(prm,
            "Fluid pressure",
            "",
            Anything(),
            "Prescribed fluid pressure p of a bath 'id value [curve]; ...' [MPa] (gauge, not "
            "p-tilde): the boundary's p-tilde is set to p - R theta Phi sum c*, c* the "
            "boundary's prescribed (or held) concentrations (MODEL.md section 7); 0 = free "
            "draining.");
    declare(prm,
            "Concentration",
            "",
            Anything(),
            "Prescribed concentration 'id solute value [curve]; ...' [nmol/mm^3]; a curve "
            "that is 0 switches it off (no flux then). Unlisted boundaries: no solute flux.");
    declare(prm,
            "Solute flux",
            "",
            Anything(),
            "Prescribed outward referential solute flux 'id solute value [curve]; ...' "
            "[nmol/(mm^2 s)].");
    declare(prm,
            "Fluid flux",
            "",
            Anything(),
            "Prescribed outward referential fluid flux W.N 'id value [curve]; ...' "
            "[mm/s]. Boundaries without a fluid condition are impermeable.");
    leave(prm);

    enter(prm, "Output");
    declare(prm,
            "Directory",
            "output",
            Anything(),
            "Output folder (created; not empty); -o DIR on the command line replaces it.");
    declare(prm, "VTU", "true", Bool(), "Write the PVD/VTU time series.");
    declare(prm,
            "VTU every",
            "1",
            Integer(1, 1000000),
            "Write VTU every n-th step and at "
            "must-points.");
    declare(prm,
            "Probes",
            "",
            Anything(),
            "Named points 'name: x y z; ...' [mm] (axisymmetric: r z) whose u, p-tilde "
            "and J go to probes.csv; a name is letters, digits, '_' and '-', each name once.");
    declare(prm,
            "Boundary reports",
            "",
            Anything(),
            "Boundary ids whose reaction force [N] and fluid outflow [mm^3/s] go to "
            "boundaries.csv.");
    declare(prm, "Progress", "true", Bool(), "One-line progress display on a terminal.");
    leave(prm);
  }

  Parameters
  parse_parameters(ParameterHandler &prm)
  {
    Parameters p;
    prm.enter_subsection("Problem");
    p.axisymmetric = prm.get("Geometry") == "axisymmetric";
    prm.leave_subsection();

    prm.enter_subsection("Mesh");
    p.mesh.type     = prm.get("Type");
    p.mesh.file     = prm.get("File");
    p.mesh.box_size = parse_numbers(prm.get("Box size"), "Mesh/Box size");
    for (const double s : parse_numbers(prm.get("Box subdivisions"), "Mesh/Box subdivisions"))
      {
        if (s < 1 || s != static_cast<unsigned int>(s))
          throw InputError("Mesh/Box subdivisions: '" + std::to_string(s) +
                           "' must be a positive integer");
        p.mesh.box_subdivisions.push_back(static_cast<unsigned int>(s));
      }
    for (const double s : p.mesh.box_size)
      if (!(s > 0))
        throw InputError("Mesh/Box size: every edge length must be positive");
    p.mesh.inner_radius = prm.get_double("Inner radius");
    p.mesh.outer_radius = prm.get_double("Outer radius");
    p.mesh.length       = prm.get_double("Length");
    p.mesh.radial_cells = prm.get_integer("Radial cells");
    p.mesh.axial_cells  = prm.get_integer("Axial cells");
    p.mesh.refinements  = prm.get_integer("Global refinements");
    p.mesh.distortion   = prm.get_double("Distortion");
    for (const std::string &entry : split(prm.get("Region boxes"), ';'))
      {
        const auto colon = entry.find(':');
        if (colon == std::string::npos)
          throw InputError("Mesh/Region boxes: entry '" + entry +
                           "' must read 'id: xmin xmax ymin ymax [zmin zmax]'");
        Parameters::Mesh::RegionBox box;
        box.id       = parse_id(entry.substr(0, colon), "Mesh/Region boxes: material id", 255);
        const auto v = parse_numbers(entry.substr(colon + 1), "Mesh/Region boxes");
        if (v.size() != 4 && v.size() != 6)
          throw InputError("Mesh/Region boxes: entry '" + entry +
                           "' needs an id 0..255 and 4 (2D) or 6 (3D) bounds");
        for (unsigned int d = 0; d < v.size() / 2; ++d)
          {
            box.lo[d] = v[2 * d];
            box.hi[d] = v[2 * d + 1];
          }
        p.mesh.region_boxes.push_back(box);
      }
    p.mesh.solid_regions =
      parse_id_list(prm.get("Solid regions"), "Mesh/Solid regions: material id", max_material_id);
    p.mesh.interface_id = prm.get_integer("Interface id");
    p.mesh.check_size   = prm.get_bool("Check size");
    prm.enter_subsection("Vessel");
    auto &v                = p.mesh.vessel;
    v.thrombus_radius      = prm.get_double("Thrombus radius");
    v.thrombus_half_length = prm.get_double("Thrombus half length");
    v.wall_thickness       = prm.get_double("Wall thickness");
    v.wall_half_length     = prm.get_double("Wall half length");
    v.n_radial_thrombus    = prm.get_integer("Thrombus radial cells");
    v.n_radial_wall        = prm.get_integer("Wall radial cells");
    v.n_axial_thrombus     = prm.get_integer("Thrombus axial cells");
    v.n_axial_wall         = prm.get_integer("Wall axial cells");
    v.grading              = prm.get_double("Grading");
    prm.leave_subsection();
    prm.leave_subsection();

    prm.enter_subsection("Finite element");
    p.fe.degree_u = prm.get_integer("Displacement degree");
    p.fe.degree_p = prm.get_integer("Pressure degree");
    p.fe.degree_c = prm.get_integer("Concentration degree");
    prm.leave_subsection();

    prm.enter_subsection("Solutes");
    p.solutes.gas_constant        = prm.get_double("Gas constant");
    p.solutes.temperature         = prm.get_double("Temperature");
    p.solutes.osmotic_coefficient = prm.get_double("Osmotic coefficient");
    for (const std::string &name : split(prm.get("Names"), ','))
      {
        Parameters::Solute sol;
        sol.name = name;
        prm.enter_subsection(name);
        sol.molar_mass = prm.get_double("Molar mass");
        sol.d0         = prm.get_double("d0");
        sol.d1         = prm.get_double("d1");
        sol.isochoric  = prm.get("Diffusivity law") == "isochoric";
        sol.d_free     = prm.get_double("Free diffusivity");
        if (sol.d_free == 0.)
          sol.d_free = sol.d0 + sol.d1;
        sol.initial = prm.get_double("Initial concentration");
        for (const std::string &entry : split(prm.get("Initial concentration by region"), ';'))
          {
            const std::string where = "Solutes/" + name + "/Initial concentration by region";
            const std::vector<std::string> w = words(entry);
            const std::vector<double>      v =
              w.size() == 2 ? parse_numbers(w[1], where) : std::vector<double>();
            if (v.size() != 1 || v[0] < 0)
              throw InputError(where + ": entry '" + entry +
                               "' must read 'id value' with id 0..255 and value >= 0");
            sol.initial_by_region.emplace_back(parse_id(w[0], where + ": material id", 255), v[0]);
          }
        sol.held_fixed = prm.get_bool("Held fixed");
        prm.leave_subsection();
        if (!(sol.d_free > 0.) && !sol.held_fixed)
          throw InputError("Solutes/" + name +
                           ": d0 + d1 (or Free diffusivity) must be positive, or Held fixed "
                           "true (each name in Solutes/Names needs its subsection 'Solutes/" +
                           name + "' to set them)");
        if (!(sol.d_free > 0.))
          sol.d_free = 1.;
        p.solutes.list.push_back(sol);
      }
    prm.leave_subsection();

    prm.enter_subsection("Material");
    p.material.phi_s0 = prm.get_double("Solid volume fraction");
    prm.enter_subsection("Ground substance");
    p.material.mu     = prm.get_double("mu");
    p.material.lambda = prm.get_double("lambda");
    prm.leave_subsection();
    prm.enter_subsection("Solid region");
    p.solid_region.mu               = prm.get_double("mu");
    p.solid_region.lambda           = prm.get_double("lambda");
    p.solid_region.law              = prm.get("Law") == "decoupled neo-Hookean" ?
                                        Parameters::SolidRegion::Law::decoupled_neo_hookean :
                                        Parameters::SolidRegion::Law::neo_hookean;
    p.solid_region.shear_modulus    = prm.get_double("Shear modulus");
    p.solid_region.bulk_modulus     = prm.get_double("Bulk modulus");
    p.solid_region.axial_prestretch = prm.get_double("Axial prestretch");
    p.solid_region.formulation      = prm.get("Formulation") == "displacement" ?
                                        Parameters::SolidRegion::Formulation::displacement :
                                        Parameters::SolidRegion::Formulation::three_field;
    for (const auto &[name, value] : {std::make_pair("Shear modulus", p.solid_region.shear_modulus),
                                      std::make_pair("Bulk modulus", p.solid_region.bulk_modulus)})
      if (!(value > 0.))
        throw InputError(std::string("Material/Solid region/") + name + ": " +
                         std::to_string(value) + " is not allowed; it must be > 0 [MPa]");
    prm.leave_subsection();
    prm.enter_subsection("Permeability");
    p.material.permeability_law = prm.get("Law");
    p.material.p0               = prm.get_double("p0");
    p.material.p1               = prm.get_double("p1");
    prm.leave_subsection();
    prm.leave_subsection();

    prm.enter_subsection("Thrombus");
    {
      auto &t                    = p.thrombus;
      t.fibres                   = prm.get_bool("Fibres");
      t.tension_only             = prm.get_bool("Tension only");
      t.merge_tolerance          = prm.get_double("Generation merge tolerance");
      t.reactions_start          = prm.get_double("Reactions start");
      t.plasmin_solute           = trim(prm.get("Plasmin solute"));
      t.fibroblast_solute        = trim(prm.get("Fibroblast solute"));
      t.plasmin_concentration    = prm.get_double("Plasmin concentration");
      t.fibroblast_concentration = prm.get_double("Fibroblast concentration");
      t.active_stress            = prm.get_double("Active stress");
      t.active_stress_curve      = trim(prm.get("Active stress curve"));
      for (const bool fibrin : {true, false})
        {
          const std::string name = fibrin ? "Fibrin" : "Collagen";
          prm.enter_subsection(name);
          Parameters::Fibre &f = fibrin ? t.fibrin : t.collagen;
          f.k1                 = prm.get_double("k1");
          f.k2                 = prm.get_double("k2");
          f.prestretch         = prm.get_double("Prestretch");
          f.rho0               = prm.get_double("Reference density");
          f.rate               = prm.get_double("Rate constant");
          f.gamma              = prm.get_integer("Gamma");
          f.molar_mass         = prm.get_double("Molar mass");
          const std::string rt = trim(prm.get("True density"));
          if (rt == "inf" || rt == "infinity")
            f.true_density = std::numeric_limits<double>::infinity();
          else
            {
              const std::vector<double> v = parse_numbers(rt, "Thrombus/" + name + "/True density");
              if (v.size() != 1 || !(v[0] > 0.))
                throw InputError("Thrombus/" + name + "/True density: '" + rt +
                                 "' must be a positive number or inf");
              f.true_density = v[0];
            }
          if (!(f.rho0 > 0.) || !(f.molar_mass > 0.))
            throw InputError("Thrombus/" + name +
                             ": Reference density and Molar mass must be positive");
          prm.leave_subsection();
        }
      for (const auto &[solute, what] : {std::make_pair(t.plasmin_solute, "Plasmin solute"),
                                         std::make_pair(t.fibroblast_solute, "Fibroblast solute")})
        if (!solute.empty())
          {
            bool known = false;
            for (const auto &sol : p.solutes.list)
              known = known || sol.name == solute;
            if (!known)
              throw InputError(std::string("Thrombus/") + what + ": '" + solute +
                               "' is not in Solutes/Names");
          }
    }
    prm.leave_subsection();

    prm.enter_subsection("Point");
    {
      const char *axes[3] = {"x", "y", "z"};
      for (unsigned int a = 0; a < 3; ++a)
        {
          const std::string              where = std::string("Point/Axis ") + axes[a];
          const std::vector<std::string> w     = words(prm.get(std::string("Axis ") + axes[a]));
          if (w.size() < 2 || w.size() > 3 || (w[0] != "stretch" && w[0] != "stress"))
            throw InputError(where + ": '" + prm.get(std::string("Axis ") + axes[a]) +
                             "' must read 'stretch VALUE [curve]' or 'stress VALUE [curve]'");
          p.point.mode[a]  = w[0];
          p.point.value[a] = parse_numbers(w[1], where)[0];
          p.point.curve[a] = w.size() == 3 ? w[2] : "";
          if (w[0] == "stretch" && !(p.point.value[a] > 0.))
            throw InputError(where + ": the stretch must be positive");
        }
      p.point.deformation_gradient =
        parse_numbers(prm.get("Deformation gradient"), "Point/Deformation gradient");
      if (!p.point.deformation_gradient.empty() && p.point.deformation_gradient.size() != 9)
        throw InputError("Point/Deformation gradient: needs 9 values (row-major), got " +
                         std::to_string(p.point.deformation_gradient.size()));
      p.point.deformation_curve = trim(prm.get("Deformation curve"));
      p.point.plasmin_curve     = trim(prm.get("Plasmin curve"));
      p.point.fibroblast_curve  = trim(prm.get("Fibroblast curve"));
      p.point.output_file       = trim(prm.get("Output file"));
      if (p.point.output_file.empty())
        throw InputError("Point/Output file: must not be empty");
    }
    prm.leave_subsection();

    prm.enter_subsection("Time");
    p.time.end_time             = prm.get_double("End time");
    p.time.initial_step         = prm.get_double("Initial step");
    p.time.min_step             = prm.get_double("Minimum step");
    p.time.max_step             = prm.get_double("Maximum step");
    p.time.growth               = prm.get_double("Growth factor");
    p.time.cutback              = prm.get_double("Cutback factor");
    p.time.easy_iterations      = prm.get_integer("Easy iterations");
    p.time.must_points          = parse_numbers(prm.get("Must points"), "Time/Must points");
    p.time.reset_at_must_points = prm.get_bool("Reset step at must points");
    p.time.max_steps            = prm.get_integer("Maximum steps");
    prm.leave_subsection();
    prm.enter_subsection("Stages");
    p.stages = parse_stages(prm.get("List"));
    prm.leave_subsection();

    prm.enter_subsection("Newton");
    p.newton.max_iterations     = prm.get_integer("Max iterations");
    p.newton.residual_tolerance = prm.get_double("Residual tolerance");
    p.newton.update_tolerance   = prm.get_double("Update tolerance");
    p.newton.absolute_residual  = prm.get_double("Absolute residual");
    p.newton.line_search        = prm.get_bool("Line search");
    prm.leave_subsection();

    prm.enter_subsection("Linear solver");
    p.solver.type           = prm.get("Type");
    p.solver.tolerance      = prm.get_double("Tolerance");
    p.solver.max_iterations = prm.get_integer("Max iterations");
    prm.leave_subsection();

    prm.enter_subsection("Load curves");
    p.load_curves = prm.get("Curves");
    prm.leave_subsection();

    prm.enter_subsection("Boundary conditions");
    p.bc.displacement   = parse_entries(prm.get("Displacement"), "Displacement", true);
    p.bc.pressure       = parse_entries(prm.get("Pressure"), "Pressure", false);
    p.bc.fluid_pressure = parse_entries(prm.get("Fluid pressure"), "Fluid pressure", false);
    p.bc.fluid_flux     = parse_entries(prm.get("Fluid flux"), "Fluid flux", false);
    p.bc.concentration  = parse_entries(prm.get("Concentration"), "Concentration", true);
    p.bc.solute_flux    = parse_entries(prm.get("Solute flux"), "Solute flux", true);
    for (const auto *list : {&p.bc.concentration, &p.bc.solute_flux})
      for (const BoundaryEntry &e : *list)
        {
          bool known = false;
          for (const auto &sol : p.solutes.list)
            known = known || sol.name == e.component;
          if (!known)
            throw InputError("Boundary conditions: boundary " + std::to_string(e.boundary_id) +
                             " names solute '" + e.component +
                             "', which 'Solutes/Names' does not list");
        }
    prm.leave_subsection();

    prm.enter_subsection("Output");
    p.output.directory = prm.get("Directory");
    p.output.vtu       = prm.get_bool("VTU");
    p.output.vtu_every = prm.get_integer("VTU every");
    for (const std::string &entry : split(prm.get("Probes"), ';'))
      {
        const auto colon = entry.find(':');
        if (colon == std::string::npos)
          throw InputError("Output/Probes: entry '" + entry + "' must read 'name: x y z'");
        ProbePoint pp;
        pp.name = trim(entry.substr(0, colon));
        const std::vector<double> x =
          parse_numbers(entry.substr(colon + 1), "Output/Probes '" + pp.name + "'");
        if (x.size() != p.dim() || pp.name.empty())
          throw InputError("Output/Probes: entry '" + entry + "' needs a name and " +
                           std::to_string(p.dim()) + " coordinates");
        // The name heads CSV columns (probes.csv) and file names (probe_<name>_fibrin.csv):
        // no separator, quote, blank or path character.
        for (const char c : pp.name)
          if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-'))
            throw InputError("Output/Probes: name '" + pp.name +
                             "' may contain only letters, digits, '_' and '-'");
        for (const ProbePoint &other : p.output.probes)
          if (other.name == pp.name)
            throw InputError("Output/Probes: two probes are named '" + pp.name + "'");
        for (unsigned int d = 0; d < x.size(); ++d)
          pp.x[d] = x[d];
        p.output.probes.push_back(pp);
      }
    p.output.boundary_reports = parse_id_list(prm.get("Boundary reports"),
                                              "Output/Boundary reports: boundary id",
                                              max_boundary_id);
    p.output.progress         = prm.get_bool("Progress");
    prm.leave_subsection();

    // Cross-checks that no single pattern can express.
    if (p.mesh.type == "gmsh" && p.mesh.file.empty())
      throw InputError("Mesh/File: Type = gmsh needs a file name");
    if ((p.mesh.type == "quarter annulus" || p.mesh.type == "quarter cylinder") && p.axisymmetric)
      throw InputError("Mesh/Type = " + p.mesh.type +
                       " is a 3D mesh; use annulus or box for "
                       "Problem/Geometry = axisymmetric");
    if (p.mesh.type == "annulus" && !p.axisymmetric)
      throw InputError(
        "Mesh/Type = annulus is the axisymmetric r-z mesh; in 3D use quarter annulus");
    if (p.mesh.type == "box" &&
        (p.mesh.box_size.size() != p.dim() || p.mesh.box_subdivisions.size() != p.dim()))
      throw InputError("Mesh/Box size and Box subdivisions need " + std::to_string(p.dim()) +
                       " values each for this geometry");
    if (p.mesh.inner_radius >= p.mesh.outer_radius &&
        (p.mesh.type == "annulus" || p.mesh.type == "quarter annulus"))
      throw InputError("Mesh: Inner radius must be smaller than Outer radius");
    if (p.fe.degree_p > p.fe.degree_u)
      throw InputError("Finite element: Pressure degree must not exceed Displacement degree");
    return p;
  }


  std::vector<ParameterDescription>
  parameter_descriptions()
  {
    ParameterHandler prm;
    declare_parameters(prm, {"<name>"});
    return catalog();
  }

  namespace
  {
    /** The text of the parameter file @p file, without a UTF-8 byte-order mark. */
    std::string
    read_parameter_file(const std::string &file)
    {
      std::error_code ec;
      if (std::filesystem::is_directory(file, ec))
        throw InputError("'" + file + "' is a directory, not a parameter file");
      std::ifstream in(file, std::ios::binary);
      if (!in)
        throw InputError("cannot open parameter file '" + file + "'");
      std::ostringstream s;
      s << in.rdbuf();
      std::string text = s.str();
      // Some editors start UTF-8 files with a byte-order mark; deal.II would take it for a
      // part of the first keyword.
      if (text.compare(0, 3, "\xEF\xBB\xBF") == 0)
        text.erase(0, 3);
      return text;
    }

    /** The solute names, read first so that their subsections can be declared. */
    std::vector<std::string>
    solute_names(const std::string &text, const std::vector<std::string> &overrides)
    {
      ParameterHandler pre;
      pre.enter_subsection("Solutes");
      pre.declare_entry("Names", "", Anything());
      pre.leave_subsection();
      pre.parse_input_from_string(text, "", true);
      pre.enter_subsection("Solutes");
      std::string names = pre.get("Names");
      pre.leave_subsection();
      for (const std::string &o : overrides)
        if (trim(o.substr(0, o.find('='))) == "Solutes/Names" && o.find('=') != std::string::npos)
          names = o.substr(o.find('=') + 1);
      std::vector<std::string> out = split(names, ',');
      for (std::size_t i = 0; i < out.size(); ++i)
        {
          for (const char c : out[i])
            if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_'))
              throw InputError("Solutes/Names: '" + out[i] +
                               "' is not a valid name (letters, digits, _)");
          for (std::size_t j = 0; j < i; ++j)
            if (out[i] == out[j])
              throw InputError("Solutes/Names: '" + out[i] + "' is listed twice");
          // A solute's name heads columns beside the other fields' (probes.csv: <probe>_p,
          // <probe>_<solute>; amounts.csv: fluid_volume, <solute>, fibrin ...).
          for (const char *reserved : {"time",
                                       "ux",
                                       "uy",
                                       "uz",
                                       "ur",
                                       "p",
                                       "J",
                                       "rho_f",
                                       "rho_c",
                                       "phi_s",
                                       "fluid_volume",
                                       "mixture_volume",
                                       "solid_volume",
                                       "fibrin",
                                       "collagen"})
            if (out[i] == reserved)
              throw InputError("Solutes/Names: '" + out[i] +
                               "' is the name of an output column; choose another");
        }
      return out;
    }

    std::string
    joined(const std::vector<std::string> &names)
    {
      std::string s;
      for (const std::string &n : names)
        s += (s.empty() ? "" : ", ") + n;
      return s;
    }

    /**
     * What deal.II's parser cannot say clearly: text that is not a case (no 'set' line: an
     * empty file, only comments), and a solute subsection that Solutes/Names does not list.
     */
    void
    check_structure(const std::string &text, const std::vector<std::string> &names)
    {
      std::vector<std::string> stack;
      bool                     sets = false;
      std::istringstream       in(text);
      unsigned int             line_number = 0;
      for (std::string line; std::getline(in, line);)
        {
          ++line_number;
          line                             = line.substr(0, line.find('#'));
          const std::vector<std::string> w = words(line);
          if (w.empty())
            continue;
          if (w[0] == "set" || w[0] == "include")
            sets = true;
          else if (w[0] == "subsection")
            {
              const std::string name = trim(trim(line).substr(10));
              if (stack.size() == 1 && stack[0] == "Solutes" &&
                  std::find(names.begin(), names.end(), name) == names.end())
                throw InputError(
                  "line " + std::to_string(line_number) + ": 'subsection " + name +
                  "' in Solutes describes a solute, but Solutes/Names (" +
                  (names.empty() ? std::string("empty") : "'" + joined(names) + "'") +
                  ") does not list '" + name + "'");
              stack.push_back(name);
            }
          else if (w[0] == "end" && !stack.empty())
            stack.pop_back();
        }
      if (!sets)
        throw InputError("no 'set' line: the input is empty or only comments, not a case "
                         "('thrombosim parameters' lists what a case sets)");
    }
  } // namespace

  Parameters
  read_parameters(ParameterHandler               &prm,
                  const std::string              &file_or_text,
                  const bool                      is_text,
                  const std::vector<std::string> &overrides)
  {
    const std::string        where = is_text ? std::string("parameter text") : file_or_text;
    const std::string        text  = is_text ? file_or_text : read_parameter_file(file_or_text);
    std::vector<std::string> names;
    try
      {
        names = solute_names(text, overrides);
        check_structure(text, names);
        declare_parameters(prm, names);
        std::istringstream in(text);
        prm.parse_input(in, where);
      }
    catch (const InputError &e)
      {
        throw InputError(where + ": " + e.what());
      }
    catch (const std::exception &e)
      {
        throw InputError(where + ": " + exception_summary(e.what()));
      }
    // Before the overrides: --set "Output/Directory=" is how the library is told to write no
    // files (the tests); the command line refuses it.
    prm.enter_subsection("Output");
    const bool no_directory = trim(prm.get("Directory")).empty();
    prm.leave_subsection();
    if (no_directory)
      throw InputError(where + ": Output/Directory: must not be empty (the folder the results go "
                               "to; -o DIR replaces it)");

    for (const std::string &o : overrides)
      {
        const auto eq = o.find('=');
        if (eq == std::string::npos)
          throw InputError("--set '" + o + "' must read 'Section/Name=value'");
        const std::vector<std::string> path  = split(o.substr(0, eq), '/');
        const std::string              value = trim(o.substr(eq + 1));
        if (path.size() < 2)
          throw InputError("--set '" + o + "' must name a section and a parameter");
        if (path.size() == 3 && path[0] == "Solutes" &&
            std::find(names.begin(), names.end(), path[1]) == names.end())
          throw InputError("--set '" + o + "': '" + path[1] +
                           "' is not a solute: Solutes/Names lists " +
                           (names.empty() ? std::string("none") : "'" + joined(names) + "'"));
        try
          {
            for (std::size_t i = 0; i + 1 < path.size(); ++i)
              prm.enter_subsection(path[i]);
            prm.set(path.back(), value);
            for (std::size_t i = 0; i + 1 < path.size(); ++i)
              prm.leave_subsection();
          }
        catch (const std::exception &e)
          {
            throw InputError("--set '" + o + "': " + exception_summary(e.what()));
          }
      }

    // A relative mesh file is relative to the parameter file's folder; the parameters written
    // with the results name the resolved path, so that they run from anywhere.
    prm.enter_subsection("Mesh");
    {
      const std::filesystem::path mesh = trim(prm.get("File"));
      if (!is_text && !mesh.empty() && mesh.is_relative())
        prm.set("File",
                (std::filesystem::absolute(std::filesystem::path(file_or_text).parent_path()) /
                 mesh)
                  .lexically_normal()
                  .string());
    }
    prm.leave_subsection();

    try
      {
        return parse_parameters(prm);
      }
    catch (const InputError &e)
      {
        throw InputError(where + ": " + e.what());
      }
    catch (const std::exception &e)
      {
        // get_double() on a value the pattern accepted but strtod cannot hold (1e-400).
        throw InputError(where + ": " + exception_summary(e.what()));
      }
  }
} // namespace thrombosim
