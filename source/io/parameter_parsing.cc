/**
 * @file
 * Reading the parameters back (parse_parameters()), one function per top-level section in
 * declaration order (but Material before Solutes), then the checks across sections.
 */

#include <deal.II/base/parameter_handler.h>

#include <thrombosim/base/exceptions.h>
#include <thrombosim/base/text.h>
#include <thrombosim/io/parameters.h>
#include <thrombosim/io/stages.h>

#include "parameters_internal.h"

#include <cctype>
#include <limits>
#include <string>
#include <vector>

namespace thrombosim
{
  using dealii::ParameterHandler;
  using parameters_internal::diffusivity_quantity;
  using parameters_internal::max_boundary_id;
  using parameters_internal::max_material_id;
  using parameters_internal::parse_entries;
  using parameters_internal::parse_id;
  using parameters_internal::parse_id_list;
  using parameters_internal::permeability_quantity;

  /** Problem. */
  static void
  parse_problem(ParameterHandler &prm, Parameters &p)
  {
    prm.enter_subsection("Problem");
    p.axisymmetric = prm.get("Geometry") == "axisymmetric";
    prm.leave_subsection();
  }


  /** Mesh, with its subsection Vessel. */
  static void
  parse_mesh(ParameterHandler &prm, Parameters &p)
  {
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
  }


  /** Finite element. */
  static void
  parse_finite_element(ParameterHandler &prm, Parameters &p)
  {
    prm.enter_subsection("Finite element");
    p.fe.degree_u = prm.get_integer("Displacement degree");
    p.fe.degree_p = prm.get_integer("Pressure degree");
    p.fe.degree_c = prm.get_integer("Concentration degree");
    prm.leave_subsection();
  }


  /** Solutes and each listed solute's subsection. */
  static void
  parse_solutes(ParameterHandler &prm, Parameters &p)
  {
    prm.enter_subsection("Solutes");
    p.solutes.gas_constant        = prm.get_double("Gas constant");
    p.solutes.temperature         = prm.get_double("Temperature");
    p.solutes.osmotic_coefficient = prm.get_double("Osmotic coefficient");
    for (const std::string &name : split(prm.get("Names"), ','))
      {
        Parameters::Solute sol;
        sol.name = name;
        prm.enter_subsection(name);
        sol.molar_mass  = prm.get_double("Molar mass");
        sol.diffusivity = parameters_internal::read_transport_law(prm,
                                                                  "Diffusivity law",
                                                                  diffusivity_quantity(),
                                                                  materials::diffusivity_laws());
        sol.d_free      = prm.get_double("Free diffusivity");
        if (sol.d_free == 0.)
          sol.d_free = sol.diffusivity->reference_value(p.material.phi_s0);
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
  }


  /** Material: ground substance, solid region, permeability. */
  static void
  parse_material(ParameterHandler &prm, Parameters &p)
  {
    prm.enter_subsection("Material");
    p.material.phi_s0 = prm.get_double("Solid volume fraction");
    prm.enter_subsection("Ground substance");
    p.material.mu     = prm.get_double("mu");
    p.material.lambda = prm.get_double("lambda");
    prm.leave_subsection();
    prm.enter_subsection("Solid region");
    p.solid_region.mu     = prm.get_double("mu");
    p.solid_region.lambda = prm.get_double("lambda");
    p.solid_region.law    = prm.get("Law") == "decoupled neo-Hookean" ?
                              Parameters::SolidRegion::Law::decoupled_neo_hookean :
                              Parameters::SolidRegion::Law::neo_hookean;
    parameters_internal::Reader reader(prm);
    p.solid_region.decoupled.parameters(reader);
    p.solid_region.formulation = prm.get("Formulation") == "displacement" ?
                                   Parameters::SolidRegion::Formulation::displacement :
                                   Parameters::SolidRegion::Formulation::three_field;
    prm.leave_subsection();
    prm.enter_subsection("Permeability");
    p.material.permeability = parameters_internal::read_transport_law(
      prm, "Law", permeability_quantity(), materials::permeability_laws());
    prm.leave_subsection();
    prm.leave_subsection();
  }


  /** Thrombus, Fibrin and Collagen; the named solutes must be in @p p's solutes. */
  static void
  parse_thrombus(ParameterHandler &prm, Parameters &p)
  {
    prm.enter_subsection("Thrombus");
    auto &t                    = p.thrombus;
    t.fibres                   = prm.get_bool("Fibres");
    t.tension_only             = prm.get_bool("Tension only");
    t.merge_tolerance          = prm.get_double("Generation merge tolerance");
    t.trapezoidal_reactions    = prm.get("Reaction integration") == "trapezoidal";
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
        if (!fibrin)
          {
            t.collagen_initial_density = prm.get_double("Initial density");
            if (t.collagen_initial_density > f.rho0)
              throw InputError(
                "Thrombus/Collagen/Initial density: " + std::to_string(t.collagen_initial_density) +
                " is above the Reference density " + std::to_string(f.rho0) +
                " (the saturation density); allowed: 0 to Reference density");
          }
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
    prm.leave_subsection();
  }


  /** Point. */
  static void
  parse_point(ParameterHandler &prm, Parameters &p)
  {
    prm.enter_subsection("Point");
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
    prm.leave_subsection();
  }


  /** Time. */
  static void
  parse_time(ParameterHandler &prm, Parameters &p)
  {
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
  }


  /** Stages. */
  static void
  parse_stages(ParameterHandler &prm, Parameters &p)
  {
    prm.enter_subsection("Stages");
    p.stages = parse_stages(prm.get("List"));
    prm.leave_subsection();
  }


  /** Newton. */
  static void
  parse_newton(ParameterHandler &prm, Parameters &p)
  {
    prm.enter_subsection("Newton");
    p.newton.max_iterations     = prm.get_integer("Max iterations");
    p.newton.residual_tolerance = prm.get_double("Residual tolerance");
    p.newton.update_tolerance   = prm.get_double("Update tolerance");
    p.newton.absolute_residual  = prm.get_double("Absolute residual");
    p.newton.line_search        = prm.get_bool("Line search");
    prm.leave_subsection();
  }


  /** Linear solver. */
  static void
  parse_linear_solver(ParameterHandler &prm, Parameters &p)
  {
    prm.enter_subsection("Linear solver");
    p.solver.type                   = prm.get("Type");
    p.solver.tolerance              = prm.get_double("Tolerance");
    p.solver.max_iterations         = prm.get_integer("Max iterations");
    p.solver.amg_above              = prm.get_integer("Amg above");
    p.solver.amg_above_axisymmetric = prm.get_integer("Amg above axisymmetric");
    p.solver.amg_reuse              = prm.get_bool("Amg reuse");
    p.solver.amg_p_multigrid        = prm.get("Amg displacements") == "p-multigrid";
    prm.leave_subsection();
  }


  /** Load curves. */
  static void
  parse_load_curves(ParameterHandler &prm, Parameters &p)
  {
    prm.enter_subsection("Load curves");
    p.load_curves = prm.get("Curves");
    prm.leave_subsection();
  }


  /** Boundary conditions, one list per registered kind; named solutes must be in @p p's. */
  static void
  parse_boundary_conditions(ParameterHandler &prm, Parameters &p)
  {
    prm.enter_subsection("Boundary conditions");
    p.bc.entries.clear();
    for (const BoundaryConditionType &type : boundary_condition_types())
      {
        std::vector<BoundaryEntry> &list = p.bc.entries[type.name];
        list =
          parse_entries(prm.get(type.name), type.name, type.component != BoundaryComponent::none);
        if (type.component != BoundaryComponent::solute)
          continue;
        for (const BoundaryEntry &e : list)
          {
            bool known = false;
            for (const auto &sol : p.solutes.list)
              known = known || sol.name == e.component;
            if (!known)
              throw InputError("Boundary conditions/" + type.name + ": entry '" + e.text +
                               "' names solute '" + e.component +
                               "', which 'Solutes/Names' does not list");
          }
      }
    prm.leave_subsection();
  }


  /** Output; the probes need @p p's dimension. */
  static void
  parse_output(ParameterHandler &prm, Parameters &p)
  {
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
  }


  /** Checkpoint. */
  static void
  parse_checkpoint(ParameterHandler &prm, Parameters &p)
  {
    prm.enter_subsection("Checkpoint");
    p.checkpoint.every_steps   = prm.get_integer("Every steps");
    p.checkpoint.every_seconds = prm.get_double("Every seconds");
    p.checkpoint.must_points   = prm.get_bool("At must points");
    p.checkpoint.keep          = prm.get_integer("Keep");
    prm.leave_subsection();
  }


  /** Cross-checks that no single pattern can express. */
  static void
  check_across_sections(const Parameters &p)
  {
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
  }


  Parameters
  parse_parameters(ParameterHandler &prm)
  {
    Parameters p;
    parse_problem(prm, p);
    parse_mesh(prm, p);
    parse_finite_element(prm, p);
    parse_material(prm, p); // before the solutes: a diffusivity's reference value takes phi_s0
    parse_solutes(prm, p);
    parse_thrombus(prm, p);
    parse_point(prm, p);
    parse_time(prm, p);
    parse_stages(prm, p);
    parse_newton(prm, p);
    parse_linear_solver(prm, p);
    parse_load_curves(prm, p);
    parse_boundary_conditions(prm, p);
    parse_output(prm, p);
    parse_checkpoint(prm, p);
    check_across_sections(p);
    return p;
  }
} // namespace thrombosim
