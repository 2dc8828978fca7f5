/**
 * @file
 * The time series for ParaView (io/vtu_output.h).
 */

#include <deal.II/base/data_out_base.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/base/utilities.h>
#include <deal.II/hp/fe_values.h>
#include <deal.II/numerics/data_component_interpretation.h>

#include <thrombosim/base/interruption.h>
#include <thrombosim/io/collective.h>
#include <thrombosim/io/output_field.h>
#include <thrombosim/io/output_files.h>
#include <thrombosim/io/parameters.h>
#include <thrombosim/io/vtu_output.h>

#include <algorithm>
#include <sstream>
#include <tuple>

namespace thrombosim
{
  using namespace dealii;

  template <int dim>
  SolutionWriter<dim>::SolutionWriter(const Discretisation<dim>      &disc,
                                      MixtureAssembler<dim>          &assembler,
                                      const physics::MixtureMaterial &material,
                                      const Parameters               &par)
    : disc(disc)
    , assembler(assembler)
    , material(material)
    , par(par)
  {}



  template <int dim>
  std::vector<dealii::Vector<float>>
  SolutionWriter<dim>::cell_averages(const TrilinosWrappers::MPI::Vector &ghosted,
                                     const StepData                      &step_data,
                                     std::vector<std::string>            &names)
  {
    // Per cell the mean sum_q f JxW_q / sum_q JxW_q of every cell field of the registry
    // (io/output_field.h), then the region.
    const OutputContext                context = output_context(dim, disc.axisymmetric, material);
    const OutputFieldSet               fields(context, output_targets::cells);
    const unsigned int                 n_cells = disc.tria.n_active_cells();
    std::vector<dealii::Vector<float>> cellv(fields.size() + 1, dealii::Vector<float>(n_cells));
    double                             vol = 0.;
    std::vector<double>                acc(fields.size(), 0.), f(fields.size());
    PointLoop                          loop;
    loop.T_a         = step_data.T_a;
    loop.wall_stress = true; // the wall's stress from its three-field kernel
    assembler.for_each_point(
      ghosted,
      [](const auto &) { return true; },
      [&](const auto &,
          const auto                     &fv,
          const unsigned int              q,
          const auto                     &v,
          const physics::PointEvaluation &e,
          const physics::PointHistory    &h) {
        const double w = fv.JxW(q);
        vol += w;
        fields.evaluate(FieldPoint{context, material, v, e, &h}, f.data());
        for (unsigned int k = 0; k < f.size(); ++k)
          acc[k] += f[k] * w;
      },
      [&](const auto &cell) {
        for (unsigned int k = 0; k + 1 < cellv.size(); ++k)
          cellv[k][cell->active_cell_index()] = acc[k] / vol;
        cellv.back()[cell->active_cell_index()] = cell->material_id();
        vol                                     = 0.;
        std::fill(acc.begin(), acc.end(), 0.);
      },
      loop);

    names.assign(dim, "u");
    names.push_back("p_tilde");
    for (const auto &sol : par.solutes.list)
      names.push_back(sol.name);
    names.insert(names.end(), fields.names().begin(), fields.names().end());
    names.push_back("region");
    names.push_back("rank");
    return cellv;
  }



  template <int dim>
  void
  SolutionWriter<dim>::write(const unsigned int                   step,
                             const TrilinosWrappers::MPI::Vector &ghosted,
                             const StepData                      &step_data)
  {
    if (!par.output.vtu || par.output.directory.empty())
      return;
    const unsigned int                       n_comp = disc.n_components;
    std::vector<std::string>                 names;
    const std::vector<dealii::Vector<float>> cellv = cell_averages(ghosted, step_data, names);
    // Patches are built here, one per locally owned cell with the values at its vertices, and
    // written by DataOutBase: DataOut's own vector handling builds a partitioner collectively,
    // which deadlocked on two ranks in deal.II 9.4 (seen in write_output under mpirun -np 2).
    std::vector<std::tuple<unsigned int,
                           unsigned int,
                           std::string,
                           DataComponentInterpretation::DataComponentInterpretation>>
      vector_ranges = {{0, dim - 1, "u", DataComponentInterpretation::component_is_part_of_vector}};

    std::vector<DataOutBase::Patch<dim, dim>> patches;
    {
      const QTrapezoid<dim> vertices_quadrature; // lexicographic, as the patch's points
      hp::QCollection<dim>  vq;
      for (unsigned int i = 0; i < disc.fe.size(); ++i)
        vq.push_back(vertices_quadrature);
      hp::FEValues<dim> hp_vertex_values(disc.mapping, disc.fe, vq, update_values);
      std::vector<dealii::Vector<double>> vv;
      unsigned int                        index = 0;
      for (const auto &cell : disc.dof_handler.active_cell_iterators())
        if (cell->is_locally_owned())
          {
            hp_vertex_values.reinit(cell);
            const FEValues<dim> &fv = hp_vertex_values.get_present_fe_values();
            const unsigned int   nv = fv.n_quadrature_points;
            vv.assign(nv, dealii::Vector<double>(n_comp));
            fv.get_function_values(ghosted, vv);
            DataOutBase::Patch<dim, dim> patch;
            // A default Patch has an invalid reference cell, for which write_vtu writes no
            // cell offsets and types at all: VTK's reader then loads nothing.
            patch.reference_cell = cell->reference_cell();
            for (const unsigned int v : cell->vertex_indices())
              patch.vertices[v] = cell->vertex(v);
            patch.n_subdivisions = 1;
            patch.patch_index    = index++;
            patch.data.reinit(names.size(), nv);
            for (unsigned int q = 0; q < nv; ++q)
              {
                for (unsigned int c = 0; c < n_comp; ++c)
                  patch.data(c, q) = vv[q][c];
                for (unsigned int k = 0; k + 1 < cellv.size(); ++k)
                  patch.data(n_comp + k, q) = cellv[k][cell->active_cell_index()];
                patch.data(n_comp + cellv.size() - 1, q) = cellv.back()[cell->active_cell_index()];
                patch.data(n_comp + cellv.size(), q)     = disc.tria.locally_owned_subdomain();
              }
            patches.push_back(std::move(patch));
          }
    }
    DataOutBase::VtkFlags flags;
    flags.time = step_data.time;

    const unsigned int rank   = Utilities::MPI::this_mpi_process(disc.mpi);
    const unsigned int nranks = Utilities::MPI::n_mpi_processes(disc.mpi);
    const std::string  base   = "solution-" + Utilities::int_to_string(step, 5);
    // Every rank its piece, then rank 0 the records; a failure anywhere ends every rank.
    write_collectively(disc.mpi, false, [&]() {
      std::ostringstream s;
      DataOutBase::write_vtu(patches, names, vector_ranges, flags, s);
      write_atomically(par.output.directory + "/" + base + "." + Utilities::int_to_string(rank, 4) +
                         ".vtu",
                       s.str());
    });
    fault_site("vtu"); // tests: killed between the pieces and the records
    write_collectively(disc.mpi, true, [&]() {
      std::vector<std::string> pieces;
      for (unsigned int r = 0; r < nranks; ++r)
        pieces.push_back(base + "." + Utilities::int_to_string(r, 4) + ".vtu");
      std::ostringstream s;
      DataOutBase::write_pvtu_record(s, pieces, names, vector_ranges, flags);
      write_atomically(par.output.directory + "/" + base + ".pvtu", s.str());
      pvd_records.emplace_back(step_data.time, base + ".pvtu");
      std::ostringstream pvd;
      DataOutBase::write_pvd_record(pvd, pvd_records);
      write_atomically(par.output.directory + "/solution.pvd", pvd.str());
    });
  }

  template class SolutionWriter<2>;
  template class SolutionWriter<3>;
} // namespace thrombosim
