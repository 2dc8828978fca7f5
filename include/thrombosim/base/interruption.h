#pragma once

/**
 * @file
 * Signals and fault injection for a durable run (doc/running.md).
 *
 * SIGINT, SIGTERM and SIGUSR1 (SLURM's warning before the time limit, `--signal=USR1@60`)
 * only raise a flag: the time loop reads it after each step, writes a checkpoint and stops.
 * A second signal ends the process at once (status 128 + signal); every file is written
 * under a temporary name and renamed, so even that leaves no torn output.
 *
 * Fault injection (tests only): with THROMBOSIM_FAULT="site:n" in the environment the
 * process kills itself with SIGKILL at the n-th time it passes fault_site(site), so that a
 * test can kill a run at a chosen moment (in a checkpoint write, between the VTU pieces).
 */

namespace thrombosim
{
  /** Installs the handlers (idempotent). */
  void
  install_signal_handlers();

  /** The signal received since the start (0: none). */
  int
  pending_signal();

  /** Tests: SIGKILL here at the n-th pass when THROMBOSIM_FAULT = "site:n". */
  void
  fault_site(const char *site);
} // namespace thrombosim
