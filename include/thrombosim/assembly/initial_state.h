#pragma once

/**
 * @file
 * The state a run starts from and the solutes a stage sets, on a discretisation
 * (assembly/discretisation.h): u = 0, each solute at its initial concentration (per region
 * where one is given, in mixture cells), and p-tilde such that the fluid pressure
 * p = p-tilde + R theta Phi sum c (MODEL.md section 2) is zero there, or unchanged by a stage.
 */

#include <deal.II/lac/trilinos_vector.h>

#include <thrombosim/assembly/discretisation.h>

#include <utility>
#include <vector>

namespace thrombosim
{
  /** How solute k starts (Solutes section, Stages/List). */
  struct SoluteStart
  {
    double                                       initial = 0.;      // nmol/mm^3
    std::vector<std::pair<unsigned int, double>> initial_by_region; // (material id, c)
    /** A stage sets it: it is 0 before that stage. */
    bool set_by_stage = false;

    /** The concentration at the start of the run (0 if a stage sets it). */
    double
    at_start() const
    {
      return set_by_stage ? 0. : initial;
    }
  };

  /**
   * The initial state of @p solutes (one per solute of @p disc) into @p solution: u = 0,
   * c_k = its at_start() value (its region values in the regions' mixture cells, unless a
   * stage sets it) and p-tilde = -R theta Phi sum c. Collective.
   */
  template <int dim>
  void
  set_initial_state(const Discretisation<dim>             &disc,
                    const std::vector<SoluteStart>        &solutes,
                    const double                           R_theta_Phi,
                    dealii::TrilinosWrappers::MPI::Vector &solution);

  /**
   * A stage's start: each solute k of @p set goes from 0 to its initial (or region)
   * concentration in the mixture cells of @p solution, at constant fluid pressure (p-tilde
   * drops by R theta Phi c). Collective.
   */
  template <int dim>
  void
  set_stage_solutes(const Discretisation<dim>             &disc,
                    const std::vector<SoluteStart>        &solutes,
                    const std::vector<unsigned int>       &set,
                    const double                           R_theta_Phi,
                    dealii::TrilinosWrappers::MPI::Vector &solution);
} // namespace thrombosim
