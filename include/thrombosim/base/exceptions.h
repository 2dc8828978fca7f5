#pragma once

/**
 * @file
 * The two kinds of failure thrombosim distinguishes (STYLE.md, habit 6):
 * - InputError: the user's input is wrong (file, parameter, value, mesh). It names what and
 *   where; the program prints it once and exits non-zero.
 * - PhysicsError: a trial state is not admissible (J <= phi_r^s, a NaN, Newton divergence).
 *   The time stepper answers it by cutting the step.
 */

#include <stdexcept>
#include <string>

namespace thrombosim
{
  class InputError : public std::runtime_error
  {
  public:
    explicit InputError(const std::string &what)
      : std::runtime_error(what)
    {}
  };

  class PhysicsError : public std::runtime_error
  {
  public:
    explicit PhysicsError(const std::string &what)
      : std::runtime_error(what)
    {}
  };

  /**
   * Not a failure: the run stopped at a signal (SIGINT, SIGTERM, SIGUSR1) after writing a
   * checkpoint and its outputs; the command line exits with its own status.
   */
  class Interrupted : public std::runtime_error
  {
  public:
    explicit Interrupted(const std::string &what)
      : std::runtime_error(what)
    {}
  };
} // namespace thrombosim
