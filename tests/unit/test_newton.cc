// NewtonSolver on a small nonlinear algebraic system with a known root: the exact Jacobian
// and Jacobian reuse (solvers/jacobian_reuse.h) reach the same root, reuse with fewer
// factorisations, and a kept Jacobian that no longer contracts is refactorised.

#include <deal.II/base/index_set.h>
#include <deal.II/lac/full_matrix.h>

#include <thrombosim/base/exceptions.h>
#include <thrombosim/solvers/newton.h>

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <sstream>

using namespace thrombosim;

namespace
{
  /**
   * R(x) = g(x) - g(lambda x*) with g_i(x) = sum_j A_ij x_j + c_i x_i^3, A symmetric positive
   * definite and c >= 0: g is strictly monotone, so lambda x* is the only root. Fields: u =
   * (x0, x1), p = (x2). The "factorisation" is the inverse of the Jacobian, kept between
   * solves like the direct solver's; the test counts how often it is computed.
   */
  class CubicSystem final : public NonlinearSystem
  {
  public:
    static constexpr unsigned int n = 3;

    CubicSystem()
      : names{"u", "p"}
    {}

    double lambda = 1.;
    /** The root: lambda x*. */
    std::array<double, n>
    root() const
    {
      return {{lambda * x_star[0], lambda * x_star[1], lambda * x_star[2]}};
    }

    unsigned int factorisations = 0, matrices = 0;

    const std::vector<std::string> &
    field_names() const override
    {
      return names;
    }
    void
    set_constraints(const bool) override
    {}
    void
    assemble(const bool with_matrix, const Vector &x, Vector &rhs) override
    {
      const std::array<double, n> r = root();
      for (unsigned int i = 0; i < n; ++i)
        rhs[i] = -(g(i, [&](unsigned int j) { return x[j]; }) -
                   g(i, [&](unsigned int j) { return r[j]; }));
      rhs.compress(dealii::VectorOperation::insert);
      if (with_matrix)
        {
          ++matrices;
          for (unsigned int i = 0; i < n; ++i)
            for (unsigned int j = 0; j < n; ++j)
              J(i, j) = A[i][j] + (i == j ? 3. * c[i] * x[i] * x[i] : 0.);
        }
    }
    void
    solve(Vector &rhs, Vector &update, const bool refactor) override
    {
      if (refactor || !factorised)
        {
          J_inverse.invert(J);
          factorised = true;
          ++factorisations;
        }
      for (unsigned int i = 0; i < n; ++i)
        {
          double s = 0.;
          for (unsigned int j = 0; j < n; ++j)
            s += J_inverse(i, j) * rhs[j];
          update[i] = s;
        }
      update.compress(dealii::VectorOperation::insert);
    }
    void
    field_norms(const Vector &v, const bool, std::vector<double> &norms) const override
    {
      norms.assign(2, 0.);
      norms[0] = std::hypot(v[0], v[1]);
      norms[1] = std::abs(v[2]);
    }
    void
    state_changed(const Vector &) override
    {}

  private:
    template <typename X>
    double
    g(const unsigned int i, const X &x) const
    {
      double s = c[i] * std::pow(x(i), 3);
      for (unsigned int j = 0; j < n; ++j)
        s += A[i][j] * x(j);
      return s;
    }

    const std::vector<std::string> names;
    const double                   A[n][n]   = {{4., -1., 0.}, {-1., 4., -1.}, {0., -1., 3.}};
    const double                   c[n]      = {0.5, 0.5, 0.2};
    const double                   x_star[n] = {1., 2., 0.5};
    dealii::FullMatrix<double>     J{n, n}, J_inverse{n, n};
    bool                           factorised = false;
  };

  struct StepsRun
  {
    unsigned int iterations = 0, factorisations = 0, matrices = 0;
    /** The largest |x - lambda x*| / |lambda x*| over the steps. */
    double error = 0.;
  };

  /**
   * The load steps lambda = 0.1, 0.2, 0.3 and then 1.5: the last step's Jacobian is far from
   * the earlier ones' (the cubic terms add 3 c x^2 = 13.5 to the diagonal's 4), so a Jacobian
   * kept from lambda = 0.3 diverges there (its contraction is above 1) unless refactorised.
   */
  StepsRun
  solve_steps(const JacobianReuse::Scope scope)
  {
    NewtonSolver::Settings s;
    s.max_iterations                 = 30;
    s.residual_tolerance             = 1e-10;
    s.update_tolerance               = 1e-10;
    s.absolute_residual              = 1e-14;
    s.jacobian_reuse.scope           = scope;
    s.jacobian_reuse.max_contraction = 0.25;
    NewtonSolver     newton(s, 2);
    CubicSystem      system;
    dealii::IndexSet all(CubicSystem::n);
    all.add_range(0, CubicSystem::n);
    NonlinearSystem::Vector x(all, MPI_COMM_SELF);
    StepsRun                run;
    for (const double lambda : {0.1, 0.2, 0.3, 1.5})
      {
        system.lambda = lambda;
        NewtonHistory      history;
        std::ostringstream log;
        run.iterations += newton.solve(system, x, history, &log);
        const std::array<double, 3> r = system.root();
        double                      e = 0., norm = 0.;
        for (unsigned int i = 0; i < 3; ++i)
          {
            e += std::pow(x[i] - r[i], 2);
            norm += r[i] * r[i];
          }
        run.error = std::max(run.error, std::sqrt(e / norm));
      }
    run.factorisations = system.factorisations;
    run.matrices       = system.matrices;
    return run;
  }
} // namespace

// Requirement: with Jacobian reuse within a step and across steps Newton converges to the
// same root as with the exact Jacobian, to its tolerances, with fewer factorisations; the
// exact Jacobian factorises once per iteration.
TEST(NewtonJacobianReuse, SameRootWithFewerFactorisations)
{
  const StepsRun exact  = solve_steps(JacobianReuse::Scope::never);
  const StepsRun within = solve_steps(JacobianReuse::Scope::within_step);
  const StepsRun across = solve_steps(JacobianReuse::Scope::across_steps);
  std::cout << "iterations / factorisations / matrices: exact " << exact.iterations << " / "
            << exact.factorisations << " / " << exact.matrices << ", within step "
            << within.iterations << " / " << within.factorisations << " / " << within.matrices
            << ", across steps " << across.iterations << " / " << across.factorisations << " / "
            << across.matrices << std::endl;
  // Update tolerance 1e-10 of the root's norm; with the contraction theta <= 0.25 of a kept
  // Jacobian the error after the last update is at most theta / (1 - theta) = 1/3 of it, and
  // the residual tolerance bounds it alike (g' is well conditioned): 1e-9 leaves a margin.
  EXPECT_LT(exact.error, 1e-9);
  EXPECT_LT(within.error, 1e-9);
  EXPECT_LT(across.error, 1e-9);
  EXPECT_EQ(exact.factorisations, exact.iterations);
  EXPECT_LT(within.factorisations, exact.factorisations);
  EXPECT_LT(across.factorisations, within.factorisations);
  EXPECT_LT(across.matrices, exact.matrices);
}

// Requirement: a Jacobian kept across steps is refactorised where it stops contracting (the
// jump to lambda = 1.5, where the kept one's modified Newton would diverge: the eigenvalues
// of J(0.3 x*)^-1 J(1.5 x*) reach about 4), by the contraction test alone (no line search
// to cut the step, no inadmissible iterate to take back), and the step converges.
TEST(NewtonJacobianReuse, RefactorisesWhereTheKeptJacobianStopsContracting)
{
  NewtonSolver::Settings s;
  s.max_iterations                 = 30;
  s.residual_tolerance             = 1e-10;
  s.update_tolerance               = 1e-10;
  s.absolute_residual              = 1e-14;
  s.line_search                    = false;
  s.jacobian_reuse.scope           = JacobianReuse::Scope::across_steps;
  s.jacobian_reuse.max_contraction = 0.25;
  NewtonSolver     newton(s, 2);
  CubicSystem      system;
  dealii::IndexSet all(CubicSystem::n);
  all.add_range(0, CubicSystem::n);
  NonlinearSystem::Vector x(all, MPI_COMM_SELF);
  NewtonHistory           history;
  system.lambda = 0.3;
  newton.solve(system, x, history, nullptr);
  const unsigned int before = system.factorisations;
  system.lambda             = 1.5;
  std::ostringstream log;
  EXPECT_NO_THROW(newton.solve(system, x, history, &log)) << log.str();
  EXPECT_GT(system.factorisations, before);
  EXPECT_NE(log.str().find("Jacobian refactorised"), std::string::npos) << log.str();
  EXPECT_EQ(log.str().find("back to the last iterate"), std::string::npos) << log.str();
  const std::array<double, 3> r = system.root();
  for (unsigned int i = 0; i < 3; ++i)
    EXPECT_NEAR(x[i], r[i], 1e-9 * std::abs(r[1])) << i;
}
