/**
 * @file
 * The declaration of the sections that drive a run (Point, Time, Stages, Newton, Linear
 * solver, Load curves, Boundary conditions, Output, Checkpoint): part of declare_parameters()
 * (parameter_declarations.cc), which declares the model's sections and calls these in the
 * order of the reference listing (doc/parameters.md).
 */

#include <deal.II/base/parameter_handler.h>

#include <thrombosim/io/parameters.h>

#include "parameters_internal.h"

#include <string>
#include <vector>

namespace thrombosim::parameters_internal
{
  using dealii::ParameterHandler;
  using dealii::Patterns::Anything;
  using dealii::Patterns::Bool;
  using dealii::Patterns::Double;
  using dealii::Patterns::Integer;
  using dealii::Patterns::Selection;

  /** Point: the material-point driver. */
  void
  declare_point(ParameterHandler &prm)
  {
    Parameters::PointDriver defaults;
    Declarer                declarer(prm);
    defaults.parameters(declarer);
  }


  /** Time: the adaptive time stepper. */
  void
  declare_time(ParameterHandler &prm)
  {
    Parameters::Time defaults;
    Declarer         declarer(prm);
    defaults.parameters(declarer);
  }


  /** Stages: the load stages before t = 0. */
  void
  declare_stages(ParameterHandler &prm)
  {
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
  }


  /** Newton: iterations and tolerances. */
  void
  declare_newton(ParameterHandler &prm)
  {
    Parameters::Newton defaults;
    Declarer           declarer(prm);
    defaults.parameters(declarer);
  }


  /** Linear solver. */
  void
  declare_linear_solver(ParameterHandler &prm)
  {
    Parameters::LinearSolver defaults;
    Declarer                 declarer(prm);
    defaults.parameters(declarer);
  }


  /** Load curves. */
  void
  declare_load_curves(ParameterHandler &prm)
  {
    enter(prm, "Load curves");
    declare(prm,
            "Curves",
            "",
            Anything(),
            "Piecewise-linear curves 'name: t v, t v, ...; name2: ...' [s, -]; held "
            "constant outside their points, whose times are must-points.");
    leave(prm);
  }


  /** Boundary conditions: one parameter per registered kind. */
  void
  declare_boundary_conditions(ParameterHandler &prm)
  {
    enter(prm, "Boundary conditions");
    for (const BoundaryConditionType &type : boundary_condition_types())
      declare(prm, type.name, "", Anything(), type.help);
    leave(prm);
  }


  /** Output: files, probes, reports, progress. */
  void
  declare_output(ParameterHandler &prm)
  {
    Parameters::Output defaults;
    Declarer           declarer(prm);
    defaults.parameters(declarer);
  }


  /** Checkpoint: when the run's state is saved for a restart (doc/running.md). */
  void
  declare_checkpoint(ParameterHandler &prm)
  {
    Parameters::Checkpoint defaults;
    Declarer               declarer(prm);
    defaults.parameters(declarer);
  }
} // namespace thrombosim::parameters_internal
