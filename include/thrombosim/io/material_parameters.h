#pragma once

/**
 * @file
 * The adapters from a run's parameters to the components that take them: the composed
 * material, the reactive fibres of the thrombus, the time steps, the load curves, the
 * boundary conditions' context and how each solute starts. The finite-element
 * problem and the material-point driver both build theirs here, so that they evaluate the
 * same material and take the same steps.
 */

#include <thrombosim/base/time_loop.h>
#include <thrombosim/base/time_stepper.h>
#include <thrombosim/io/parameters.h>
#include <thrombosim/materials/reactive_fibres.h>
#include <thrombosim/physics/mixture_material.h>

#include <vector>

namespace thrombosim
{
  class LoadCurveRegistry;
  struct BoundaryContext;
  struct DiscretisationSpaces;
  struct SoluteStart;

  /** Thrombus/Fibrin, Thrombus/Collagen and Material/Solid volume fraction of @p p. */
  materials::ReactiveFibreParameters
  reactive_fibre_parameters(const Parameters &p);

  /**
   * The material of a run: the ground substance, the solid region's material, the thrombus
   * (active stress, fibres if Thrombus/Fibres) and the transport of fluid and solutes.
   * Throws InputError if a Thrombus solute is not in Solutes/Names.
   */
  physics::MixtureMaterial::Settings
  material_settings(const Parameters &p);

  /**
   * The steps of a run: from the start of the first stage (Parameters::start_time()) to
   * Time/End time, each stage with its own step limits, the Time section after them; every
   * breakpoint of @p curves, every stage boundary and, with fibres, the start of the
   * reactions are must-points.
   */
  TimeStepper::Settings
  run_time_settings(const Parameters &p, const LoadCurveRegistry &curves);

  /** The time loop of a run: run_time_settings(), the stages' durations, Time/Maximum steps. */
  TimeLoop::Settings
  time_loop_settings(const Parameters &p, const LoadCurveRegistry &curves);

  /** Adds the load curves the stages define (ramps and switches) to @p curves. */
  void
  add_stage_curves(const Parameters &p, LoadCurveRegistry &curves);

  /**
   * The load curves of a run into @p curves: Load curves/Curves (an InputError names the
   * parameter), then the stages' (add_stage_curves()).
   */
  void
  read_load_curves(const Parameters &p, LoadCurveRegistry &curves);

  /** Throws InputError if Thrombus/Active stress curve is not one of @p curves. */
  void
  check_active_stress_curve(const Parameters &p, const LoadCurveRegistry &curves);

  /** The spaces of the Finite element section, the solid regions and the wall's element. */
  DiscretisationSpaces
  discretisation_spaces(const Parameters &p);

  /** What the boundary conditions take besides their entries (assembly/boundary_conditions.h). */
  BoundaryContext
  boundary_context(const Parameters &p);

  /**
   * How each solute of Solutes starts (assembly/initial_state.h): its initial and region
   * concentrations, and whether a stage of Stages/List sets it.
   */
  std::vector<SoluteStart>
  solute_starts(const Parameters &p);

  /**
   * The part of the step t_old -> t_new in which the reactions act: the stages marked
   * 'reactions' and every time after Thrombus/Reactions start (t >= 0 with stages).
   */
  double
  reaction_step(const Parameters &p, const double t_old, const double t_new);
} // namespace thrombosim
