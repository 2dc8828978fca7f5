// Tests of the last steps' solutions the error estimate extrapolates (solvers/trajectory.h).

#include <deal.II/base/index_set.h>

#include <thrombosim/solvers/trajectory.h>

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

using namespace thrombosim;

namespace
{
  using Vector = Trajectory::Vector;

  // Two fields of two entries each: field 0 = t^2 (1, 2), field 1 = t^3 (1, -1).
  Vector
  at(const double t)
  {
    Vector y(dealii::complete_index_set(4), MPI_COMM_WORLD);
    y[0] = t * t;
    y[1] = 2. * t * t;
    y[2] = t * t * t;
    y[3] = -t * t * t;
    y.compress(dealii::VectorOperation::insert);
    return y;
  }

  void
  field_norms(const Vector &v, std::vector<double> &n)
  {
    n = {std::hypot(v[0], v[1]), std::hypot(v[2], v[3])};
  }

  // The quadratic through the three newest (t = 3, 2, 1) extrapolated to t = 4.
  TimeIntegrator::Estimator
  quadratic_extrapolation(const double factor)
  {
    TimeIntegrator::Estimator est;
    est.points = 3;
    est.c      = {{3., -3., 1.}};
    est.factor = factor;
    return est;
  }
} // namespace

// Requirement: the trajectory keeps the newest three solutions, newest first; the error is
// the factor times the largest field's distance to the extrapolation over its scale: 0 for
// the quadratic field, 6 |(1, -1)| for the cubic one (t^3 against the quadratic through 1, 2,
// 3 at 4: 64 - 58), fields of scale 0 skipped, -1 without points.
TEST(Trajectory, ErrorAgainstTheExtrapolationOfTheNewestThree)
{
  Trajectory trajectory;
  for (const double t : {0., 1., 2., 3.})
    trajectory.push(at(t));
  EXPECT_EQ(trajectory.size(), 3u);
  const Vector y = at(4.);
  const double e = trajectory.error(y, quadratic_extrapolation(0.5), field_norms, {1., 2.});
  EXPECT_NEAR(e, 0.5 * 6. * std::sqrt(2.) / 2., 1e-12);
  // Only the quadratic field: exactly extrapolated.
  EXPECT_NEAR(trajectory.error(y, quadratic_extrapolation(0.5), field_norms, {1., 0.}), 0., 1e-12);
  EXPECT_EQ(trajectory.error(y, TimeIntegrator::Estimator(), field_norms, {1., 1.}), -1.);
  trajectory.clear();
  EXPECT_EQ(trajectory.size(), 0u);
}

// Requirement: a checkpoint's entries restore the same trajectory (the same error).
TEST(Trajectory, OwnedEntriesRestoreIt)
{
  Trajectory trajectory;
  for (const double t : {1., 2., 3.})
    trajectory.push(at(t));
  const dealii::IndexSet                 all     = dealii::complete_index_set(4);
  const std::vector<std::vector<double>> entries = trajectory.owned_entries(all);
  ASSERT_EQ(entries.size(), 3u);
  EXPECT_EQ(entries[0][2], 27.); // newest first
  EXPECT_EQ(entries[2][2], 1.);
  Trajectory again;
  again.restore(entries, all, MPI_COMM_WORLD);
  EXPECT_EQ(again.size(), 3u);
  const Vector y = at(4.);
  EXPECT_EQ(again.error(y, quadratic_extrapolation(1.), field_norms, {1., 1.}),
            trajectory.error(y, quadratic_extrapolation(1.), field_norms, {1., 1.}));
}
