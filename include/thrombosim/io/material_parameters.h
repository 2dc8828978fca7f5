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
   * The steps of a run: the Time section of @p p, with every breakpoint of @p curves and, with
   * fibres, the start of the reactions as must-points.
   */
  TimeStepper::Settings
  run_time_settings(const Parameters &p, const LoadCurveRegistry &curves);
} // namespace thrombosim
