#pragma once

/**
 * @file
 * The per-step tables of a run, read from the converged state (never owning it): probes.csv
 * (the fields, J and per solute c and d_zz at named points; with fibres rho_f, rho_c, phi_s
 * and the 45 + 45 densities per direction), boundaries.csv (reaction forces and outflows from
 * the unconstrained residual) and amounts.csv (fluid volume, solute amounts, with fibres the
 * mixture and solid volumes and the fibre masses). Each is written atomically after every
 * step.
 */

#include <deal.II/base/types.h>
#include <deal.II/lac/trilinos_vector.h>

#include <thrombosim/assembly/discretisation.h>
#include <thrombosim/assembly/mixture_assembler.h>
#include <thrombosim/physics/mixture_material.h>
#include <thrombosim/thrombosim.h>

#include <vector>

namespace thrombosim
{
  struct Parameters;

  template <int dim>
  class Reports
  {
  public:
    using Vector = dealii::TrilinosWrappers::MPI::Vector;

    Reports(const Discretisation<dim>                     &disc,
            MixtureAssembler<dim>                         &assembler,
            const physics::MixtureMaterial                &material,
            const Parameters                              &par,
            const std::vector<dealii::types::material_id> &mixture_ids,
            RunSummary                                    &summary);

    /**
     * Appends the row of the converged state of a step (before its commit: the reactions
     * need the old state) to every table and writes the files.
     */
    void
    record(const Vector &solution, const Vector &ghosted, const StepData &step);

  private:
    const Discretisation<dim>                    &disc;
    MixtureAssembler<dim>                        &assembler;
    const physics::MixtureMaterial               &material;
    const Parameters                             &par;
    const std::vector<dealii::types::material_id> mixture_ids;
    RunSummary                                   &summary;

    /** The values at each probe, n_per_probe() per probe. */
    std::vector<double>
    probe_values(const Vector &ghosted) const;
    unsigned int
    n_basic() const
    {
      return dim + 2 + 2 * disc.n_solutes;
    }
    unsigned int
    n_per_probe() const;

    /** Per boundary report: the force (dim) and the outflow of each field. */
    std::vector<double>
    boundary_values(const Vector &solution, const StepData &step);

    /** The amounts of the mixture (totals, per region, fibres). */
    std::vector<double>
    amounts(const Vector &ghosted, const StepData &step);

    void
    set_up_tables();
  };
} // namespace thrombosim
