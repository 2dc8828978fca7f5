#pragma once

/**
 * @file
 * What the references share: the choice of series, piecewise-linear load histories. Part of
 * problems/analytic.h, which states the setting and the sign conventions.
 */

#include <utility>
#include <vector>

namespace thrombosim::problems
{
  /**
   * Which form of a series solution to sum. The Fourier (eigenfunction) series converges fast
   * for large times, the image (error-function) series fast for short times; @p automatic picks
   * the Fourier series for tau >= 0.1 and the image series below. Both are exact; tests compare
   * them where both converge.
   */
  enum class SeriesRepresentation
  {
    automatic,
    fourier,
    short_time
  };


  /**
   * A piecewise-linear function of time through points (t_i, f_i), t_i strictly increasing,
   * held constant before the first and after the last point. Used for prescribed top tractions
   * and top displacements.
   */
  class PiecewiseLinearHistory
  {
  public:
    /** Throws std::invalid_argument if @p points is empty or times do not increase strictly. */
    explicit PiecewiseLinearHistory(std::vector<std::pair<double, double>> points);

    /** The constant function f(t) = @p value. */
    static PiecewiseLinearHistory
    constant(const double value);

    double
    value(const double t) const;

    const std::vector<std::pair<double, double>> &
    points() const;

  private:
    std::vector<std::pair<double, double>> data;
  };


  /**
   * The top displacement of a ramp-and-hold test (Mow et al. 1980; FEBio verification problem
   * bp04): U(t) = -eps0 h t / t0 for 0 <= t <= t0, then U = -eps0 h. @p eps0 > 0 is the
   * compressive strain magnitude.
   */
  PiecewiseLinearHistory
  ramp_and_hold(const double eps0, const double height, const double ramp_time);
} // namespace thrombosim::problems
