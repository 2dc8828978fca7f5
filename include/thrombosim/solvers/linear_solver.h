#pragma once

/**
 * @file
 * The linear solver of the Newton steps, chosen once from Linear solver/Type: KLU through
 * Amesos (direct, on any number of ranks; the symbolic factorisation is kept, since the
 * sparsity pattern is fixed), FGMRES with the field-split AMG preconditioner (amg,
 * solvers/block_preconditioner.h), or GMRES with ILU (iterative).
 */

#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_vector.h>

#include <thrombosim/solvers/block_preconditioner.h>

#include <limits>
#include <memory>
#include <string>
#include <utility>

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
       * for small systems on one rank (below direct_threshold unknowns), MUMPS otherwise;
       * amg: FGMRES with one AMG per field (needs set_layout()); iterative: GMRES + ILU;
       * automatic: direct below amg_threshold unknowns (or without a layout), amg above; if
       * amg does not converge, the direct solver for the rest of the run.
       */
      enum class Method
      {
        automatic,
        direct,
        mumps,
        klu,
        amg,
        iterative
      } method = Method::automatic;
      /**
       * Where direct turns from KLU to MUMPS: the crossover of bench/bench_solvers.py
       * (doc/performance.md, "What changed", MUMPS).
       */
      unsigned int direct_threshold = 2000;
      /**
       * Where automatic turns from MUMPS to amg: the caller sets it per geometry from Linear
       * solver/Amg above or Amg above axisymmetric, whose defaults the measurements of
       * doc/performance.md chose; unset, automatic never picks amg.
       */
      unsigned int amg_threshold = std::numeric_limits<unsigned int>::max();
      /**
       * amg: keep the AMG hierarchies from one solve to the next (Newton iterations, steps)
       * while they work: rebuilt when a solve needs more than 1.5 times (+ 2) the iterations
       * of the first solve after the last build, when one fails, or for a new matrix/layout.
       */
      bool amg_reuse = true;
      /**
       * amg, displacements of degree >= 2: the p-multigrid on the displacement block (Q2 ->
       * its vertices' Q1 -> AMG), else one AMG V-cycle on it (block_preconditioner.h).
       */
      bool p_multigrid = true;
      /**
       * Why automatic must not choose amg whatever the size (the problem is one the field-split
       * AMG is known not to converge on); empty: nothing against it.
       */
      std::string  amg_unsuited;
      double       tolerance      = 0.; // amg, iterative: relative to |rhs|
      unsigned int max_iterations = 0;  // amg, iterative
    };

    /**
     * The method that solves a system of @p n_rows unknowns on @p n_ranks ranks, with or
     * without a field layout: klu, mumps, amg or iterative (automatic and direct resolved).
     */
    static Settings::Method
    resolve(const Settings     &settings,
            const unsigned long n_rows,
            const unsigned int  n_ranks,
            const bool          has_layout);

    /** "KLU", "MUMPS", "FGMRES + field-split AMG" or "GMRES + ILU". */
    static std::string
    name(const Settings::Method resolved);

    explicit LinearSolver(const Settings &settings);
    ~LinearSolver();

    /**
     * x = A^-1 b (b is not changed). Throws PhysicsError if the iterative solver does not
     * converge. Without @p refactor a direct solver solves with the factorisation of an
     * earlier A (the same matrix object) if it has one, so x is the solution with that
     * earlier Jacobian (Newton's Jacobian reuse); amg keeps its hierarchies by Amg reuse
     * either way, and the ILU of iterative is built for every solve.
     */
    void
    solve(const dealii::TrilinosWrappers::SparseMatrix &A,
          dealii::TrilinosWrappers::MPI::Vector        &x,
          dealii::TrilinosWrappers::MPI::Vector        &b,
          const bool                                    refactor = true);

    /**
     * Frees the factorisation while its matrix still exists (Amesos' MUMPS reads the
     * matrix's communicator when it is destroyed): call before the matrix goes.
     */
    void
    release();

    /** The fields of the unknowns (the amg method's blocks); call after each distribution. */
    void
    set_layout(const FieldLayout &layout);

    /** Krylov iterations of the last solve (0 for a direct one), and of all solves so far. */
    unsigned int
    last_iterations() const
    {
      return last_its;
    }
    unsigned long
    total_iterations() const
    {
      return total_its;
    }

    /**
     * What the solver has to say once (empty if nothing): that automatic gave amg up for the
     * direct solver, and why. Cleared by the call.
     */
    std::string
    take_note()
    {
      return std::exchange(note, std::string());
    }

    /** amg: how many times the hierarchies were built. */
    unsigned long
    amg_setups() const
    {
      return amg_builds;
    }

    /** klu, mumps: how many numeric factorisations were computed. */
    unsigned long
    factorisations() const
    {
      return numeric_factorisations;
    }

  private:
    /** FGMRES with the field-split AMG; throws PhysicsError if it does not converge. */
    void
    solve_amg(const dealii::TrilinosWrappers::SparseMatrix &A,
              dealii::TrilinosWrappers::MPI::Vector        &x,
              dealii::TrilinosWrappers::MPI::Vector        &b);

    /** KLU, MUMPS (factorised anew if @p refactor or not yet) or GMRES + ILU. */
    void
    solve_other(Settings::Method                              method,
                const dealii::TrilinosWrappers::SparseMatrix &A,
                dealii::TrilinosWrappers::MPI::Vector        &x,
                dealii::TrilinosWrappers::MPI::Vector        &b,
                const bool                                    refactor);

    const Settings s;
    /** The direct solver, its linear problem and the matrix it was set up for. */
    std::unique_ptr<Epetra_LinearProblem> direct_problem;
    std::unique_ptr<Amesos_BaseSolver>    direct_solver;
    const Epetra_CrsMatrix               *direct_matrix = nullptr;
    /** The direct solver holds a numeric factorisation (of direct_matrix's values then). */
    bool                                 direct_factorised      = false;
    unsigned long                        numeric_factorisations = 0;
    FieldLayout                          layout;
    std::unique_ptr<BlockPreconditioner> block_preconditioner;
    /** The matrix the hierarchy was built for, the iterations of its first solve. */
    const dealii::TrilinosWrappers::SparseMatrix *amg_matrix    = nullptr;
    unsigned int                                  amg_fresh_its = 0;
    bool                                          amg_rebuild   = true;
    unsigned long                                 amg_builds    = 0;
    unsigned int                                  last_its      = 0;
    unsigned long                                 total_its     = 0;
    /** automatic: amg did not converge once, the direct solver solves from then on. */
    bool        amg_gave_up = false;
    std::string note;
  };
} // namespace thrombosim
