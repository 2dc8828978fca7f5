#pragma once

/**
 * @file
 * The time series for ParaView: per output step one .vtu piece per rank, a .pvtu record and
 * the solution.pvd collection, each written atomically. Every field is point data at the
 * vertices of each cell (one patch per cell): the nodal fields u, p-tilde and each solute,
 * the cell averages of the cell fields of the registry (io/output_field.h: J, p, the Cauchy
 * stress, the fluxes, d_zz of each solute and, with fibres, rho_f, rho_c, phi_s and the mean
 * fibre stretches), the region and the rank.
 */

#include <deal.II/lac/trilinos_vector.h>

#include <thrombosim/assembly/discretisation.h>
#include <thrombosim/assembly/mixture_assembler.h>
#include <thrombosim/physics/mixture_material.h>

#include <string>
#include <utility>
#include <vector>

namespace thrombosim
{
  struct Parameters;

  template <int dim>
  class SolutionWriter
  {
  public:
    SolutionWriter(const Discretisation<dim>      &disc,
                   MixtureAssembler<dim>          &assembler,
                   const physics::MixtureMaterial &material,
                   const Parameters               &par);

    /** Writes output step @p step of the converged state @p ghosted at @p step_data.time. */
    void
    write(const unsigned int                           step,
          const dealii::TrilinosWrappers::MPI::Vector &ghosted,
          const StepData                              &step_data);

    /** The (time, .pvtu) records of solution.pvd so far (a checkpoint stores them). */
    const std::vector<std::pair<double, std::string>> &
    records() const
    {
      return pvd_records;
    }

    void
    restore_records(const std::vector<std::pair<double, std::string>> &records)
    {
      pvd_records = records;
    }

  private:
    const Discretisation<dim>                  &disc;
    MixtureAssembler<dim>                      &assembler;
    const physics::MixtureMaterial             &material;
    const Parameters                           &par;
    std::vector<std::pair<double, std::string>> pvd_records;

    /**
     * Per cell the averages of the cell fields (io/output_field.h) and the region; @p names:
     * the nodal fields', the cell fields', region and rank.
     */
    std::vector<dealii::Vector<float>>
    cell_averages(const dealii::TrilinosWrappers::MPI::Vector &ghosted,
                  const StepData                              &step_data,
                  std::vector<std::string>                    &names);
  };
} // namespace thrombosim
