/**
 * @file
 * The field-split AMG preconditioner (solvers/block_preconditioner.h).
 */

#include <deal.II/base/mpi.h>
#include <deal.II/lac/trilinos_precondition.h>

#include <thrombosim/base/exceptions.h>
#include <thrombosim/solvers/block_preconditioner.h>

#include <EpetraExt_MatrixMatrix.h>
#include <Epetra_Comm.h>
#include <Epetra_CrsMatrix.h>
#include <Epetra_Import.h>
#include <Epetra_Map.h>
#include <Epetra_MultiVector.h>
#include <Epetra_Vector.h>
#include <Ifpack_Chebyshev.h>
#include <Teuchos_ParameterList.hpp>
#include <algorithm>
#include <string>

namespace thrombosim
{
  using namespace dealii;

  /**
   * The p-multigrid level under the displacements' AMG: the vertex (Q1) space, the
   * interpolation P into the block's space, the Galerkin matrix P^T A P with its AMG, and a
   * Chebyshev smoother on the block.
   */
  struct VertexLevel
  {
    std::unique_ptr<Epetra_Map>            map;
    std::unique_ptr<Epetra_CrsMatrix>      P, A;
    TrilinosWrappers::PreconditionAMG      amg;
    std::unique_ptr<Epetra_MultiVector>    modes, rigid_modes;
    std::unique_ptr<Ifpack_Chebyshev>      smoother;
    mutable std::unique_ptr<Epetra_Vector> rc, ec, t, s;
  };

  /** One field's rows, the matrix its AMG was built on, and the AMG (or the vertex level). */
  struct BlockPreconditioner::Block
  {
    unsigned int                           field = 0;
    std::vector<int>                       local; // the field's positions in the owned unknowns
    std::unique_ptr<Epetra_Map>            map;
    std::unique_ptr<Epetra_CrsMatrix>      matrix;
    double                                 sign = 1.; // the AMG is of sign * block (positive)
    TrilinosWrappers::PreconditionAMG      amg;
    std::unique_ptr<Epetra_MultiVector>    modes, rigid_modes; // the AMG null space
    mutable std::unique_ptr<Epetra_Vector> r, z;
    std::unique_ptr<VertexLevel> vertex; // the displacements' p-multigrid, if used (not amg)
  };

  BlockPreconditioner::BlockPreconditioner()  = default;
  BlockPreconditioner::~BlockPreconditioner() = default;

  namespace
  {
    /**
     * ML's largest coarse problem for the displacements (deal.II's default too): a block of at
     * most this many unknowns is one level, solved directly, and gets no p-multigrid around it.
     */
    constexpr int ml_coarse_size = 2000;

    /**
     * The rows of @p A whose field (by @p row_field) is @p f and their entries in the columns
     * of field @p g (by @p col_field), on @p row_map x @p col_map (the blocks' own maps, with
     * the global numbers of the whole system).
     */
    std::unique_ptr<Epetra_CrsMatrix>
    extract(const Epetra_CrsMatrix           &A,
            const std::vector<unsigned char> &row_field,
            const std::vector<double>        &col_field,
            const unsigned int                f,
            const unsigned int                g,
            const Epetra_Map                 &row_map,
            const Epetra_Map                 &col_map)
    {
      auto                B = std::make_unique<Epetra_CrsMatrix>(Copy, row_map, 0);
      std::vector<int>    gids;
      std::vector<double> values;
      for (int i = 0; i < A.NumMyRows(); ++i)
        {
          if (row_field[i] != f)
            continue;
          int     n;
          double *v;
          int    *cols;
          A.ExtractMyRowView(i, n, v, cols);
          gids.clear();
          values.clear();
          for (int j = 0; j < n; ++j)
            if (static_cast<unsigned int>(col_field[cols[j]]) == g)
              {
                gids.push_back(A.ColMap().GID(cols[j]));
                values.push_back(v[j]);
              }
          int       row = A.RowMap().GID(i);
          const int ierr =
            B->InsertGlobalValues(row, static_cast<int>(gids.size()), values.data(), gids.data());
          AssertThrow(ierr >= 0, ExcMessage("block extraction failed"));
        }
      B->FillComplete(col_map, row_map);
      return B;
    }

    /** The sign that makes the block's diagonal positive on the whole (AMG needs it). */
    double
    positive_sign(const Epetra_CrsMatrix &B, const MPI_Comm comm)
    {
      Epetra_Vector d(B.RowMap());
      B.ExtractDiagonalCopy(d);
      double s = 0.;
      for (int i = 0; i < d.MyLength(); ++i)
        s += d[i];
      return Utilities::MPI::sum(s, comm) < 0. ? -1. : 1.;
    }

    /**
     * ML on an elasticity block @p B of @p map (dim unknowns per node, node by node, with the
     * nodes' coordinates @p points): the rigid-body modes as its null space, node-wise MIS
     * aggregation, @p cycles V-cycles per application. @p modes, @p rigid_modes keep the null
     * space alive for the AMG's life.
     */
    void
    initialize_elasticity_amg(TrilinosWrappers::PreconditionAMG   &amg,
                              const Epetra_CrsMatrix              &B,
                              const Epetra_Map                    &map,
                              const std::vector<double>           &points,
                              const unsigned int                   d,
                              const bool                           higher_order,
                              const int                            cycles,
                              std::unique_ptr<Epetra_MultiVector> &modes,
                              std::unique_ptr<Epetra_MultiVector> &rigid_modes)
    {
      const unsigned int                                n_nodes = map.NumMyElements() / d;
      TrilinosWrappers::PreconditionAMG::AdditionalData data;
      data.elliptic = true;
      // Not ML's default threshold, 1e-4: faster per solve on small meshes, but its Krylov
      // iterations grow with the mesh, and 0.02 keeps them nearly flat (doc/performance.md,
      // "The scalable solver", Displacements).
      data.aggregation_threshold = 0.02;
      // Chebyshev, four sweeps: fewer Krylov iterations than two for the same time (ibid.).
      data.smoother_sweeps       = 4;
      data.higher_order_elements = higher_order;
      // The translations as deal.II gives them (one constant mode per component); the
      // rotations are added to ML's list below.
      data.constant_modes.assign(d, std::vector<bool>(n_nodes * d, false));
      for (unsigned int k = 0; k < n_nodes * d; ++k)
        data.constant_modes[k % d][k] = true; // node by node
      // The rigid-body modes: dim translations, then the rotations (1 in 2D, 3 in 3D).
      Teuchos::ParameterList list;
      data.set_parameters(list, modes, B);
      const unsigned int n_modes = d == 3 ? 6 : 3;
      rigid_modes                = std::make_unique<Epetra_MultiVector>(map, n_modes, true);
      Epetra_MultiVector &m      = *rigid_modes;
      for (unsigned int n = 0; n < n_nodes; ++n)
        {
          const double *x = &points[d * n];
          for (unsigned int c = 0; c < d; ++c)
            m[c][d * n + c] = 1.;
          if (d == 2)
            {
              m[2][d * n]     = -x[1];
              m[2][d * n + 1] = x[0];
            }
          else
            {
              m[3][d * n] = -x[1], m[3][d * n + 1] = x[0];     // about z
              m[4][d * n + 1] = -x[2], m[4][d * n + 2] = x[1]; // about x
              m[5][d * n] = x[2], m[5][d * n + 2] = -x[0];     // about y
            }
        }
      list.set("null space: type", "pre-computed");
      list.set("null space: dimension", static_cast<int>(n_modes));
      list.set("null space: vectors", m.Values());
      // The dim rows of a node are one node to ML: it aggregates nodes, not single rows
      // (without this it mixed the components of a node across aggregates). MIS, not
      // uncoupled, aggregation: aggregates may span the ranks. Both save time and memory at
      // the same Krylov iterations (doc/performance.md, "The scalable solver", Displacements).
      list.set("PDE equations", static_cast<int>(d));
      list.set("aggregation: type", "MIS");
      list.set("cycle applications", cycles);
      list.set("coarse: max size", ml_coarse_size);
      amg.initialize(B, list);
    }

    /** True for the rows of @p B that hold their diagonal alone (constrained unknowns). */
    std::vector<bool>
    diagonal_rows(const Epetra_CrsMatrix &B)
    {
      std::vector<bool> fixed(B.NumMyRows(), true);
      for (int i = 0; i < B.NumMyRows(); ++i)
        {
          int     n;
          double *v;
          int    *cols;
          B.ExtractMyRowView(i, n, v, cols);
          const int gi = B.RowMap().GID(i);
          for (int j = 0; j < n && fixed[i]; ++j)
            if (v[j] != 0. && B.ColMap().GID(cols[j]) != gi)
              fixed[i] = false;
        }
      return fixed;
    }

    /**
     * The vertex level of the displacement block @p u (rows @p map, node by node): P from the
     * layout's Q1 weights, with the constrained unknowns kept out of the coarse space (a
     * constrained vertex is its own coarse unknown alone, a constrained unknown receives
     * nothing from the others), A_c = P^T A P, its AMG, and the Chebyshev smoother on @p u.
     */
    std::unique_ptr<VertexLevel>
    make_vertex_level(const Epetra_CrsMatrix &u, const Epetra_Map &map, const FieldLayout &layout)
    {
      auto               L = std::make_unique<VertexLevel>();
      const unsigned int d = layout.dim, n_nodes = map.NumMyElements() / d;
      AssertThrow(layout.u_coarse_start.size() == n_nodes + 1,
                  ExcMessage("the field layout has no vertex space"));
      const std::vector<bool> fixed     = diagonal_rows(u); // in the block's (node) order
      const auto              is_vertex = [&](const unsigned int n) {
        return layout.u_coarse_start[n + 1] - layout.u_coarse_start[n] == 1;
      };
      // The coarse unknowns: the owned vertices' unknowns, in the block's order.
      std::vector<int>    coarse_gids;
      std::vector<double> coarse_points;
      for (unsigned int n = 0; n < n_nodes; ++n)
        if (is_vertex(n))
          {
            for (unsigned int c = 0; c < d; ++c)
              {
                coarse_gids.push_back(map.GID(d * n + c));
                coarse_points.push_back(layout.u_node_points[d * n + c]);
              }
          }
      L->map = std::make_unique<Epetra_Map>(
        -1, static_cast<int>(coarse_gids.size()), coarse_gids.data(), 0, map.Comm());
      // Whether each coarse unknown is constrained, seen from every rank that interpolates it.
      Epetra_Vector coarse_fixed(*L->map);
      for (int k = 0; k < L->map->NumMyElements(); ++k)
        coarse_fixed[k] = fixed[map.LID(L->map->GID(k))] ? 1. : 0.;
      L->P = std::make_unique<Epetra_CrsMatrix>(Copy, map, 8);
      std::vector<int>    cols;
      std::vector<double> vals;
      for (unsigned int n = 0; n < n_nodes; ++n)
        for (unsigned int c = 0; c < d; ++c)
          {
            const int row = map.GID(d * n + c);
            cols.clear();
            vals.clear();
            if (!fixed[d * n + c])
              for (unsigned int e = layout.u_coarse_start[n]; e < layout.u_coarse_start[n + 1]; ++e)
                {
                  cols.push_back(static_cast<int>(layout.u_coarse_dofs[d * e + c]));
                  vals.push_back(layout.u_coarse_weight[e]);
                }
            else if (is_vertex(n))
              {
                cols.push_back(row);
                vals.push_back(1.);
              }
            const int ierr = L->P->InsertGlobalValues(row,
                                                      static_cast<int>(cols.size()),
                                                      vals.data(),
                                                      cols.data());
            AssertThrow(ierr >= 0, ExcMessage("vertex level: interpolation failed"));
          }
      L->P->FillComplete(*L->map, map);
      {
        // A free unknown takes nothing from a constrained vertex.
        Epetra_Vector col_fixed(L->P->ColMap());
        col_fixed.Import(coarse_fixed, Epetra_Import(L->P->ColMap(), *L->map), Insert);
        for (int i = 0; i < L->P->NumMyRows(); ++i)
          {
            int     n;
            double *v;
            int    *c;
            L->P->ExtractMyRowView(i, n, v, c);
            for (int j = 0; j < n; ++j)
              if (col_fixed[c[j]] != 0. && L->P->ColMap().GID(c[j]) != map.GID(i))
                v[j] = 0.;
          }
      }
      Epetra_CrsMatrix AP(Copy, map, 0);
      int              ierr = EpetraExt::MatrixMatrix::Multiply(u, false, *L->P, false, AP);
      AssertThrow(ierr == 0, ExcMessage("vertex level: A P failed"));
      L->A = std::make_unique<Epetra_CrsMatrix>(Copy, *L->map, 0);
      ierr = EpetraExt::MatrixMatrix::Multiply(*L->P, true, AP, false, *L->A);
      AssertThrow(ierr == 0, ExcMessage("vertex level: P^T A P failed"));
      // Two V-cycles on the vertex problem: with one, the block's iterations grow with the
      // mesh, with two they stay flat (doc/performance.md, "The scalable solver", the
      // p-multigrid). The vertex problem has an eighth of the unknowns: the second is cheap.
      initialize_elasticity_amg(
        L->amg, *L->A, *L->map, coarse_points, d, false, 2, L->modes, L->rigid_modes);

      // The smoother: Chebyshev in D^-1 A over [lambda_max / ratio, lambda_max].
      Epetra_Vector inv_diag(map);
      u.ExtractDiagonalCopy(inv_diag);
      for (int i = 0; i < inv_diag.MyLength(); ++i)
        inv_diag[i] = inv_diag[i] != 0. ? 1. / inv_diag[i] : 0.;
      double             lambda_max = 0.;
      const unsigned int seed       = 1;
      ierr = Ifpack_Chebyshev::PowerMethod(u, inv_diag, 20, lambda_max, &seed);
      AssertThrow(ierr == 0 && lambda_max > 0.,
                  ExcMessage("vertex level: no largest eigenvalue for the smoother"));
      L->smoother = std::make_unique<Ifpack_Chebyshev>(&u);
      Teuchos::ParameterList list;
      list.set("chebyshev: degree", 4);
      list.set("chebyshev: max eigenvalue", 1.1 * lambda_max);
      list.set("chebyshev: ratio eigenvalue", 30.);
      list.set("chebyshev: zero starting solution", true);
      ierr = L->smoother->SetParameters(list);
      ierr = ierr == 0 ? L->smoother->Initialize() : ierr;
      ierr = ierr == 0 ? L->smoother->Compute() : ierr;
      AssertThrow(ierr == 0, ExcMessage("vertex level: smoother set-up failed"));
      L->rc = std::make_unique<Epetra_Vector>(*L->map);
      L->ec = std::make_unique<Epetra_Vector>(*L->map);
      L->t  = std::make_unique<Epetra_Vector>(map);
      L->s  = std::make_unique<Epetra_Vector>(map);
      return L;
    }

    /** z = one p-multigrid cycle on r: smooth, correct from the vertex level, smooth. */
    int
    vertex_cycle(const VertexLevel      &L,
                 const Epetra_CrsMatrix &A,
                 const Epetra_Vector    &r,
                 Epetra_Vector          &z)
    {
      int ierr = L.smoother->ApplyInverse(r, z);
      A.Multiply(false, z, *L.t);
      L.t->Update(1., r, -1.); // t = r - A z
      L.P->Multiply(true, *L.t, *L.rc);
      ierr += L.amg.trilinos_operator().ApplyInverse(*L.rc, *L.ec);
      L.P->Multiply(false, *L.ec, *L.s);
      z.Update(1., *L.s, 1.);
      A.Multiply(false, z, *L.t);
      L.t->Update(1., r, -1.);
      ierr += L.smoother->ApplyInverse(*L.t, *L.s);
      z.Update(1., *L.s, 1.);
      return ierr;
    }
  } // namespace



  void
  BlockPreconditioner::initialize(const TrilinosWrappers::SparseMatrix &A_in,
                                  const FieldLayout                    &layout,
                                  const bool                            p_multigrid)
  {
    matrix                       = &A_in;
    const Epetra_CrsMatrix &A    = A_in.trilinos_matrix();
    const MPI_Comm          comm = A_in.get_mpi_communicator();
    AssertThrow(static_cast<int>(layout.field_of_owned.size()) == A.NumMyRows(),
                ExcMessage("the field layout does not match the matrix"));
    // The field of every column this rank's rows touch (ghost columns included).
    Epetra_Vector row_field(A.RowMap()), col_field(A.ColMap());
    for (int i = 0; i < A.NumMyRows(); ++i)
      row_field[i] = layout.field_of_owned[i];
    col_field.Import(row_field, Epetra_Import(A.ColMap(), A.RowMap()), Insert);
    const std::vector<double> col_fields(col_field.Values(),
                                         col_field.Values() + col_field.MyLength());

    blocks.clear();
    std::vector<Block *> of_field(layout.n_fields, nullptr);
    for (unsigned int f = 0; f < layout.n_fields; ++f)
      {
        auto b   = std::make_unique<Block>();
        b->field = f;
        if (f == 0)
          {
            // Every displacement unknown in a node of dim, each node with its coordinates.
            AssertThrow(layout.u_by_node.size() ==
                            std::size_t(std::count(layout.field_of_owned.begin(),
                                                   layout.field_of_owned.end(),
                                                   0)) &&
                          layout.u_node_points.size() == layout.u_by_node.size(),
                        ExcMessage("the field layout does not list the displacements by node"));
            b->local.assign(layout.u_by_node.begin(), layout.u_by_node.end());
          }
        else
          for (unsigned int i = 0; i < layout.field_of_owned.size(); ++i)
            if (layout.field_of_owned[i] == f)
              b->local.push_back(static_cast<int>(i));
        if (Utilities::MPI::sum(b->local.size(), comm) == 0)
          continue; // e.g. no solute on a mesh
        // The block's map: the system's global numbers of its rows, in the block's order.
        std::vector<int> gids(b->local.size());
        for (unsigned int k = 0; k < gids.size(); ++k)
          gids[k] = static_cast<int>(layout.owned.nth_index_in_set(b->local[k]));
        b->map =
          std::make_unique<Epetra_Map>(-1, static_cast<int>(gids.size()), gids.data(), 0, A.Comm());
        b->r        = std::make_unique<Epetra_Vector>(*b->map);
        b->z        = std::make_unique<Epetra_Vector>(*b->map);
        of_field[f] = b.get();
        blocks.push_back(std::move(b));
      }

    for (auto &b : blocks)
      {
        const unsigned int f = b->field;
        b->matrix = extract(A, layout.field_of_owned, col_fields, f, f, *b->map, *b->map);
        if (f == 1 && of_field[0] != nullptr)
          {
            // SIMPLE: S = A_pp - A_pu diag(A_uu)^-1 A_up.
            // (u's block is set up already: its matrix is sign * A_uu.)
            const Block &u  = *of_field[0];
            auto       A_up = extract(A, layout.field_of_owned, col_fields, 0, 1, *u.map, *b->map);
            const auto A_pu = extract(A, layout.field_of_owned, col_fields, 1, 0, *b->map, *u.map);
            Epetra_Vector d(*u.map);
            u.matrix->ExtractDiagonalCopy(d);
            for (int i = 0; i < d.MyLength(); ++i)
              d[i] = d[i] != 0. ? u.sign / d[i] : 0.;
            A_up->LeftScale(d);
            Epetra_CrsMatrix C(Copy, *b->map, 0);
            int ierr = EpetraExt::MatrixMatrix::Multiply(*A_pu, false, *A_up, false, C);
            AssertThrow(ierr == 0, ExcMessage("Schur approximation: product failed"));
            Epetra_CrsMatrix *S = nullptr;
            ierr = EpetraExt::MatrixMatrix::Add(*b->matrix, false, 1., C, false, -1., S);
            AssertThrow(ierr == 0 && S != nullptr, ExcMessage("Schur approximation: sum failed"));
            S->FillComplete(*b->map, *b->map);
            b->matrix.reset(S);
          }
        b->sign = positive_sign(*b->matrix, comm);
        if (b->sign < 0.)
          b->matrix->Scale(-1.);
        if (f != 0)
          {
            TrilinosWrappers::PreconditionAMG::AdditionalData data;
            data.elliptic              = true;
            data.aggregation_threshold = 1e-4;
            // Four Chebyshev sweeps, not two: with the p-multigrid as few Krylov iterations as
            // with this small block solved exactly (doc/performance.md, "The scalable solver",
            // Fluid pressure).
            data.smoother_sweeps = 4;
            b->amg.initialize(*b->matrix, data);
          }
        else if (p_multigrid && !layout.u_coarse_start.empty() &&
                 b->map->NumGlobalElements() > ml_coarse_size)
          b->vertex = make_vertex_level(*b->matrix, *b->map, layout);
        else
          initialize_elasticity_amg(b->amg,
                                    *b->matrix,
                                    *b->map,
                                    layout.u_node_points,
                                    layout.dim,
                                    layout.higher_order_u,
                                    1,
                                    b->modes,
                                    b->rigid_modes);
      }
    residual.reinit(A_in.locally_owned_range_indices(), comm);
  }



  void
  BlockPreconditioner::vmult(TrilinosWrappers::MPI::Vector       &dst,
                             const TrilinosWrappers::MPI::Vector &src) const
  {
    dst        = 0.;
    bool first = true;
    for (const auto &b : blocks)
      {
        // The residual of what the earlier fields' corrections leave (the lower part).
        if (first)
          residual = src;
        else
          {
            matrix->vmult(residual, dst);
            residual.sadd(-1., 1., src);
          }
        first           = false;
        const double *r = residual.trilinos_vector()[0];
        for (unsigned int k = 0; k < b->local.size(); ++k)
          (*b->r)[k] = b->sign * r[b->local[k]];
        const int ierr = b->vertex ? vertex_cycle(*b->vertex, *b->matrix, *b->r, *b->z) :
                                     b->amg.trilinos_operator().ApplyInverse(*b->r, *b->z);
        AssertThrow(ierr == 0, ExcMessage("AMG V-cycle failed"));
        double *x = dst.trilinos_vector()[0];
        for (unsigned int k = 0; k < b->local.size(); ++k)
          x[b->local[k]] = (*b->z)[k];
      }
  }
} // namespace thrombosim
