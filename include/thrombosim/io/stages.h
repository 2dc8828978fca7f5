#pragma once

/**
 * @file
 * The Stages section: a list of load stages run before the evolution (t < 0), each with its
 * duration, its step limits, the load curves it ramps or switches on, the solutes it sets
 * and whether reactions act in it. One entry per stage, separated by ';':
 *
 *   name: duration [, step INITIAL MAX] [, ramp CURVE TIME] [, on CURVE] [, set SOLUTE]
 *         [, reactions]
 *
 * e.g. "pressure: 7200, step 10 600, ramp blood_pressure 600; perfusion: 60, set pl".
 * Times in s. A curve a stage defines is 0 before the stage, and 1 after its ramp.
 */

#include <thrombosim/io/parameters.h>

#include <string>
#include <vector>

namespace thrombosim
{
  /** Parses the Stages/List text; throws InputError naming the entry and what is wrong. */
  std::vector<Parameters::Stage>
  parse_stages(const std::string &text);
} // namespace thrombosim
