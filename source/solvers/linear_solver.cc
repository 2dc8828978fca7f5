/**
 * @file
 * The linear solver of the Newton steps (solvers/linear_solver.h).
 */

#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/solver_gmres.h>
#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_solver.h>

#include <thrombosim/base/exceptions.h>
#include <thrombosim/solvers/linear_solver.h>

#include <Amesos.h>
#include <Amesos_BaseSolver.h>
#include <Epetra_CrsMatrix.h>
#include <Epetra_LinearProblem.h>
#include <algorithm>
#include <cstdlib>
#include <dlfcn.h>
#include <string>

namespace thrombosim
{
  using namespace dealii;

  LinearSolver::Settings::Method
  LinearSolver::resolve(const Settings     &settings,
                        const unsigned long n_rows,
                        const unsigned int  n_ranks,
                        const bool          has_layout)
  {
    using Method = Settings::Method;
    Method m     = settings.method;
    if (m == Method::automatic)
      m = has_layout && n_rows > settings.amg_threshold && settings.amg_unsuited.empty() ?
            Method::amg :
            Method::direct;
    if (m == Method::direct)
      m = n_ranks > 1 || n_rows > settings.direct_threshold ? Method::mumps : Method::klu;
    return m;
  }

  std::string
  LinearSolver::name(const Settings::Method resolved)
  {
    switch (resolved)
      {
        case Settings::Method::klu:
          return "KLU";
        case Settings::Method::mumps:
          return "MUMPS";
        case Settings::Method::amg:
          return "FGMRES + field-split AMG";
        case Settings::Method::iterative:
          return "GMRES + ILU";
        default:
          return "unresolved";
      }
  }

  namespace
  {
    /**
     * OpenBLAS (Debian's libopenblas0-pthread, which scripts/setup installs; the alternatives
     * system then puts it behind libblas.so.3 in place of the generic ATLAS) runs MUMPS's dense
     * fronts faster than ATLAS, but starts a thread per core. One BLAS thread: a second speeds
     * up the direct solves a little but slows the threaded assembly more (an idle OpenBLAS
     * thread spins for a while after each solve, on the core an assembly thread needs), and
     * several ranks would oversubscribe the cores (the timings: doc/performance.md, "What
     * changed", OpenBLAS). One thread also keeps the answers independent of the machine.
     * OPENBLAS_NUM_THREADS, if set, decides instead. Looked up at run time: with another BLAS
     * there is nothing to do.
     */
    void
    one_blas_thread()
    {
      static const bool done = []() {
        if (std::getenv("OPENBLAS_NUM_THREADS") == nullptr)
          if (void *f = dlsym(RTLD_DEFAULT, "openblas_set_num_threads"))
            reinterpret_cast<void (*)(int)>(f)(1);
        return true;
      }();
      (void)done;
    }
  } // namespace

  LinearSolver::LinearSolver(const Settings &settings)
    : s(settings)
  {}

  LinearSolver::~LinearSolver() = default;

  void
  LinearSolver::release()
  {
    direct_solver.reset();
    direct_problem.reset();
    direct_matrix     = nullptr;
    direct_factorised = false;
    block_preconditioner.reset();
    amg_matrix = nullptr;
  }

  void
  LinearSolver::set_layout(const FieldLayout &l)
  {
    layout = l;
    block_preconditioner.reset();
    amg_matrix = nullptr;
  }

  void
  LinearSolver::solve(const TrilinosWrappers::SparseMatrix &A_in,
                      TrilinosWrappers::MPI::Vector        &x,
                      TrilinosWrappers::MPI::Vector        &b,
                      const bool                            refactor)
  {
    x        = 0.;
    last_its = 0;
    one_blas_thread();
    const unsigned int n_ranks = Utilities::MPI::n_mpi_processes(A_in.get_mpi_communicator());
    Settings           direct_settings = s;
    direct_settings.method             = Settings::Method::direct;
    const Settings::Method direct      = resolve(direct_settings, A_in.m(), n_ranks, false);
    const Settings::Method method =
      amg_gave_up ? direct : resolve(s, A_in.m(), n_ranks, layout.n_fields > 0);
    if (method != Settings::Method::amg)
      solve_other(method, A_in, x, b, refactor);
    else if (s.method != Settings::Method::automatic)
      solve_amg(A_in, x, b);
    else
      try
        {
          solve_amg(A_in, x, b);
        }
      catch (const PhysicsError &e)
        {
          // auto: where amg does not converge (the field-split AMG is not robust for every
          // problem; doc/performance.md), the direct solver takes over for the rest of the run.
          amg_gave_up = true;
          note        = std::string(e.what()) + "; Linear solver/Type = auto: " + name(direct) +
                 " from here on";
          block_preconditioner.reset();
          amg_matrix = nullptr;
          solve_other(direct, A_in, x, b, true);
        }
  }



  void
  LinearSolver::solve_amg(const TrilinosWrappers::SparseMatrix &A_in,
                          TrilinosWrappers::MPI::Vector        &x,
                          TrilinosWrappers::MPI::Vector        &b)
  {
    AssertThrow(layout.n_fields > 0, ExcMessage("Linear solver amg: no field layout set"));
    const auto attempt = [&](const bool fresh) {
      if (fresh)
        {
          block_preconditioner = std::make_unique<BlockPreconditioner>();
          block_preconditioner->initialize(A_in, layout, s.p_multigrid);
          amg_matrix = &A_in;
          ++amg_builds;
        }
      x = 0.;
      SolverControl control(s.max_iterations, s.tolerance * std::max(b.l2_norm(), 1e-300));
      SolverFGMRES<TrilinosWrappers::MPI::Vector> fgmres(
        control, SolverFGMRES<TrilinosWrappers::MPI::Vector>::AdditionalData(100));
      fgmres.solve(A_in, x, b, *block_preconditioner);
      return control.last_step();
    };
    const auto failure = [&](const SolverControl::NoConvergence &e) {
      return PhysicsError("the linear solver (FGMRES with the field-split AMG) did not "
                          "converge in " +
                          std::to_string(s.max_iterations) + " iterations (residual " +
                          std::to_string(e.last_residual) + ")");
    };
    // The hierarchies of an earlier matrix (the same sparsity, other entries) still
    // precondition a nearby one: FGMRES solves to the tolerance either way, they set only
    // its speed.
    bool fresh = !s.amg_reuse || amg_rebuild || !block_preconditioner || amg_matrix != &A_in;
    try
      {
        last_its = attempt(fresh);
      }
    catch (const SolverControl::NoConvergence &e)
      {
        if (fresh)
          throw failure(e);
        // the kept hierarchies no longer serve: build them for this matrix and retry
        fresh = true;
        try
          {
            last_its = attempt(true);
          }
        catch (const SolverControl::NoConvergence &e2)
          {
            throw failure(e2);
          }
      }
    if (fresh)
      amg_fresh_its = last_its;
    amg_rebuild = last_its > (3 * amg_fresh_its) / 2 + 2;
    total_its += last_its;
  }



  void
  LinearSolver::solve_other(const Settings::Method                method,
                            const TrilinosWrappers::SparseMatrix &A_in,
                            TrilinosWrappers::MPI::Vector        &x,
                            TrilinosWrappers::MPI::Vector        &b,
                            const bool                            refactor)
  {
    if (method != Settings::Method::iterative)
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
            Amesos      factory;
            const char *name = method == Settings::Method::mumps ? "Amesos_Mumps" : "Amesos_Klu";
            direct_solver.reset(factory.Create(name, *direct_problem));
            AssertThrow(direct_solver != nullptr,
                        ExcMessage(std::string("Trilinos was not configured with ") + name));
            const int ierr = direct_solver->SymbolicFactorization();
            AssertThrow(ierr == 0, TrilinosWrappers::SolverDirect::ExcTrilinosError(ierr));
            direct_matrix     = &A;
            direct_factorised = false;
          }
        direct_problem->SetLHS(&x.trilinos_vector());
        direct_problem->SetRHS(&b.trilinos_vector());
        if (refactor || !direct_factorised)
          {
            // Marked first: a failed factorisation leaves none to reuse.
            direct_factorised = false;
            const int ierr    = direct_solver->NumericFactorization();
            AssertThrow(ierr == 0, TrilinosWrappers::SolverDirect::ExcTrilinosError(ierr));
            direct_factorised = true;
            ++numeric_factorisations;
          }
        const int ierr = direct_solver->Solve();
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
        last_its = control.last_step();
        total_its += last_its;
      }
    catch (const std::exception &)
      {
        throw PhysicsError("iterative linear solver did not converge in " +
                           std::to_string(s.max_iterations) + " iterations");
      }
  }
} // namespace thrombosim
