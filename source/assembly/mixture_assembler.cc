/**
 * @file
 * Cell and face loops of the mixture problem (assembly/mixture_assembler.h).
 */

#include <deal.II/base/mpi.h>
#include <deal.II/base/work_stream.h>
#include <deal.II/grid/filtered_iterator.h>
#include <deal.II/lac/full_matrix.h>

#include <thrombosim/assembly/mixture_assembler.h>
#include <thrombosim/base/exceptions.h>
#include <thrombosim/base/text.h>

#include <string>

namespace thrombosim
{
  using namespace dealii;

  template <int dim>
  MixtureAssembler<dim>::MixtureAssembler(const Discretisation<dim>      &disc,
                                          const physics::MixtureMaterial &material,
                                          const BoundaryConditions<dim>  &bcs)
    : disc(disc)
    , material(material)
    , bcs(bcs)
  {}



  template <int dim>
  MixtureAssembler<dim>::Scratch::Scratch(const Discretisation<dim> &disc)
    : disc(disc)
    , cell_values(disc.mapping,
                  disc.fe,
                  disc.quadrature,
                  update_values | update_gradients | update_quadrature_points | update_JxW_values)
    , face_values(disc.mapping,
                  disc.fe,
                  disc.face_quadrature,
                  update_values | update_gradients | update_quadrature_points |
                    update_normal_vectors | update_JxW_values)
  {}



  template <int dim>
  MixtureAssembler<dim>::Scratch::Scratch(const Scratch &other)
    : Scratch(other.disc)
  {}



  template <int dim>
  typename MixtureAssembler<dim>::Scratch &
  MixtureAssembler<dim>::serial_scratch()
  {
    if (!main_scratch)
      main_scratch = std::make_unique<Scratch>(disc);
    return *main_scratch;
  }



  template <int dim>
  void
  MixtureAssembler<dim>::setup_history(const std::vector<double> &initial_concentrations)
  {
    // The wall kernel: once per run, after the discretisation has chosen its space.
    if (material.decoupled_wall() != nullptr)
      wall_kernel = std::make_unique<const assembly::WallCell<dim>>(*material.decoupled_wall(),
                                                                    disc.wall_space);
    for (const auto &cell : disc.tria.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          history.template initialize<physics::PointHistory>(cell, disc.quadrature[0].size());
          const bool thrombus = !disc.solid_ids.count(cell->material_id());
          for (auto &h : history.get_data(cell))
            material.initialize(*h, thrombus, initial_concentrations);
        }
  }



  template <int dim>
  void
  MixtureAssembler<dim>::evaluate_point(const dealii::Vector<double>      &values,
                                        const std::vector<Tensor<1, dim>> &gradients,
                                        const double                       R,
                                        const physics::PointRequest       &request,
                                        physics::PointEvaluation          &e) const
  {
    // Point inputs x = (F, p, Grad p, c_i, Grad c_i), 3D-embedded (PointLayout).
    const physics::PointLayout &L = material.layout();
    Tensor<2, dim>              grad_u;
    Tensor<1, dim>              u;
    for (unsigned int a = 0; a < dim; ++a)
      {
        u[a]      = values[a];
        grad_u[a] = gradients[a];
      }
    e.F = unit_symmetric_tensor<3>() + embed_gradient<dim>(grad_u, u, R, disc.axisymmetric);
    e.x.resize(L.n_inputs());
    for (unsigned int a = 0; a < 3; ++a)
      for (unsigned int b = 0; b < 3; ++b)
        e.x[L.F + 3 * a + b] = e.F[a][b];
    e.x[L.p] = values[dim];
    for (unsigned int a = 0; a < 3; ++a)
      e.x[L.grad_p + a] = a < dim ? gradients[dim][a] : 0.;
    for (unsigned int k = 0; k < L.n_solutes; ++k)
      {
        e.x[L.c(k)] = values[dim + 1 + k];
        for (unsigned int a = 0; a < 3; ++a)
          e.x[L.grad_c(k) + a] = a < dim ? gradients[dim + 1 + k][a] : 0.;
      }
    material.evaluate(request, e);
  }



  template <int dim>
  void
  MixtureAssembler<dim>::assemble(const Vector                   &state,
                                  Vector                         &residual,
                                  const StepData                 &step,
                                  const AssemblyOptions          &options,
                                  TrilinosWrappers::SparseMatrix *jacobian)
  {
    const bool with_matrix = options.with_matrix;
    Assert(!with_matrix || jacobian != nullptr, ExcInternalError());
    Vector state_ghosted(disc.owned, disc.relevant, disc.mpi);
    state_ghosted = state;
    if (with_matrix)
      *jacobian = 0.;
    residual = 0.;

    // Cells in parallel threads (WorkStream: per-thread Scratch, the copier serial and in
    // cell order, so that the sums are the same whatever the number of threads).
    bool        failed = false;
    std::string failure;
    const auto  worker =
      [&](const typename DoFHandler<dim>::active_cell_iterator &cell, Scratch &sc, CellCopy &copy) {
        const unsigned int n = cell->get_fe().n_dofs_per_cell();
        copy.matrix.reinit(with_matrix ? n : 0, with_matrix ? n : 0);
        copy.rhs.reinit(n);
        copy.dofs.resize(n);
        cell->get_dof_indices(copy.dofs);
        copy.failed = false;
        try
          {
            assemble_cell(cell, state_ghosted, with_matrix, step, sc, copy.matrix, copy.rhs);
            assemble_faces(cell, state_ghosted, with_matrix, step, sc, copy.matrix, copy.rhs);
          }
        catch (const PhysicsError &ex)
          {
            // Where: the cell centre (axisymmetric: r, z), so that a user finds the place.
            copy.failed  = true;
            copy.failure = std::string(ex.what()) + " in the cell centred at (";
            for (unsigned int d = 0; d < dim; ++d)
              copy.failure += (d ? ", " : "") + scientific(cell->center()[d]);
            copy.failure += ") mm";
          }
      };
    const auto copier = [&](const CellCopy &copy) {
      if (copy.failed || failed)
        {
          if (!failed)
            failure = copy.failure;
          failed = true;
          return;
        }
      if (options.apply_constraints)
        {
          if (with_matrix)
            bcs.constraints.distribute_local_to_global(
              copy.matrix, copy.rhs, copy.dofs, *jacobian, residual);
          else
            bcs.constraints.distribute_local_to_global(copy.rhs, copy.dofs, residual);
        }
      else
        residual.add(copy.dofs, copy.rhs);
    };
    const auto cells = filter_iterators(disc.dof_handler.active_cell_iterators(),
                                        IteratorFilters::LocallyOwnedCell());
    WorkStream::run(cells.begin(), cells.end(), worker, copier, Scratch(disc), CellCopy());

    // Every rank learns of a failure anywhere, so that all of them cut the step together.
    if (with_matrix)
      jacobian->compress(VectorOperation::add);
    residual.compress(VectorOperation::add);
    if (Utilities::MPI::max(failed ? 1 : 0, disc.mpi) > 0)
      throw PhysicsError(failed ? failure : std::string("inadmissible state on another rank"));
  }



  template <int dim>
  void
  MixtureAssembler<dim>::assemble_cell(const typename DoFHandler<dim>::active_cell_iterator &cell,
                                       const Vector           &state_ghosted,
                                       const bool              with_matrix,
                                       const StepData         &step,
                                       Scratch                &sc,
                                       FullMatrix<double>     &cell_matrix,
                                       dealii::Vector<double> &cell_rhs)
  {
    const physics::PointLayout &L            = material.layout();
    const unsigned int          nx           = L.n_inputs();
    const unsigned int          no           = L.n_outputs();
    hp::FEValues<dim>          &hp_fe_values = sc.cell_values;
    hp_fe_values.reinit(cell);
    const FEValues<dim>                      &fv    = hp_fe_values.get_present_fe_values();
    const auto                               &cfe   = cell->get_fe();
    const unsigned int                        n     = cfe.n_dofs_per_cell();
    const unsigned int                        nq    = fv.n_quadrature_points;
    std::vector<dealii::Vector<double>>      &vals  = sc.vals;
    std::vector<std::vector<Tensor<1, dim>>> &grads = sc.grads;
    // Per-dof shape data at one quadrature point: the value and the 3D-embedded gradient.
    std::vector<unsigned int> &comp  = sc.comp;
    std::vector<double>       &N_val = sc.N_val;
    std::vector<Tensor<1, 3>> &gradN = sc.gradN;
    // d out / d dof_j, output-major (Dj[o * n + j]). For the stress outputs it holds the
    // whole linearised first Piola stress, solid part included (see Q below).
    std::vector<double>      &Dj = sc.Dj;
    physics::PointEvaluation &e  = sc.e;
    comp.resize(n);
    N_val.resize(n);
    gradN.resize(n);
    Dj.resize(n * no);
    for (unsigned int i = 0; i < n; ++i)
      comp[i] = cfe.system_to_component_index(i).first;

    if (is_wall(cell))
      {
        // The venous wall: the condensed kernel's internal force r = dPi/du (this rhs holds
        // -R) and its exact tangent.
        evaluate_wall_cell(cell, fv, state_ghosted, with_matrix, sc.wall);
        const assembly::WallCellResult &wr = sc.wall.result;
        for (unsigned int i = 0; i < n; ++i)
          cell_rhs(i) -= wr.residual(i);
        if (with_matrix)
          cell_matrix.add(1., wr.tangent);
        return;
      }

    resize_point_data<dim>(nq, disc.n_components, vals, grads);
    fv.get_function_values(state_ghosted, vals);
    fv.get_function_gradients(state_ghosted, grads);
    const auto hist = history.get_data(cell);
    for (unsigned int q = 0; q < nq; ++q)
      {
        const Point<dim>     &x = fv.quadrature_point(q);
        const double          R = x[0];
        const double          w = fv.JxW(q) * disc.weight(x);
        physics::PointRequest request;
        request.history     = hist[q].get();
        request.reaction_dt = step.reaction_dt;
        request.T_a         = step.T_a;
        request.write_trial = true;
        request.derivatives = with_matrix;
        request.solid       = disc.is_solid(cell);
        evaluate_point(vals[q], grads[q], R, request, e);
        const Tensor<2, 3> P = e.first_piola(L);
        for (unsigned int i = 0; i < n; ++i)
          {
            N_val[i] = fv.shape_value(i, q);
            gradN[i] = embed_vector<dim>(fv.shape_grad(i, q));
          }
        for (unsigned int i = 0; i < n; ++i)
          {
            const unsigned int c = comp[i];
            if (c < dim)
              {
                // P : G_i with G_i = e_c (x) Grad N_i (+ the hoop entry N_i / R).
                double s = 0.;
                for (unsigned int b = 0; b < dim; ++b)
                  s += P[c][b] * gradN[i][b];
                if (disc.axisymmetric && c == 0)
                  s += P[2][2] * (N_val[i] / R);
                cell_rhs(i) -= s * w;
              }
            else
              {
                // storage and flux outputs of this field
                const unsigned int f        = c - dim; // 0: fluid, 1 + k: solute k
                const unsigned int os       = L.storage(f);
                const unsigned int of       = L.flux(f);
                double             flux_dot = 0.;
                for (unsigned int a = 0; a < 3; ++a)
                  flux_dot += gradN[i][a] * e.out[of + a];
                const double dS = (e.out[os] - hist[q]->storage_n[f]) -
                                  step.a_nm1 * (hist[q]->storage_n[f] - hist[q]->storage_nm1[f]);
                cell_rhs(i) -= (N_val[i] * dS - step.dt * flux_dot) * w;
              }
          }

        if (with_matrix)
          add_point_matrix(n, nx, no, R, w, step.dt, sc, cell_matrix);
      }
  }



  template <int dim>
  void
  MixtureAssembler<dim>::evaluate_wall_cell(
    const typename DoFHandler<dim>::active_cell_iterator &cell,
    const FEValues<dim>                                  &fv,
    const Vector                                         &state_ghosted,
    const bool                                            with_tangent,
    WallScratch                                          &ws) const
  {
    const auto        &fe = cell->get_fe();
    const unsigned int n  = fe.n_dofs_per_cell();
    ws.u_dofs.resize(n);
    ws.u_values.resize(n);
    ws.dof_values.reinit(n);
    cell->get_dof_values(state_ghosted, ws.dof_values);
    for (unsigned int j = 0; j < n; ++j)
      {
        Assert(fe.system_to_component_index(j).first < dim,
               ExcMessage("a dof of a solid cell that is not a displacement dof"));
        ws.u_dofs[j]   = j;
        ws.u_values[j] = ws.dof_values(j);
      }
    assembly::fill_wall_cell_data(fv, ws.u_dofs, ws.u_values, disc.axisymmetric, ws.data);
    wall_kernel->evaluate(ws.data, ws.result, with_tangent);
  }



  template <int dim>
  void
  MixtureAssembler<dim>::set_wall_stress(const unsigned int        q,
                                         const WallScratch        &ws,
                                         physics::PointEvaluation &e)
  {
    const Tensor<2, 3> F_inv = invert(e.F);
    e.S = symmetrize(e.J * (F_inv * Tensor<2, 3>(ws.result.cauchy[q]) * transpose(F_inv)));
  }



  template <int dim>
  void
  MixtureAssembler<dim>::assemble_faces(const typename DoFHandler<dim>::active_cell_iterator &cell,
                                        const Vector           &state_ghosted,
                                        const bool              with_matrix,
                                        const StepData         &step,
                                        Scratch                &sc,
                                        FullMatrix<double>     &cell_matrix,
                                        dealii::Vector<double> &cell_rhs) const
  {
    const FaceLoads &loads = step.loads;
    const auto      &kinds = bcs.kinds();
    // The kinds with a load on the face: every face kind of the registry is looked up here,
    // so none can be left out.
    std::vector<std::pair<const BoundaryCondition<dim> *, const FaceLoad *>> acting;
    for (const auto f : cell->face_indices())
      {
        if (!cell->face(f)->at_boundary())
          continue;
        const types::boundary_id bid = cell->face(f)->boundary_id();
        acting.clear();
        for (unsigned int k = 0; k < loads.by_kind.size(); ++k)
          {
            const auto it = loads.by_kind[k].find(bid);
            if (it != loads.by_kind[k].end())
              acting.emplace_back(kinds[k].get(), &it->second);
          }
        if (acting.empty())
          continue;
        sc.face_values.reinit(cell, f);
        const FEFaceValues<dim> &ff = sc.face_values.get_present_fe_values();
        const unsigned int       nf = ff.n_quadrature_points;
        resize_point_data<dim>(nf, disc.n_components, sc.face_vals, sc.face_grads);
        ff.get_function_values(state_ghosted, sc.face_vals);
        ff.get_function_gradients(state_ghosted, sc.face_grads);
        for (unsigned int q = 0; q < nf; ++q)
          {
            const Point<dim>    &x = ff.quadrature_point(q);
            const FacePoint<dim> p{ff,
                                   q,
                                   sc.comp,
                                   ff.JxW(q) * disc.weight(x),
                                   step.dt,
                                   disc.axisymmetric,
                                   sc.face_vals[q],
                                   sc.face_grads[q],
                                   sc.N_val};
            for (const auto &[kind, load] : acting)
              kind->face_term(*load, p, with_matrix, cell_matrix, cell_rhs);
          }
      }
  }



  template <int dim>
  materials::HistoryMemory
  MixtureAssembler<dim>::commit_history(const Vector &ghosted,
                                        const double  react_dt,
                                        const double  T_a,
                                        double       &n_points)
  {
    materials::HistoryMemory memory;
    n_points = 0.;
    PointLoop loop;
    loop.reaction_dt = react_dt;
    loop.T_a         = T_a;
    loop.write_trial = true;
    for_each_point(
      ghosted,
      [](const auto &) { return true; },
      [&](const auto &,
          const auto &,
          unsigned int,
          const auto &,
          const physics::PointEvaluation &e,
          physics::PointHistory          &h) {
        material.commit(h, e);
        if (h.fibres)
          {
            memory += h.fibres->memory();
            n_points += 1.;
          }
      },
      [](const auto &) {},
      loop);
    return memory;
  }

  template class MixtureAssembler<2>;
  template class MixtureAssembler<3>;
} // namespace thrombosim
