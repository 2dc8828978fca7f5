/**
 * @file
 * The last steps' solutions for the error estimate (solvers/trajectory.h).
 */

#include <thrombosim/solvers/trajectory.h>

#include <algorithm>
#include <cstddef>
#include <utility>

namespace thrombosim
{
  Trajectory::Trajectory(const unsigned int capacity_in)
    : capacity(capacity_in)
  {}



  void
  Trajectory::push(const Vector &y)
  {
    solutions.insert(solutions.begin(), y);
    if (solutions.size() > capacity)
      solutions.pop_back();
  }



  void
  Trajectory::clear()
  {
    solutions.clear();
  }



  unsigned int
  Trajectory::size() const
  {
    return solutions.size();
  }



  double
  Trajectory::error(const Vector                    &y,
                    const TimeIntegrator::Estimator &est,
                    const FieldNorms                &norms,
                    const std::vector<double>       &scale) const
  {
    if (est.points == 0)
      return -1.;
    Vector difference(y);
    for (unsigned int i = 0; i < est.points; ++i)
      difference.add(-est.c[i], solutions.at(i));
    std::vector<double> n;
    norms(difference, n);
    double e = 0.;
    for (unsigned int f = 0; f < n.size(); ++f)
      if (scale[f] > 0.)
        e = std::max(e, est.factor * n[f] / scale[f]);
    return e;
  }



  std::vector<std::vector<double>>
  Trajectory::owned_entries(const dealii::IndexSet &owned) const
  {
    std::vector<std::vector<double>> entries;
    for (const Vector &y : solutions)
      {
        std::vector<double> values;
        values.reserve(owned.n_elements());
        for (const auto i : owned)
          values.push_back(y[i]);
        entries.push_back(std::move(values));
      }
    return entries;
  }



  void
  Trajectory::restore(const std::vector<std::vector<double>> &entries,
                      const dealii::IndexSet                 &owned,
                      const MPI_Comm                          mpi)
  {
    solutions.clear();
    for (const std::vector<double> &values : entries)
      {
        Vector      y(owned, mpi);
        std::size_t k = 0;
        for (const auto i : owned)
          y[i] = values.at(k++);
        y.compress(dealii::VectorOperation::insert);
        solutions.push_back(std::move(y));
      }
  }
} // namespace thrombosim
