#pragma once

/**
 * @file
 * The linear solver of the Newton steps, chosen once from Linear solver/Type: KLU through
 * Amesos (direct, on any number of ranks; the symbolic factorisation is kept, since the
 * sparsity pattern is fixed), or GMRES with ILU (iterative).
 */

#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_vector.h>

#include <memory>

class Epetra_LinearProblem;
class Amesos_BaseSolver;
class Epetra_CrsMatrix;

namespace thrombosim
{
  class LinearSolver
  {
  public:
    struct Settings
    {
      /**
       * mumps: MUMPS (multifrontal, distributed); klu: KLU (gathers on rank 0); direct: KLU
       * for small systems on one rank (below direct_threshold unknowns), MUMPS otherwise.
       */
      enum class Method
      {
        direct,
        mumps,
        klu,
        iterative
      } method = Method::direct;
      /** Where direct turns from KLU to MUMPS (bench/bench_solvers.py: between 500 and 2600). */
      unsigned int direct_threshold = 2000;
      double       tolerance        = 0.; // iterative: relative to |rhs|
      unsigned int max_iterations   = 0;  // iterative
    };

    explicit LinearSolver(const Settings &settings);
    ~LinearSolver();

    /** x = A^-1 b (b is not changed). Throws PhysicsError if the iterative solver does not
     * converge. */
    void
    solve(const dealii::TrilinosWrappers::SparseMatrix &A,
          dealii::TrilinosWrappers::MPI::Vector        &x,
          dealii::TrilinosWrappers::MPI::Vector        &b);

    /**
     * Frees the factorisation while its matrix still exists (Amesos' MUMPS reads the
     * matrix's communicator when it is destroyed): call before the matrix goes.
     */
    void
    release();

  private:
    const Settings s;
    /** The direct solver, its linear problem and the matrix it was set up for. */
    std::unique_ptr<Epetra_LinearProblem> direct_problem;
    std::unique_ptr<Amesos_BaseSolver>    direct_solver;
    const Epetra_CrsMatrix               *direct_matrix = nullptr;
  };
} // namespace thrombosim
