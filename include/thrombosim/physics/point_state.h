#pragma once

/**
 * @file
 * What a quadrature point stores between steps (deal.II step-71's update/commit pair): the
 * converged state of the last step, and in thrombus points the fibre histories with the
 * latest fibre evaluation.
 */

#include <deal.II/base/symmetric_tensor.h>

#include <thrombosim/materials/fibre_family.h>
#include <thrombosim/materials/reactive_fibres.h>

#include <array>
#include <memory>
#include <vector>

namespace thrombosim::physics
{
  /**
   * The last evaluation of the reactive fibres at a point: the exact inputs (C, c_pl, c_fb,
   * the reaction step and the active stress, which with C fix the stress before the fibres
   * are added) and the results. The fibres are a pure function of these and of the history
   * at t_n, so an evaluation with the same inputs (the converged state is evaluated again for
   * the reports, the amounts and the commit) reuses them. Invalid after a commit.
   */
  struct FibreCache
  {
    bool                                valid         = false;
    bool                                trial_matches = false; // the trial block is from it
    std::array<double, 10>              key{};
    materials::StressResponse<double>   r;
    materials::ReactionResponse<double> reaction;
  };

  /** Quadrature-point history: the converged state of the last step. */
  struct PointHistory
  {
    double              J_n     = 1.;
    double              phi_s_n = 0.;
    double              phi_s   = 0.;
    std::vector<double> storage_n;   // (J - phi_s) and (J - phi_s) c_i at t_n
    std::vector<double> storage_nm1; // ... at t_{n-1} (BDF2; base/time_integrator.h)
    /** Thrombus cells: the fibre histories (t_n) and the latest end-of-step trial. */
    std::unique_ptr<materials::ReactiveFibrePointState> fibres;
    /** Thrombus cells: the latest fibre evaluation (allocated with fibres). */
    std::unique_ptr<FibreCache> fibre_cache;
  };
} // namespace thrombosim::physics
