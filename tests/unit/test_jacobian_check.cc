// The Jacobian check's parts (solvers/jacobian_check.h) on a function whose Jacobian is known:
// R(x) = (x0^2 + x1, sin x1), dR/dx = [[2 x0, 1], [0, cos x1]], in a 2-entry Trilinos vector.
#include <deal.II/base/index_set.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>

#include <thrombosim/solvers/jacobian_check.h>

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

using namespace thrombosim;
using jacobian_check::Vector;

namespace
{
  /** The right-hand side -R(x) of R above (the sign the assembly gives). */
  void
  minus_R(const Vector &x, Vector &r)
  {
    r[0] = -(x[0] * x[0] + x[1]);
    r[1] = -std::sin(x[1]);
    r.compress(dealii::VectorOperation::insert);
  }

  Vector
  state(const double x0, const double x1)
  {
    Vector x(dealii::complete_index_set(2), MPI_COMM_WORLD);
    x[0] = x0;
    x[1] = x1;
    x.compress(dealii::VectorOperation::insert);
    return x;
  }

  /** The 2 x 2 matrix [[a, b], [0, d]] as the assembly holds one, with its full pattern. */
  dealii::TrilinosWrappers::SparseMatrix
  matrix(const double a, const double b, const double d)
  {
    dealii::DynamicSparsityPattern dsp(2, 2);
    for (unsigned int i = 0; i < 2; ++i)
      for (unsigned int j = 0; j < 2; ++j)
        dsp.add(i, j);
    dealii::TrilinosWrappers::SparseMatrix K;
    K.reinit(dealii::complete_index_set(2), dealii::complete_index_set(2), dsp, MPI_COMM_WORLD);
    K.set(0, 0, a);
    K.set(0, 1, b);
    K.set(1, 1, d);
    K.compress(dealii::VectorOperation::insert);
    return K;
  }
} // namespace

// Requirement: the central differences of R are its Jacobian to 1e-8 (h = 1e-6 |x_j|: the
// truncation h^2 |R'''| / 6 is 1e-13, the round-off eps |R| / h about 3e-10); the dense copy
// of an assembled matrix holds its entries, zeros elsewhere.
TEST(JacobianCheck, FiniteDifferencesOfAKnownFunction)
{
  const double                     x0 = 0.7, x1 = 0.3;
  const dealii::FullMatrix<double> K_fd =
    jacobian_check::finite_differences(state(x0, x1), minus_R);
  EXPECT_NEAR(K_fd(0, 0), 2. * x0, 1e-8);
  EXPECT_NEAR(K_fd(0, 1), 1., 1e-8);
  EXPECT_NEAR(K_fd(1, 0), 0., 1e-8);
  EXPECT_NEAR(K_fd(1, 1), std::cos(x1), 1e-8);

  const dealii::FullMatrix<double> D = jacobian_check::dense(matrix(1.5, -2., 3.));
  EXPECT_EQ(D(0, 0), 1.5);
  EXPECT_EQ(D(0, 1), -2.);
  EXPECT_EQ(D(1, 0), 0.);
  EXPECT_EQ(D(1, 1), 3.);
}

// Requirement: the check of the exact Jacobian is at the differences' error (below 1e-8);
// with its coupling entry 1 % off, that block's error is 0.01 / 1.01 (its largest entry the
// wrong 1.01), and the report names the block.
TEST(JacobianCheck, ErrorOfRightAndWrongJacobians)
{
  const double                     x0 = 0.7, x1 = 0.3;
  const Vector                     x = state(x0, x1);
  const std::vector<std::string>   names{"a", "b"};
  const std::vector<unsigned char> field_of{0, 1};
  std::string                      report;
  const double                     right =
    jacobian_check::error(matrix(2. * x0, 1., std::cos(x1)), x, minus_R, field_of, names, &report);
  EXPECT_LT(right, 1e-8) << report;
  const double wrong = jacobian_check::error(
    matrix(2. * x0, 1.01, std::cos(x1)), x, minus_R, field_of, names, &report);
  EXPECT_NEAR(wrong, 0.01 / 1.01, 1e-8) << report;
  EXPECT_NE(report.find("a-b: max|K| 1.010e+00"), std::string::npos) << report;
}

// Requirement: the perturbation moves each entry by at most perturbation max(1e-3, |x_i|),
// a zero entry too (by at most 1e-3 of it), and is the same draw every time.
TEST(JacobianCheck, PerturbationIsBoundedAndRepeatable)
{
  Vector a = state(2., 0.), b = state(2., 0.);
  jacobian_check::perturb(a, 0.05);
  jacobian_check::perturb(b, 0.05);
  EXPECT_EQ(a[0], b[0]);
  EXPECT_EQ(a[1], b[1]);
  EXPECT_NE(a[0], 2.);
  EXPECT_NE(a[1], 0.);
  EXPECT_LE(std::abs(a[0] - 2.), 0.05 * 2.);
  EXPECT_LE(std::abs(a[1]), 0.05 * 1e-3);
}
