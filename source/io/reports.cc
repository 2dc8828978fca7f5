/**
 * @file
 * The per-step tables of a run (io/reports.h).
 */

#include <deal.II/base/mpi.h>
#include <deal.II/base/utilities.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/grid/grid_tools.h>

#include <thrombosim/base/exceptions.h>
#include <thrombosim/io/collective.h>
#include <thrombosim/io/output_field.h>
#include <thrombosim/io/output_files.h>
#include <thrombosim/io/parameters.h>
#include <thrombosim/io/reports.h>
#include <thrombosim/materials/microsphere.h>
#include <thrombosim/mesh/mesh_type.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

namespace thrombosim
{
  using namespace dealii;

  template <int dim>
  Reports<dim>::Reports(const Discretisation<dim>             &disc,
                        MixtureAssembler<dim>                 &assembler,
                        const physics::MixtureMaterial        &material,
                        const Parameters                      &par,
                        const std::vector<types::material_id> &mixture_ids,
                        RunSummary                            &summary)
    : disc(disc)
    , assembler(assembler)
    , material(material)
    , par(par)
    , mixture_ids(mixture_ids)
    , summary(summary)
    , probe_context(output_context(dim, disc.axisymmetric, material))
    , probe_fields(probe_context, output_targets::probes)
  {}



  template <int dim>
  unsigned int
  Reports<dim>::n_per_probe() const
  {
    return probe_fields.size() + (material.fibres() ? 2 * materials::n_microsphere_directions : 0);
  }



  template <int dim>
  std::vector<double>
  Reports<dim>::probe_values(const Vector &ghosted) const
  {
    const unsigned int n_comp = disc.n_components;
    // Probes: the rank owning the cell around the point evaluates; a sum gathers the values.
    // Per probe: the probe fields of the registry (io/output_field.h), then with fibres the
    // 45 + 45 densities per direction of the nearest quadrature point.
    constexpr unsigned int n_dir       = materials::n_microsphere_directions;
    const unsigned int     n_per_probe = this->n_per_probe();
    std::vector<double>    local(par.output.probes.size() * n_per_probe, 0.);
    std::vector<double>    found(par.output.probes.size(), 0.);
    std::string            failure;
    for (unsigned int k = 0; k < par.output.probes.size(); ++k)
      {
        Point<dim> x;
        for (unsigned int d = 0; d < dim; ++d)
          x[d] = par.output.probes[k].x[d];
        const ProbeLocation &loc = locate_probe(k, x);
        if (!loc.here)
          continue;
        const auto cp = std::make_pair(loc.cell, loc.unit_point);
        try
          {
            const Quadrature<dim> qx(GeometryInfo<dim>::project_to_unit_cell(cp.second));
            FEValues<dim>         fv(disc.mapping[0],
                             cp.first->get_fe(),
                             qx,
                             update_values | update_gradients);
            fv.reinit(cp.first);
            std::vector<dealii::Vector<double>>      v(1, dealii::Vector<double>(n_comp));
            std::vector<std::vector<Tensor<1, dim>>> g(1, std::vector<Tensor<1, dim>>(n_comp));
            fv.get_function_values(ghosted, v);
            fv.get_function_gradients(ghosted, g);
            physics::PointEvaluation e;
            physics::PointRequest    probe; // no history: the ground substance's response
            probe.solid = disc.is_solid(cp.first);
            // R: the axis is embed_gradient's limit.
            assembler.evaluate_point(v[0], g[0], std::max(x[0], 0.), probe, e);
            const physics::PointHistory *h =
              probe.solid ? nullptr : &assembler.point_history(cp.first, loc.nearest_point);
            double *out = &local[k * n_per_probe];
            probe_fields.evaluate(FieldPoint{probe_context, material, v[0], e, h}, out);
            if (material.fibres() && h != nullptr)
              {
                const auto &st = *h->fibres;
                const bool  tr = st.trial.valid; // the step's end state
                double     *fo = out + probe_fields.size();
                for (unsigned int b = 0; b < n_dir; ++b)
                  {
                    fo[b]         = tr ? st.trial.rho_f[b] : st.old.fibrin.rho[b];
                    fo[n_dir + b] = tr ? st.trial.rho_c[b] : st.old.collagen.rho[b];
                  }
              }
            found[k] = 1.;
          }
        catch (const PhysicsError &e)
          {
            failure = "Output/Probes: the state at point '" + par.output.probes[k].name +
                      "' is inadmissible: " + e.what();
            found[k] = 1.;
          }
      }
    if (Utilities::MPI::max(failure.empty() ? 0 : 1, disc.mpi) > 0)
      throw PhysicsError(failure.empty() ? std::string("Output/Probes: a probe failed on "
                                                       "another rank") :
                                           failure);
    Utilities::MPI::sum(local, disc.mpi, local);
    Utilities::MPI::sum(found, disc.mpi, found);
    for (unsigned int k = 0; k < found.size(); ++k)
      {
        if (found[k] == 0.)
          throw InputError("Output/Probes: point '" + par.output.probes[k].name +
                           "' is outside the mesh");
        for (unsigned int j = 0; j < n_per_probe; ++j)
          local[k * n_per_probe + j] /= found[k];
      }
    return local;
  }



  template <int dim>
  const typename Reports<dim>::ProbeLocation &
  Reports<dim>::locate_probe(const unsigned int k, const Point<dim> &x) const
  {
    // The mesh does not move under the probes (they are referential points): search once.
    if (probe_locations.size() != par.output.probes.size())
      probe_locations.assign(par.output.probes.size(), ProbeLocation());
    ProbeLocation &loc = probe_locations[k];
    if (loc.searched)
      return loc;
    loc.searched = true;
    // Only the search may say that the point is not in (this rank's part of) the mesh.
    std::pair<typename DoFHandler<dim>::active_cell_iterator, Point<dim>> cp;
    try
      {
        cp = GridTools::find_active_cell_around_point(disc.mapping, disc.dof_handler, x);
      }
    catch (const std::exception &)
      {
        return loc;
      }
    if (cp.first.state() != IteratorState::valid || !cp.first->is_locally_owned())
      return loc;
    loc.here       = true;
    loc.cell       = cp.first;
    loc.unit_point = cp.second;
    // The quadrature point of the cell nearest to the probe (its fibre history).
    FEValues<dim> fq(disc.mapping[0],
                     cp.first->get_fe(),
                     disc.quadrature[0],
                     update_quadrature_points);
    fq.reinit(cp.first);
    for (unsigned int q = 1; q < fq.n_quadrature_points; ++q)
      if (fq.quadrature_point(q).distance(x) < fq.quadrature_point(loc.nearest_point).distance(x))
        loc.nearest_point = q;
    return loc;
  }


  template <int dim>
  std::vector<double>
  Reports<dim>::boundary_values(const Vector &solution, const StepData &step)
  {
    const unsigned int n_comp = disc.n_components;
    // Boundary reports from the unconstrained residual: at a boundary dof the internal force
    // of the converged state is the reaction; for p-tilde and each solute it is the step's
    // change of the amount, -dt times the outflow.
    std::vector<double> bvals;
    if (!par.output.boundary_reports.empty())
      {
        Vector full(disc.owned, disc.mpi);
        assembler.assemble(solution, full, step, AssemblyOptions::unconstrained());
        std::vector<double>                  sums(par.output.boundary_reports.size() * n_comp, 0.);
        std::vector<types::global_dof_index> fdofs;
        for (unsigned int k = 0; k < par.output.boundary_reports.size(); ++k)
          {
            std::set<types::global_dof_index> seen;
            // Ghost cells too: a dof this rank owns may lie only on a neighbour's face.
            for (const auto &cell : disc.dof_handler.active_cell_iterators())
              if (!cell->is_artificial())
                for (const auto f : cell->face_indices())
                  if (cell->face(f)->at_boundary() &&
                      cell->face(f)->boundary_id() == par.output.boundary_reports[k])
                    {
                      const auto &cfe = cell->get_fe();
                      fdofs.resize(cfe.n_dofs_per_face());
                      cell->face(f)->get_dof_indices(fdofs, cell->active_fe_index());
                      for (unsigned int i = 0; i < fdofs.size(); ++i)
                        if (disc.owned.is_element(fdofs[i]) && seen.insert(fdofs[i]).second)
                          sums[k * n_comp + cfe.face_system_to_component_index(i).first] -=
                            full[fdofs[i]];
                    }
          }
        Utilities::MPI::sum(sums, disc.mpi, sums);
        for (unsigned int k = 0; k < par.output.boundary_reports.size(); ++k)
          {
            // Sum of R_u at the boundary's dofs: the force the supports apply, int P N dA.
            for (unsigned int c = 0; c < dim; ++c)
              bvals.push_back(sums[k * n_comp + c]);
            for (unsigned int c = dim; c < n_comp; ++c)
              bvals.push_back(-sums[k * n_comp + c] / step.dt);
          }
      }

    return bvals;
  }



  template <int dim>
  std::vector<double>
  Reports<dim>::amounts(const Vector &ghosted, const StepData &step)
  {
    const physics::PointLayout &L = material.layout();
    // Total amount of each solute, int (J - phi_s) c dV, and the fluid volume.
    // With several mixture regions, also per region (material id) after the totals.
    const unsigned int n_per    = 1 + disc.n_solutes;
    const unsigned int n_groups = mixture_ids.size() > 1 ? 1 + mixture_ids.size() : 1;
    // With fibres, after the groups: mixture volume int J, solid volume int phi_s, and the
    // fibrin and collagen masses int rho dV (referential densities, reference volume).
    const unsigned int  n_fibre_amounts = material.fibres() ? 4 : 0;
    std::vector<double> amounts(n_per * n_groups + n_fibre_amounts, 0.);
    assembler.for_each_point(
      ghosted,
      [&](const auto &cell) { return !disc.is_solid(cell); }, // the mixture's amounts only
      [&](const auto        &cell,
          const auto        &fv,
          const unsigned int q,
          const auto &,
          const physics::PointEvaluation &e,
          const physics::PointHistory &) {
        const double       w = fv.JxW(q) * disc.weight(fv.quadrature_point(q));
        const unsigned int g =
          n_groups == 1 ?
            0 :
            1 + (std::find(mixture_ids.begin(), mixture_ids.end(), cell->material_id()) -
                 mixture_ids.begin());
        // The total (group 0), and the region's own group when there are several.
        const unsigned int groups[2] = {0u, g};
        for (unsigned int k = 0; k < (g > 0 ? 2u : 1u); ++k)
          {
            amounts[groups[k] * n_per] += e.out[L.fluid_storage] * w;
            for (unsigned int s = 0; s < disc.n_solutes; ++s)
              amounts[groups[k] * n_per + 1 + s] += e.out[L.solute_storage(s)] * w;
          }
        if (n_fibre_amounts > 0)
          {
            double *fa = &amounts[n_per * n_groups];
            fa[0] += e.J * w;
            fa[1] += e.phi_s * w;
            fa[2] += e.reaction.rho_f * w;
            fa[3] += e.reaction.rho_c * w;
          }
      },
      [](const auto &) {},
      PointLoop::step_end(step));
    Utilities::MPI::sum(amounts, disc.mpi, amounts);

    return amounts;
  }



  namespace
  {
    /** F_zA F_zB F_zC F_zD CC_ABCD, the solid's tangent along the axis z (times J). */
    double
    axial_tangent(const Tensor<2, 3> &F, const SymmetricTensor<4, 3> &CC, const unsigned int zz)
    {
      double c = 0.;
      for (unsigned int A = 0; A < 3; ++A)
        for (unsigned int B = 0; B < 3; ++B)
          for (unsigned int C = 0; C < 3; ++C)
            for (unsigned int D = 0; D < 3; ++D)
              c += F[zz][A] * F[zz][B] * F[zz][C] * F[zz][D] * CC[A][B][C][D];
      return c;
    }
  } // namespace



  template <int dim>
  bool
  Reports<dim>::section_cell(const typename DoFHandler<dim>::active_cell_iterator &cell,
                             std::vector<Tensor<1, 3>>                            &normals,
                             bool                                                 &midplane) const
  {
    if (disc.is_solid(cell))
      return false;
    normals.assign(GeometryInfo<dim>::faces_per_cell, Tensor<1, 3>());
    bool interface = false;
    midplane       = false;
    for (const auto f : cell->face_indices())
      {
        const auto face = cell->face(f);
        if (face->at_boundary())
          {
            if (std::abs(face->center()[dim - 1]) < 1e-9 * cell->diameter())
              midplane = true;
            continue;
          }
        const auto nb = cell->neighbor(f);
        if (!nb->is_active() || nb->active_fe_index() != 1) // not a solid region
          continue;
        // The face's reference unit normal, outward from the cell.
        Tensor<1, dim> N;
        if constexpr (dim == 2)
          {
            const Tensor<1, 2> t = face->vertex(1) - face->vertex(0);
            N                    = Tensor<1, 2>({t[1], -t[0]});
          }
        else
          N =
            cross_product_3d(face->vertex(3) - face->vertex(0), face->vertex(2) - face->vertex(1));
        if (N * (face->center() - cell->center()) < 0.)
          N = -N;
        for (unsigned int d = 0; d < dim; ++d)
          normals[f][d] = N[d] / N.norm();
        interface = true;
      }
    return interface || midplane;
  }



  template <int dim>
  std::vector<double>
  Reports<dim>::interface_and_section(const Vector &ghosted, const StepData &step)
  {
    // (1) The traction the thrombus carries on its interface with a solid region: at the
    // layer of quadrature points nearest to each interface face of a mixture cell,
    // t = sigma n with the total Cauchy stress (solid and fluid) and n the current unit
    // normal out of the thrombus (n ~ F^-T N); its normal part t.n (positive: pulling the
    // thrombus off the wall) and its shear |t - (t.n) n|, the largest of each.
    // (2) The axial tangent modulus of the thrombus section at the mid-plane z = 0: the
    // current-volume mean of the solid's spatial tangent c_zzzz = J^-1 F_zA F_zB F_zC F_zD
    // CC_ABCD over the mixture cells touching z = 0.
    const physics::PointLayout &L  = material.layout();
    const unsigned int          zz = disc.axisymmetric ? 1 : 2;
    double max_shear = -std::numeric_limits<double>::max(), max_normal = max_shear;
    double modulus = 0., volume = 0.;
    std::vector<Tensor<1, 3>> normals; // per face of the present cell (zero: not interface)
    bool                      midplane = false;
    assembler.for_each_point(
      ghosted,
      [&](const auto &cell) { return section_cell(cell, normals, midplane); },
      [&](const auto        &cell,
          const auto        &fv,
          const unsigned int q,
          const auto &,
          const physics::PointEvaluation &e,
          const physics::PointHistory &) {
        const Tensor<2, 3> F = e.F;
        if (midplane)
          {
            const double c  = axial_tangent(F, e.CC, zz);
            const double dv = e.J * fv.JxW(q) * disc.weight(fv.quadrature_point(q));
            modulus += c / e.J * dv;
            volume += dv;
          }
        const Point<dim> &xi = fv.get_quadrature().point(q);
        for (const auto f : cell->face_indices())
          {
            if (normals[f].norm() == 0.)
              continue;
            // Only the layer of points nearest to the face (in the unit cell).
            const unsigned int d    = f / 2;
            const double       dist = std::abs(xi[d] - (f % 2));
            bool               near = true;
            for (unsigned int r = 0; r < fv.n_quadrature_points; ++r)
              if (std::abs(fv.get_quadrature().point(r)[d] - (f % 2)) < dist - 1e-12)
                near = false;
            if (!near)
              continue;
            const Tensor<2, 3> sigma = e.cauchy(L);
            Tensor<1, 3>       n     = transpose(invert(F)) * normals[f];
            n /= n.norm();
            const Tensor<1, 3> t  = sigma * n;
            const double       tn = t * n;
            max_normal            = std::max(max_normal, tn);
            max_shear             = std::max(max_shear, (t - tn * n).norm());
          }
      },
      [](const auto &) {},
      PointLoop::step_end(step));
    max_shear  = Utilities::MPI::max(max_shear, disc.mpi);
    max_normal = Utilities::MPI::max(max_normal, disc.mpi);
    modulus    = Utilities::MPI::sum(modulus, disc.mpi);
    volume     = Utilities::MPI::sum(volume, disc.mpi);
    // A mesh with solid regions but no mixture cell beside one (every cell solid, or the wall
    // apart from the thrombus) has no interface, a vessel without mixture cells on z = 0 no
    // section: those columns have no value (NaN, an empty field in the CSV), not a sentinel.
    const double        none = std::numeric_limits<double>::quiet_NaN();
    const bool          any  = max_shear > -std::numeric_limits<double>::max();
    std::vector<double> v;
    if (!par.mesh.solid_regions.empty())
      {
        v.push_back(any ? max_shear : none);
        v.push_back(any ? max_normal : none);
      }
    if (par.mesh.generator && par.mesh.generator->midplane_section())
      v.push_back(volume > 0. ? modulus / volume : none);
    return v;
  }


  template <int dim>
  void
  Reports<dim>::set_up_tables()
  {
    constexpr unsigned int n_dir = materials::n_microsphere_directions;
    summary.probes.columns.push_back("time");
    for (const auto &pp : par.output.probes)
      for (const std::string &c : probe_fields.names())
        summary.probes.columns.push_back(pp.name + "_" + c);
    if (material.fibres())
      for (const auto &pp : par.output.probes)
        for (const char *family : {"fibrin", "collagen"})
          {
            Table t;
            t.columns.push_back("time");
            for (unsigned int b = 0; b < n_dir; ++b)
              t.columns.push_back("d" + Utilities::int_to_string(b + 1, 2));
            summary.direction_tables.emplace_back("probe_" + pp.name + "_" + family + ".csv", t);
          }
    const std::vector<std::string> fn = disc.axisymmetric ?
                                          std::vector<std::string>{"Fr", "Fz"} :
                                          std::vector<std::string>{"Fx", "Fy", "Fz"};
    summary.boundaries.columns.push_back("time");
    for (const auto id : par.output.boundary_reports)
      {
        for (const auto &c : fn)
          summary.boundaries.columns.push_back("b" + std::to_string(id) + "_" + c);
        summary.boundaries.columns.push_back("b" + std::to_string(id) + "_Q");
        for (const auto &sol : par.solutes.list)
          summary.boundaries.columns.push_back("b" + std::to_string(id) + "_" + sol.name + "_Q");
      }
    summary.amounts.columns = {"time", "fluid_volume"};
    for (const auto &sol : par.solutes.list)
      summary.amounts.columns.push_back(sol.name);
    if (mixture_ids.size() > 1)
      for (const auto id : mixture_ids)
        {
          summary.amounts.columns.push_back("fluid_volume@" + std::to_string(id));
          for (const auto &sol : par.solutes.list)
            summary.amounts.columns.push_back(sol.name + "@" + std::to_string(id));
        }
    if (material.fibres())
      for (const char *c : {"mixture_volume", "solid_volume", "fibrin", "collagen"})
        summary.amounts.columns.push_back(c);
    if (!par.mesh.solid_regions.empty())
      for (const char *c : {"interface_max_shear", "interface_max_normal"})
        summary.amounts.columns.push_back(c);
    if (par.mesh.generator && par.mesh.generator->midplane_section())
      summary.amounts.columns.push_back("axial_modulus_midplane");
  }



  template <int dim>
  void
  Reports<dim>::record(const Vector &solution, const Vector &ghosted, const StepData &step)
  {
    constexpr unsigned int    n_dir       = materials::n_microsphere_directions;
    const unsigned int        n_fields    = probe_fields.size();
    const unsigned int        n_per_probe = this->n_per_probe();
    const std::vector<double> local       = probe_values(ghosted);
    const std::vector<double> bvals       = boundary_values(solution, step);
    std::vector<double>       amounts     = this->amounts(ghosted, step);
    const std::vector<double> section     = interface_and_section(ghosted, step);
    amounts.insert(amounts.end(), section.begin(), section.end());
    if (summary.probes.columns.empty())
      set_up_tables();
    std::vector<double> row{step.time};
    for (unsigned int k = 0; k < par.output.probes.size(); ++k)
      {
        const double *pv = &local[k * n_per_probe];
        row.insert(row.end(), pv, pv + n_fields);
        if (material.fibres())
          for (unsigned int f = 0; f < 2; ++f)
            {
              std::vector<double> drow{step.time};
              drow.insert(drow.end(), pv + n_fields + f * n_dir, pv + n_fields + (f + 1) * n_dir);
              summary.direction_tables[2 * k + f].second.rows.push_back(drow);
            }
      }
    summary.probes.rows.push_back(row);
    std::vector<double> brow{step.time};
    brow.insert(brow.end(), bvals.begin(), bvals.end());
    summary.boundaries.rows.push_back(brow);
    std::vector<double> arow{step.time};
    arow.insert(arow.end(), amounts.begin(), amounts.end());
    summary.amounts.rows.push_back(arow);

    if (par.output.directory.empty())
      return;
    // Rank 0 writes; a failure there ends every rank with its message. Each table is written
    // whole (atomically) the first time, then grows by its new rows, so that the cost of a
    // step's output does not grow with the run and a killed run leaves only whole rows.
    write_collectively(disc.mpi, true, [&]() {
      for (const auto &[t, name] : {std::make_pair(&summary.probes, "probes.csv"),
                                    std::make_pair(&summary.boundaries, "boundaries.csv"),
                                    std::make_pair(&summary.amounts, "amounts.csv")})
        write_table(name, *t, false);
      for (const auto &[name, t] : summary.direction_tables)
        write_table(name, t, true);
    });
  }

  template <int dim>
  void
  Reports<dim>::write_table(const std::string &name, const Table &t, const bool directions)
  {
    TableFile &f = table_files[name];
    if (!f.file || t.rows.size() < f.rows)
      f.file = std::make_unique<AppendedFile>(par.output.directory + "/" + name,
                                              directions ? direction_table_csv(t) : table_csv(t),
                                              "Output/Directory (or -o)");
    else if (t.rows.size() > f.rows)
      {
        // The new rows in the format of table_csv (its first line, the header, dropped).
        Table tail;
        tail.rows.assign(t.rows.begin() + f.rows, t.rows.end());
        const std::string text = table_csv(tail);
        f.file->append(text.substr(text.find('\n') + 1));
      }
    f.rows = t.rows.size();
  }


  template class Reports<2>;
  template class Reports<3>;
} // namespace thrombosim
