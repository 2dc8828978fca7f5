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
#include <thrombosim/io/output_files.h>
#include <thrombosim/io/parameters.h>
#include <thrombosim/io/vtu_output.h>
#include <thrombosim/materials/microsphere.h>
#include <thrombosim/materials/transport_law.h>

#include <cmath>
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
    const physics::PointLayout &L = material.layout();

    // Cell averages of the quadrature-point quantities: J, p, Cauchy stress, fluid flux, and
    // per solute its flux and d_zz.
    const unsigned int             n_sig = 6;
    const std::vector<std::string> sig_names =
      disc.axisymmetric ?
        std::vector<std::string>{
          "sigma_rr", "sigma_zz", "sigma_tt", "sigma_rz", "sigma_zt", "sigma_rt"} :
        std::vector<std::string>{
          "sigma_xx", "sigma_yy", "sigma_zz", "sigma_xy", "sigma_yz", "sigma_xz"};
    const unsigned int sig_i[6] = {0, 1, 2, 0, 1, 0}, sig_j[6] = {0, 1, 2, 1, 2, 2};
    const unsigned int zz      = disc.axisymmetric ? 1 : 2;
    const unsigned int n_cells = disc.tria.n_active_cells();
    // J, p, sigma (6), w (dim), per solute: j (dim), d_zz; then region.
    const unsigned int n_base = 2 + n_sig + dim;
    // With fibres: rho_f, rho_c, phi_s and the mass-weighted mean stretch of each family's
    // fibres relative to their natural state, before the region.
    const unsigned int                 n_fib0 = n_base + disc.n_solutes * (dim + 1);
    const unsigned int                 n_fib  = material.fibres() ? 5 : 0;
    std::vector<dealii::Vector<float>> cellv(n_fib0 + n_fib + 1, dealii::Vector<float>(n_cells));
    double                             vol = 0.;
    std::vector<double>                acc(cellv.size(), 0.);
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
        if (n_fib > 0 && h.fibres)
          {
            const auto                 &old  = h.fibres->old;
            const auto                 &rule = materials::microsphere_rule();
            const SymmetricTensor<2, 3> C    = symmetrize(transpose(e.F) * e.F);
            const double                lp2  = material.fibres()->parameters().collagen.lambda_p *
                               material.fibres()->parameters().collagen.lambda_p;
            double m[2] = {0., 0.}, ml[2] = {0., 0.};
            for (unsigned int b = 0; b < rule.size(); ++b)
              {
                const double IV = C * rule.M[b];
                const double wb = rule.weights[b];
                for (const auto &g : old.fibrin.generations[b])
                  {
                    m[0] += wb * g.mass;
                    ml[0] += wb * g.mass * std::sqrt(IV / g.IV);
                  }
                for (const auto &g : old.collagen.generations[b])
                  {
                    m[1] += wb * g.mass;
                    ml[1] += wb * g.mass * std::sqrt(lp2 * IV / g.IV);
                  }
              }
            acc[n_fib0] += old.fibrin.total_density(rule) * w;
            acc[n_fib0 + 1] += old.collagen.total_density(rule) * w;
            acc[n_fib0 + 2] += old.phi_s * w;
            acc[n_fib0 + 3] += (m[0] > 0. ? ml[0] / m[0] : 1.) * w;
            acc[n_fib0 + 4] += (m[1] > 0. ? ml[1] / m[1] : lp2 > 0. ? std::sqrt(lp2) : 1.) * w;
          }
        const Tensor<2, 3> sigma   = e.cauchy(L);
        double             p_total = v[dim];
        for (unsigned int k = 0; k < disc.n_solutes; ++k)
          p_total += material.transport().R_theta_Phi * v[dim + 1 + k];
        acc[0] += e.J * w;
        acc[1] += p_total * w;
        for (unsigned int k = 0; k < n_sig; ++k)
          acc[2 + k] += sigma[sig_i[k]][sig_j[k]] * w;
        // Spatial fluxes from the referential ones: w = J^-1 F W, j = J^-1 F J_i.
        Tensor<1, 3> W;
        for (unsigned int a = 0; a < 3; ++a)
          W[a] = e.out[L.W + a];
        const Tensor<1, 3> wflux = (1. / e.J) * (e.F * W);
        for (unsigned int d = 0; d < dim; ++d)
          acc[2 + n_sig + d] += wflux[d] * w;
        const auto bb = materials::matrix3(symmetrize(e.F * transpose(e.F)));
        for (unsigned int k = 0; k < disc.n_solutes; ++k)
          {
            Tensor<1, 3> Jk;
            for (unsigned int a = 0; a < 3; ++a)
              Jk[a] = e.out[L.solute_flux(k) + a];
            const Tensor<1, 3> jk = (1. / e.J) * (e.F * Jk);
            for (unsigned int d = 0; d < dim; ++d)
              acc[n_base + k * (dim + 1) + d] += jk[d] * w;
            const materials::TransportLaw &dk = *material.transport().solutes[k].diffusivity;
            acc[n_base + k * (dim + 1) + dim] += dk.component(e.J, e.phi_s, bb, zz) * w;
          }
      },
      [&](const auto &cell) {
        for (unsigned int k = 0; k + 1 < cellv.size(); ++k)
          cellv[k][cell->active_cell_index()] = acc[k] / vol;
        cellv.back()[cell->active_cell_index()] = cell->material_id();
        vol                                     = 0.;
        std::fill(acc.begin(), acc.end(), 0.);
      },
      0.,
      step_data.T_a,
      false,
      true); // the wall's stress from its three-field kernel

    names.assign(dim, "u");
    names.push_back("p_tilde");
    for (const auto &sol : par.solutes.list)
      names.push_back(sol.name);
    const std::vector<std::string> axes       = disc.axisymmetric ?
                                                  std::vector<std::string>{"r", "z"} :
                                                  std::vector<std::string>{"x", "y", "z"};
    std::vector<std::string>       cell_names = {"J", "p"};
    for (unsigned int k = 0; k < n_sig; ++k)
      cell_names.push_back(sig_names[k]);
    for (unsigned int d = 0; d < dim; ++d)
      cell_names.push_back("w_" + axes[d]);
    for (unsigned int k = 0; k < disc.n_solutes; ++k)
      {
        for (unsigned int d = 0; d < dim; ++d)
          cell_names.push_back("j_" + par.solutes.list[k].name + "_" + axes[d]);
        cell_names.push_back("d_" + par.solutes.list[k].name + "_zz");
      }
    if (n_fib > 0)
      for (const char *c : {"rho_f", "rho_c", "phi_s", "fibrin_stretch", "collagen_stretch"})
        cell_names.push_back(c);
    cell_names.push_back("region");
    cell_names.push_back("rank");
    names.insert(names.end(), cell_names.begin(), cell_names.end());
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
