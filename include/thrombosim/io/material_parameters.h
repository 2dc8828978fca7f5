#pragma once

/**
 * @file
 * The adapters from a run's parameters to the components that take them: the composed
 * material, the reactive fibres of the thrombus and the time steps. The finite-element
 * problem and the material-point driver both build theirs here, so that they evaluate the
 * same material and take the same steps.
 */

#include <thrombosim/base/time_stepper.h>
#include <thrombosim/io/parameters.h>
#include <thrombosim/materials/reactive_fibres.h>
#include <thrombosim/physics/mixture_material.h>

namespace thrombosim
{
  class LoadCurveRegistry;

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

  /** Adds the load curves the stages define (ramps and switches) to @p curves. */
  void
  add_stage_curves(const Parameters &p, LoadCurveRegistry &curves);

  /**
   * The part of the step t_old -> t_new in which the reactions act: the stages marked
   * 'reactions' and every time after Thrombus/Reactions start (t >= 0 with stages).
   */
  double
  reaction_step(const Parameters &p, const double t_old, const double t_new);
} // namespace thrombosim
