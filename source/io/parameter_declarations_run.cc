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
  }


  /** Time: the adaptive time stepper. */
  void
  declare_time(ParameterHandler &prm)
  {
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
  }


  /** Linear solver. */
  void
  declare_linear_solver(ParameterHandler &prm)
  {
    enter(prm, "Linear solver");
    declare(
      prm,
      "Type",
      "auto",
      Selection("auto|direct|mumps|klu|amg|iterative"),
      "auto: direct up to Amg above unknowns (40000 in 3D, Amg above axisymmetric = 1000000 in "
      "axisymmetry), amg above them (where amg becomes the faster, "
      "doc/performance.md), except with a nearly incompressible solid region (K/G >= 100: direct "
      "at every size: amg does not converge there); the direct solver also takes "
      "over where amg does not converge; direct: KLU for systems below 2000 unknowns on one rank, MUMPS "
      "otherwise; mumps: "
      "MUMPS, the multifrontal sparse LU, distributed over the ranks (through Trilinos "
      "Amesos); klu: KLU (Amesos; the matrix gathered on rank 0); amg: FGMRES with a "
      "field-split preconditioner, one algebraic multigrid V-cycle (Trilinos ML) per "
      "field, the fluid pressure's on the SIMPLE Schur complement (doc/performance.md; "
      "for large 3D meshes); iterative: GMRES with an ILU preconditioner.");
    declare(prm, "Tolerance", "1e-10", Double(0, 1), "amg, iterative: relative residual.");
    declare(prm, "Max iterations", "2000", Integer(1, 1000000), "amg, iterative: iterations.");
    declare(prm,
            "Amg above",
            "40000",
            Integer(0, 2000000000),
            "auto, 3D: the number of unknowns above which amg is used instead of direct (3D "
            "consolidation, one rank: amg/MUMPS time 1.09, 0.88, 0.82 at 25k, 42k, 69k "
            "unknowns; doc/performance.md).");
    declare(prm,
            "Amg above axisymmetric",
            "1000000",
            Integer(0, 2000000000),
            "auto, axisymmetric: the same for r-z meshes, where MUMPS is the faster far longer "
            "(amg/MUMPS time 1.37, 1.27, 1.12, 1.01 at 49k, 135k, 403k, 951k unknowns, amg in "
            "0.40x the memory at 951k; doc/performance.md).");
    declare(prm,
            "Amg reuse",
            "true",
            Bool(),
            "amg: keep the multigrid hierarchies from one solve to the next while they work "
            "(rebuilt when a solve needs over 1.5 times + 2 the iterations of the first one "
            "after the last build, or fails); false: rebuilt for every solve.");
    declare(prm,
            "Amg displacements",
            "p-multigrid",
            Selection("p-multigrid|amg"),
            "amg, Displacement degree >= 2: the displacement block's preconditioner. "
            "p-multigrid: Chebyshev smoothing on the element around two AMG V-cycles on its "
            "vertices' (Q1) Galerkin problem, iterations flat under refinement; amg: one AMG "
            "V-cycle on the block itself, whose iterations grow with the mesh "
            "(doc/performance.md). Degree 1: amg either way.");
    leave(prm);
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


  /** Checkpoint: when the run's state is saved for a restart (doc/running.md). */
  void
  declare_checkpoint(ParameterHandler &prm)
  {
    enter(prm, "Checkpoint");
    declare(prm,
            "Every steps",
            "0",
            Integer(0, 100000000),
            "Write a checkpoint (Output/Directory/checkpoints) after every n-th step; 0: not "
            "by step count.");
    declare(prm,
            "Every seconds",
            "900",
            Double(0., 1e9),
            "Write a checkpoint after the first step that ends this much wall time [s] after "
            "the last one; 0: not by wall time. A signal (SIGINT, SIGTERM, SIGUSR1) and a "
            "run that cannot go on always write one.");
    declare(prm,
            "At must points",
            "true",
            Bool(),
            "Write a checkpoint at every must-point (stage ends, Time/Must points): with the "
            "default Every seconds a killed run loses at most one must-point interval or 15 "
            "minutes of work, whichever is less.");
    declare(prm,
            "Keep",
            "2",
            Integer(2, 1000),
            "How many of the newest checkpoints are kept (2 or more: a damaged newest one "
            "leaves an older one to restart from).");
    leave(prm);
  }
} // namespace thrombosim::parameters_internal
