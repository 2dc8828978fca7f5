/**
 * @file
 * The linear solver of the Newton steps (solvers/linear_solver.h).
 */

#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_solver.h>

#include <thrombosim/base/exceptions.h>
#include <thrombosim/solvers/linear_solver.h>

#include <Amesos.h>
#include <Amesos_BaseSolver.h>
#include <Epetra_CrsMatrix.h>
#include <Epetra_LinearProblem.h>
#include <algorithm>
#include <string>

namespace thrombosim
{
  using namespace dealii;

  LinearSolver::LinearSolver(const Settings &settings)
    : s(settings)
  {}

  LinearSolver::~LinearSolver() = default;

  void
  LinearSolver::release()
  {
    direct_solver.reset();
    direct_problem.reset();
    direct_matrix = nullptr;
  }

  void
  LinearSolver::solve(const TrilinosWrappers::SparseMatrix &A_in,
                      TrilinosWrappers::MPI::Vector        &x,
                      TrilinosWrappers::MPI::Vector        &b)
  {
    x = 0.;
    if (s.method != Settings::Method::iterative)
      {
        // MUMPS or KLU through Amesos, as TrilinosWrappers::SolverDirect does, but keeping
        // the solver: the ordering (symbolic factorisation) depends on the sparsity pattern
        // alone, which is fixed, so only the numeric factorisation (with pivoting) is redone
        // per solve.
        const Epetra_CrsMatrix &A = A_in.trilinos_matrix();
        if (!direct_solver || direct_matrix != &A)
          {
            direct_solver.reset();
            direct_problem =
              std::make_unique<Epetra_LinearProblem>(const_cast<Epetra_CrsMatrix *>(&A),
                                                     &x.trilinos_vector(),
                                                     &b.trilinos_vector());
            Amesos     factory;
            const bool mumps = s.method == Settings::Method::mumps ||
                               (s.method == Settings::Method::direct &&
                                (A.Comm().NumProc() > 1 ||
                                 A.NumGlobalRows() > static_cast<int>(s.direct_threshold)));
            const char *name = mumps ? "Amesos_Mumps" : "Amesos_Klu";
            direct_solver.reset(factory.Create(name, *direct_problem));
            AssertThrow(direct_solver != nullptr,
                        ExcMessage(std::string("Trilinos was not configured with ") + name));
            const int ierr = direct_solver->SymbolicFactorization();
            AssertThrow(ierr == 0, TrilinosWrappers::SolverDirect::ExcTrilinosError(ierr));
            direct_matrix = &A;
          }
        direct_problem->SetLHS(&x.trilinos_vector());
        direct_problem->SetRHS(&b.trilinos_vector());
        int ierr = direct_solver->NumericFactorization();
        AssertThrow(ierr == 0, TrilinosWrappers::SolverDirect::ExcTrilinosError(ierr));
        ierr = direct_solver->Solve();
        AssertThrow(ierr == 0, TrilinosWrappers::SolverDirect::ExcTrilinosError(ierr));
        return;
      }
    SolverControl control(s.max_iterations, s.tolerance * std::max(b.l2_norm(), 1e-300));
    TrilinosWrappers::PreconditionILU                 ilu;
    TrilinosWrappers::PreconditionILU::AdditionalData data(2, 0., 1., 0);
    ilu.initialize(A_in, data);
    TrilinosWrappers::SolverGMRES gmres(control,
                                        TrilinosWrappers::SolverGMRES::AdditionalData(false, 200));
    try
      {
        gmres.solve(A_in, x, b, ilu);
      }
    catch (const std::exception &)
      {
        throw PhysicsError("iterative linear solver did not converge in " +
                           std::to_string(s.max_iterations) + " iterations");
      }
  }
} // namespace thrombosim
