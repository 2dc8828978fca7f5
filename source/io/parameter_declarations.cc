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
  using parameters_internal::Declarer;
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
    Parameters defaults;
    Declarer   declarer(prm);
    defaults.problem_parameters(declarer);
  }


  /** Mesh: Type, what every type shares, and each type's own parameters. */
  static void
  declare_mesh(ParameterHandler &prm)
  {
    enter(prm, "Mesh");
    declare_mesh_type(prm);
    {
      Parameters::Mesh defaults;
      Declarer         declarer(prm);
      defaults.shared_parameters(declarer);
    }
    declare_mesh_type_parameters(prm); // the types' own, Mesh/Vessel last
    leave(prm);
  }


  /** Finite element: the polynomial degrees. */
  static void
  declare_finite_element(ParameterHandler &prm)
  {
    Parameters::FiniteElement defaults;
    Declarer                  declarer(prm);
    defaults.parameters(declarer);
  }


  /** Solutes, with a subsection per name in @p solute_names. */
  static void
  declare_solutes(ParameterHandler &prm, const std::vector<std::string> &solute_names)
  {
    Declarer declarer(prm);
    declarer.enter("Solutes");
    Parameters::Solutes defaults;
    defaults.parameters(declarer);
    for (const std::string &name : solute_names)
      {
        Parameters::Solute solute;
        solute.name = name;
        solute.parameters(declarer);
      }
    declarer.leave();
  }


  /** Material: ground substance, solid region, permeability. */
  static void
  declare_material(ParameterHandler &prm)
  {
    Declarer declarer(prm);
    declarer.enter("Material");
    Parameters defaults;
    defaults.material.parameters(declarer);
    defaults.solid_region.parameters(declarer);
    defaults.material.permeability_parameters(declarer);
    declarer.leave();
  }


  /** Thrombus: fibres, kinetics, active stress; subsections Fibrin and Collagen. */
  static void
  declare_thrombus(ParameterHandler &prm)
  {
    Parameters::Thrombus defaults;
    Declarer             declarer(prm);
    defaults.parameters(declarer);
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
