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
  using parameters_internal::read_mesh_type;
  using parameters_internal::Reader;

  /** Problem. */
  static void
  parse_problem(ParameterHandler &prm, Parameters &p)
  {
    Reader reader(prm);
    p.problem_parameters(reader);
  }


  /** Mesh: the selected type's parameters (read_mesh_type) and what every type shares. */
  static void
  parse_mesh(ParameterHandler &prm, Parameters &p)
  {
    prm.enter_subsection("Mesh");
    p.mesh.type      = prm.get("Type");
    p.mesh.generator = read_mesh_type(prm);
    // declared by the radial types (mesh/types/radial.h), read for every type
    p.mesh.outer_radius = prm.get_double("Outer radius");
    Reader reader(prm);
    p.mesh.shared_parameters(reader);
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
    prm.leave_subsection();
  }


  /** Finite element. */
  static void
  parse_finite_element(ParameterHandler &prm, Parameters &p)
  {
    Reader reader(prm);
    p.fe.parameters(reader);
  }


  /** Solutes and each listed solute's subsection. */
  static void
  parse_solutes(ParameterHandler &prm, Parameters &p)
  {
    Reader reader(prm);
    reader.enter("Solutes");
    p.solutes.parameters(reader);
    for (const std::string &name : split(prm.get("Names"), ','))
      {
        Parameters::Solute sol;
        sol.name = name;
        sol.parameters(reader);
        if (sol.d_free == 0.)
          sol.d_free = sol.diffusivity->reference_value(p.material.phi_s0);
        prm.enter_subsection(name);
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
    reader.leave();
  }


  /** Material: ground substance, solid region, permeability. */
  static void
  parse_material(ParameterHandler &prm, Parameters &p)
  {
    Reader reader(prm);
    reader.enter("Material");
    p.material.parameters(reader);
    p.solid_region.parameters(reader);
    p.material.permeability_parameters(reader);
    reader.leave();
  }


  /** Thrombus, Fibrin and Collagen; the named solutes must be in @p p's solutes. */
  static void
  parse_thrombus(ParameterHandler &prm, Parameters &p)
  {
    auto  &t = p.thrombus;
    Reader reader(prm);
    t.parameters(reader);
    for (const bool fibrin : {true, false})
      {
        const materials::FibreFamilyParameters &f = fibrin ? t.matrix.fibrin : t.matrix.collagen;
        const double M = fibrin ? t.matrix.fibrin_kinetics.M : t.matrix.collagen_kinetics.M;
        if (!(f.rho0 > 0.) || !(M > 0.))
          throw InputError(std::string("Thrombus/") + (fibrin ? "Fibrin" : "Collagen") +
                           ": Reference density and Molar mass must be positive");
      }
    if (t.matrix.rho_c_initial > t.matrix.collagen.rho0)
      throw InputError(
        "Thrombus/Collagen/Initial density: " + std::to_string(t.matrix.rho_c_initial) +
        " is above the Reference density " + std::to_string(t.matrix.collagen.rho0) +
        " (the saturation density); allowed: 0 to Reference density");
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


  /** Point. */
  static void
  parse_point(ParameterHandler &prm, Parameters &p)
  {
    Reader reader(prm);
    p.point.parameters(reader);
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
    if (p.point.output_file.empty())
      throw InputError("Point/Output file: must not be empty");
    prm.leave_subsection();
  }


  /** Time. */
  static void
  parse_time(ParameterHandler &prm, Parameters &p)
  {
    Reader reader(prm);
    p.time.parameters(reader);
    prm.enter_subsection("Time");
    p.time.must_points = parse_numbers(prm.get("Must points"), "Time/Must points");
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
    Reader reader(prm);
    p.newton.parameters(reader);
  }


  /** Linear solver. */
  static void
  parse_linear_solver(ParameterHandler &prm, Parameters &p)
  {
    Reader reader(prm);
    p.solver.parameters(reader);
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
    Reader reader(prm);
    p.output.parameters(reader);
    prm.enter_subsection("Output");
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
    prm.leave_subsection();
  }


  /** Checkpoint. */
  static void
  parse_checkpoint(ParameterHandler &prm, Parameters &p)
  {
    Reader reader(prm);
    p.checkpoint.parameters(reader);
  }


  /** Cross-checks that no single pattern can express. */
  static void
  check_across_sections(const Parameters &p)
  {
    p.mesh.generator->check(p.axisymmetric);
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
