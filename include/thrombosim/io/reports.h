#pragma once

/**
 * @file
 * The per-step tables of a run, read from the converged state (never owning it): probes.csv
 * (at named points the probe fields of the registry, io/output_field.h: u, p-tilde, J, per
 * solute c and d_zz, with fibres rho_f, rho_c, phi_s), with fibres per probe the 45 + 45
 * densities per direction (probe_NAME_fibrin.csv, _collagen.csv), boundaries.csv (reaction forces
 * and outflows from the unconstrained residual) and amounts.csv (fluid volume, solute amounts, with
 * fibres the mixture and solid volumes and the fibre masses; with solid regions the largest
 * interface tractions; on a mesh type with a mid-plane section, mesh::Generator::midplane_section,
 * the mid-plane axial modulus). Each is written whole and atomically at its first step, then grows
 * by a whole row per step.
 */

#include <deal.II/base/types.h>
#include <deal.II/lac/trilinos_vector.h>

#include <thrombosim/assembly/discretisation.h>
#include <thrombosim/assembly/mixture_assembler.h>
#include <thrombosim/io/output_field.h>
#include <thrombosim/io/output_files.h>
#include <thrombosim/physics/mixture_material.h>
#include <thrombosim/thrombosim.h>

#include <map>
#include <memory>
#include <string>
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
    /** The probe fields of the registry (io/output_field.h) in this run. */
    const OutputContext  probe_context;
    const OutputFieldSet probe_fields;

    /** Where a probe lies on this rank, found once (the mesh is fixed during a run). */
    struct ProbeLocation
    {
      bool                                                   searched = false;
      bool                                                   here     = false;
      typename dealii::DoFHandler<dim>::active_cell_iterator cell;
      dealii::Point<dim>                                     unit_point;
      unsigned int                                           nearest_point = 0;
    };
    mutable std::vector<ProbeLocation> probe_locations;
    const ProbeLocation &
    locate_probe(const unsigned int k, const dealii::Point<dim> &x) const;

    /**
     * The values at each probe, n_per_probe() per probe: the probe fields' components, then
     * with fibres the fibrin and the collagen density of each direction (their own tables).
     */
    std::vector<double>
    probe_values(const Vector &ghosted) const;
    unsigned int
    n_per_probe() const;

    /** Per boundary report: the force (dim) and the outflow of each field. */
    std::vector<double>
    boundary_values(const Vector &solution, const StepData &step);

    /** The amounts of the mixture (totals, per region, fibres). */
    std::vector<double>
    amounts(const Vector &ghosted, const StepData &step);

    /**
     * Where the mesh has solid regions, the largest shear and normal traction on the
     * interface of the mixture with them; on a vessel mesh, the axial modulus of the
     * mid-plane section (see interface_and_section in reports.cc and doc/thrombus.md).
     */
    std::vector<double>
    interface_and_section(const Vector &ghosted, const StepData &step);

    /**
     * Whether mixture cell @p cell takes part in interface_and_section: @p normals the unit
     * reference normal of each face on a solid region (zero elsewhere), @p midplane whether
     * a face lies on z = 0.
     */
    bool
    section_cell(const typename dealii::DoFHandler<dim>::active_cell_iterator &cell,
                 std::vector<dealii::Tensor<1, 3>>                            &normals,
                 bool                                                         &midplane) const;

    void
    set_up_tables();

    /** Each table's file and the rows it holds (rank 0). */
    struct TableFile
    {
      std::unique_ptr<AppendedFile> file;
      std::size_t                   rows = 0;
    };
    std::map<std::string, TableFile> table_files;
    /** Writes table @p t to @p name: whole the first time, then its new rows appended. */
    void
    write_table(const std::string &name, const Table &t, const bool directions);
  };
} // namespace thrombosim
