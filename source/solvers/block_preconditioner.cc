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
#include <Teuchos_ParameterList.hpp>
#include <algorithm>
#include <string>

namespace thrombosim
{
  using namespace dealii;

  /** One field's rows, the matrix its AMG was built on, and the AMG. */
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
  };

  BlockPreconditioner::BlockPreconditioner()  = default;
  BlockPreconditioner::~BlockPreconditioner() = default;

  namespace
  {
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
  } // namespace



  void
  BlockPreconditioner::initialize(const TrilinosWrappers::SparseMatrix &A_in,
                                  const FieldLayout                    &layout)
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
        TrilinosWrappers::PreconditionAMG::AdditionalData data;
        data.elliptic = true;
        // ML's default threshold, 1e-4, is 40 % faster on the displacements at 70k unknowns but
        // its Krylov iterations grow with the mesh (+31 % from 10k to 70k unknowns); 0.02
        // keeps them within 12 % (bench/bench_solvers.py).
        data.aggregation_threshold = f == 0 ? 0.02 : 1e-4;
        // Chebyshev, two sweeps; four on the displacements (bench/bench_solvers.py: a third
        // fewer Krylov iterations at the same time).
        data.smoother_sweeps = f == 0 ? 4 : 2;
        if (f == 0)
          {
            data.higher_order_elements = layout.higher_order_u;
            // The translations as deal.II gives them (one constant mode per component); the
            // rotations are added to ML's list below.
            data.constant_modes.assign(layout.dim, std::vector<bool>(b->local.size(), false));
            for (unsigned int k = 0; k < b->local.size(); ++k)
              data.constant_modes[k % layout.dim][k] = true; // node by node
          }
        if (f != 0)
          {
            b->amg.initialize(*b->matrix, data);
            continue;
          }
        // The rigid-body modes: dim translations, then the rotations (1 in 2D, 3 in 3D).
        Teuchos::ParameterList list;
        data.set_parameters(list, b->modes, *b->matrix);
        const unsigned int d = layout.dim, n_nodes = b->local.size() / d;
        const unsigned int n_modes = d == 3 ? 6 : 3;
        b->rigid_modes             = std::make_unique<Epetra_MultiVector>(*b->map, n_modes, true);
        Epetra_MultiVector &m      = *b->rigid_modes;
        for (unsigned int n = 0; n < n_nodes; ++n)
          {
            const double *x = &layout.u_node_points[d * n];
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
        // uncoupled, aggregation: aggregates may span the ranks. At 103k unknowns (3D
        // consolidation, one rank) the two took 0.77x the wall time and 0.66x the memory of
        // row-wise uncoupled aggregation at the same Krylov iterations (doc/performance.md).
        list.set("PDE equations", static_cast<int>(d));
        list.set("aggregation: type", "MIS");
        b->amg.initialize(*b->matrix, list);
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
        const int ierr = b->amg.trilinos_operator().ApplyInverse(*b->r, *b->z);
        AssertThrow(ierr == 0, ExcMessage("AMG V-cycle failed"));
        double *x = dst.trilinos_vector()[0];
        for (unsigned int k = 0; k < b->local.size(); ++k)
          x[b->local[k]] = (*b->z)[k];
      }
  }
} // namespace thrombosim
