/**
 * @file
 * Tests of the independent reference solutions of problems/analytic.h: the linear series
 * (Terzaghi, displacement control by Duhamel superposition), their derivation (against a
 * finite-difference solve of the original linear biphasic equations, written here), and the
 * finite-strain finite-volume reference (limits, convergence, conservation, consistency of its
 * two control modes). Standalone: standard library and GoogleTest only.
 */

#include <thrombosim/problems/analytic.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <vector>

using namespace thrombosim::problems;
using Control = FiniteStrainConfinedCompression::Control;

namespace
{
  /**
   * Second-order finite differences for the *original* linear biphasic equations, not the
   * derived heat equation, so that it checks the derivation of the closed forms:
   *
   *   sigma(t) = H_A e - p uniform,  e_t = k p_zz,  p(h) = 0,  p_z(0) = 0,
   *   load control: sigma = -T(t);  displacement control: int_0^h e dz = U(t).
   *
   * Nodes z_j = j h/N; unknowns p_0 .. p_{N-1} (p_N = 0) and sigma; e_j = (p_j + sigma)/H_A; a
   * ghost node p_{-1} = p_1 for the impermeable bottom; the integral by the trapezoidal rule.
   * Crank-Nicolson in time, with the first steps replaced by backward-Euler quarter steps
   * (Rannacher start) to damp the step-load transient.
   */
  struct LinearFiniteDifference
  {
    double       h, H_A, k;
    bool         displacement_control;
    unsigned int N;

    struct State
    {
      std::vector<double> p;
      double              sigma = 0.;
    };

    /** The top displacement of a state: trapezoidal int e dz. */
    double
    top_displacement(const State &s) const
    {
      const double dz  = h / N;
      double       sum = 0.5 * s.p[0];
      for (unsigned int j = 1; j < N; ++j)
        sum += s.p[j];
      return (dz * sum + s.sigma * h) / H_A;
    }

    /** u(z_i) = int_0^{z_i} e dz by the trapezoidal rule, i a node index. */
    double
    displacement_at_node(const State &s, const unsigned int i) const
    {
      const double dz = h / N;
      auto   e = [&](const unsigned int j) { return ((j < N ? s.p[j] : 0.) + s.sigma) / H_A; };
      double u = 0.;
      for (unsigned int j = 0; j < i; ++j)
        u += 0.5 * dz * (e(j) + e(j + 1));
      return u;
    }

    /** One theta-step from s (time t) to t + dt with the load value at t + dt. */
    void
    step(State &s, const double dt, const double theta, const double load_np1) const
    {
      const double        dz = h / N;
      const double        a  = H_A * k * dt / (dz * dz);
      std::vector<double> lower(N, 0.), diag(N), upper(N, 0.), rhs(N), ones(N, 1.);
      for (unsigned int j = 0; j < N; ++j)
        {
          // (p + sigma)^{n+1} - theta a L p^{n+1} = (p + sigma)^n + (1 - theta) a L p^n
          const double p_left  = (j == 0) ? s.p[1] : s.p[j - 1];
          const double p_right = (j + 1 < N) ? s.p[j + 1] : 0.;
          const double Lp      = p_left - 2. * s.p[j] + p_right;
          rhs[j]               = s.p[j] + s.sigma + (1. - theta) * a * Lp;
          diag[j]              = 1. + 2. * theta * a;
          if (j == 0)
            upper[j] = -2. * theta * a;
          else
            {
              lower[j] = -theta * a;
              if (j + 1 < N)
                upper[j] = -theta * a;
            }
        }
      auto thomas = [&](std::vector<double> d) {
        std::vector<double> c(N);
        c[0] = upper[0] / diag[0];
        d[0] /= diag[0];
        for (unsigned int j = 1; j < N; ++j)
          {
            const double m = diag[j] - lower[j] * c[j - 1];
            c[j]           = upper[j] / m;
            d[j]           = (d[j] - lower[j] * d[j - 1]) / m;
          }
        for (unsigned int j = N - 1; j-- > 0;)
          d[j] -= c[j] * d[j + 1];
        return d;
      };
      if (!displacement_control)
        {
          s.sigma = load_np1;
          for (unsigned int j = 0; j < N; ++j)
            rhs[j] -= s.sigma;
          s.p = thomas(rhs);
          return;
        }
      // A p + sigma 1 = rhs and w.p + (h/H_A) sigma = U: eliminate p = x1 - sigma x2.
      const std::vector<double> x1 = thomas(rhs);
      const std::vector<double> x2 = thomas(ones);
      State                     probe;
      probe.sigma       = 0.;
      probe.p           = x1;
      const double w_x1 = top_displacement(probe);
      probe.p           = x2;
      const double w_x2 = top_displacement(probe);
      s.sigma           = (load_np1 - w_x1) / (h / H_A - w_x2);
      s.p.resize(N);
      for (unsigned int j = 0; j < N; ++j)
        s.p[j] = x1[j] - s.sigma * x2[j];
    }

    /**
     * March to each of @p times (increasing) with steps of about @p dt, hitting each time and
     * each breakpoint of @p load exactly; returns the state at @p times. @p load is sigma(t)
     * (load control) or U(t). After t = 0 and after each breakpoint the first two steps are
     * made of backward-Euler quarter steps, which damp the stiff modes a kink excites and
     * Crank-Nicolson alone would carry along undamped.
     */
    std::vector<State>
    run(const PiecewiseLinearHistory &load,
        const std::vector<double>    &times,
        const double                  dt_target) const
    {
      State s;
      s.p.assign(N, 0.);
      if (!displacement_control)
        {
          // Undrained at 0+: e = 0, so p = -sigma.
          s.sigma = load.value(0.);
          std::fill(s.p.begin(), s.p.end(), -s.sigma);
        }
      std::vector<double> stops = times;
      for (const auto &point : load.points())
        if (point.first > 0. && point.first < times.back())
          stops.push_back(point.first);
      std::sort(stops.begin(), stops.end());

      std::vector<State> out;
      double             t                 = 0.;
      unsigned int       steps_since_start = 0;
      std::size_t        next_output       = 0;
      for (const double t_stop : stops)
        {
          while (t < t_stop - 1e-12 * t_stop)
            {
              const double dt = std::min(dt_target, t_stop - t);
              if (steps_since_start < 2)
                for (int q = 1; q <= 4; ++q)
                  step(s, 0.25 * dt, 1., load.value(t + 0.25 * q * dt));
              else
                step(s, dt, 0.5, load.value(t + dt));
              t += dt;
              ++steps_since_start;
            }
          t = t_stop;
          for (const auto &point : load.points())
            if (point.first == t_stop)
              steps_since_start = 0;
          while (next_output < times.size() && times[next_output] == t_stop)
            {
              out.push_back(s);
              ++next_output;
            }
        }
      return out;
    }
  };

  /** Stretch of the neo-Hookean column at total first Piola axial stress P (bisection). */
  double
  equilibrium_stretch(const FiniteStrainConfinedCompression &column, const double P)
  {
    double a = 1e-3, b = 10.;
    for (int i = 0; i < 200; ++i)
      {
        const double m                           = 0.5 * (a + b);
        (column.effective_stress(m) < P ? a : b) = m;
      }
    return 0.5 * (a + b);
  }

  double
  seconds_since(const std::chrono::steady_clock::time_point start)
  {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
} // namespace


// ---------------------------------------------------------------------------------------------
// Small pieces

TEST(PiecewiseLinearHistory, InterpolatesAndHolds)
{
  // Requirement: the history is linear between its points and constant outside them (exact
  // arithmetic on these values, so a round-off tolerance).
  const PiecewiseLinearHistory f({{1., 2.}, {3., 6.}, {4., 0.}});
  EXPECT_DOUBLE_EQ(f.value(0.), 2.);
  EXPECT_DOUBLE_EQ(f.value(2.), 4.);
  EXPECT_DOUBLE_EQ(f.value(3.5), 3.);
  EXPECT_DOUBLE_EQ(f.value(10.), 0.);
  EXPECT_THROW(PiecewiseLinearHistory({{1., 0.}, {1., 1.}}), std::invalid_argument);

  // Requirement: a graded time grid ends each segment exactly at its end time and refines its
  // start (exact for the end points, round-off for the interior ones).
  const std::vector<double> grid = make_time_grid({{1., 4}, {3., 2}}, 2.);
  ASSERT_EQ(grid.size(), 6u);
  EXPECT_DOUBLE_EQ(grid[0], 1. / 16.);
  EXPECT_EQ(grid[3], 1.);
  EXPECT_DOUBLE_EQ(grid[4], 1.5);
  EXPECT_EQ(grid[5], 3.);
}


TEST(Permeability, ReferentialZzComponentFromSpatialLaw)
{
  // Requirement: K_zz for F = diag(ls, ls, lz) equals J k_zz / lz^2 computed from the spatial
  // laws k = p0 I + p1 J^m b (m = -2 printed, -2/3 isochoric), and p0, p1 are interchangeable
  // in confined compression under the printed law only. Tolerance 1e-14 relative: a few
  // floating-point operations.
  const double p0 = 0.3, p1 = 0.91;
  for (const double ls : {0.8, 1., 1.25})
    for (const double lz : {0.7, 1., 1.3})
      {
        const double J = ls * ls * lz;
        for (const auto law : {PermeabilityLaw::as_printed, PermeabilityLaw::isochoric})
          {
            const double m    = (law == PermeabilityLaw::as_printed) ? -2. : -2. / 3.;
            const double k_zz = p0 + p1 * std::pow(J, m) * lz * lz; // b_zz = lz^2
            const double K_zz = J * k_zz / (lz * lz);
            EXPECT_NEAR(referential_permeability_zz({law, p0, p1}, ls, lz), K_zz, 1e-14 * K_zz);
            // Steady permeation: W_z = K_zz dp / H.
            EXPECT_NEAR(steady_permeation_flux({law, p0, p1}, ls, lz, 2e-3, 0.5),
                        K_zz * 2e-3 / 0.5,
                        1e-14 * K_zz);
          }
        EXPECT_NEAR(referential_permeability_zz({PermeabilityLaw::constant, p0, 0.}, ls, lz),
                    p0 * J / (lz * lz),
                    1e-15);
      }
  for (const double lz : {0.7, 1.3})
    {
      EXPECT_NEAR(referential_permeability_zz({PermeabilityLaw::as_printed, p0, p1}, 1., lz),
                  referential_permeability_zz({PermeabilityLaw::as_printed, p1, p0}, 1., lz),
                  1e-15);
      EXPECT_GT(std::abs(referential_permeability_zz({PermeabilityLaw::isochoric, p0, p1}, 1., lz) -
                         referential_permeability_zz({PermeabilityLaw::isochoric, p1, p0}, 1., lz)),
                1e-3);
    }
  EXPECT_THROW(referential_permeability_zz({PermeabilityLaw::constant, p0, p1}, 1., 1.),
               std::invalid_argument);
}


TEST(FiniteStrainConstitutive, StressAndPermeabilityAndTheirDerivatives)
{
  // Requirement: P_e = lam S_zz with S = mu (I - C^-1) + lambda ln J C^-1, P_e'(1) = H_A, the
  // 1D permeability equals the 3D law at ls = 1, and both hand derivatives match central
  // differences. Tolerances: 1e-14 for identities; 1e-8 relative for differences with step
  // 1e-5 (truncation ~1e-10, round-off ~1e-11).
  for (const auto law :
       {PermeabilityLaw::constant, PermeabilityLaw::as_printed, PermeabilityLaw::isochoric})
    {
      FiniteStrainConfinedCompression::Parameters prm;
      prm.mu           = 0.3;
      prm.lambda       = 0.7;
      prm.permeability = {law, 2e-3, law == PermeabilityLaw::constant ? 0. : 5e-3};
      const FiniteStrainConfinedCompression column(prm);
      EXPECT_NEAR(column.effective_stress_derivative(1.), prm.lambda + 2. * prm.mu, 1e-14);
      for (const double lam : {0.6, 0.9, 1., 1.2})
        {
          const double S_zz =
            prm.mu * (1. - 1. / (lam * lam)) + prm.lambda * std::log(lam) / (lam * lam);
          EXPECT_NEAR(column.effective_stress(lam), lam * S_zz, 1e-14);
          const double d = 1e-5;
          const double fd =
            (column.effective_stress(lam + d) - column.effective_stress(lam - d)) / (2. * d);
          EXPECT_NEAR(column.effective_stress_derivative(lam), fd, 1e-8 * std::abs(fd));
          const auto [K, dK] = column.permeability_zz(lam);
          EXPECT_NEAR(K, referential_permeability_zz(prm.permeability, 1., lam), 1e-16);
          const double fdK =
            (column.permeability_zz(lam + d).first - column.permeability_zz(lam - d).first) /
            (2. * d);
          EXPECT_NEAR(dK, fdK, 1e-8 * std::max(std::abs(fdK), 1e-6));
        }
    }
}


// ---------------------------------------------------------------------------------------------
// Linear series

TEST(TerzaghiSeries, ShortTimeAndFourierFormsAgreeAndLimitsHold)
{
  // Requirement: the Fourier and image sums, two independent exact forms, agree to 1e-13 of the
  // load scale over 0.01 <= tau <= 2 (each is truncated below 1e-17, the rest is round-off),
  // so each has converged to better than the required 1e-12.
  const double                h = 2., H_A = 0.8, k = 3e-3, T = 0.05;
  const TerzaghiConsolidation terzaghi(h, H_A, k, T);
  const double                c              = terzaghi.consolidation_coefficient();
  double                      max_difference = 0.;
  for (const double tau : {0.01, 0.03, 0.1, 0.3, 1., 2.})
    {
      const double t = tau * h * h / c;
      for (double xi = 0.; xi <= 1. + 1e-12; xi += 0.05)
        {
          const double z = xi * h;
          max_difference =
            std::max({max_difference,
                      std::abs(terzaghi.pressure(z, t, SeriesRepresentation::fourier) -
                               terzaghi.pressure(z, t, SeriesRepresentation::short_time)) /
                        T,
                      std::abs(terzaghi.displacement(z, t, SeriesRepresentation::fourier) -
                               terzaghi.displacement(z, t, SeriesRepresentation::short_time)) /
                        terzaghi.final_settlement()});
        }
    }
  std::printf("[ info ] Terzaghi: max |Fourier - images| = %.2e (of T and T h/H_A)\n",
              max_difference);
  EXPECT_LT(max_difference, 1e-13);

  // Requirement: at 0+ the fluid carries the load (p = T except at the drained top, u = 0);
  // s -> T h / H_A; early settlement 2 sqrt(tau/pi) (exact to round-off for tau <= 1e-3, where
  // the neglected images are exp(-1/tau) small).
  EXPECT_EQ(terzaghi.pressure(0.3 * h, 0.), T);
  EXPECT_EQ(terzaghi.pressure(h, 0.), 0.);
  EXPECT_EQ(terzaghi.pressure(h, 10.), 0.);
  EXPECT_EQ(terzaghi.settlement(0.), 0.);
  EXPECT_NEAR(terzaghi.final_settlement(), T * h / H_A, 1e-16);
  EXPECT_NEAR(terzaghi.degree_of_consolidation(20. * h * h / c), 1., 1e-15);
  const double tau_small = 1e-4;
  EXPECT_NEAR(terzaghi.degree_of_consolidation(tau_small * h * h / c),
              2. * std::sqrt(tau_small / 3.14159265358979323846),
              1e-14);
  // The pressure must be monotone in z and in t (diffusion from the drained top).
  EXPECT_GT(terzaghi.pressure(0., 0.5 * h * h / c), terzaghi.pressure(0.5 * h, 0.5 * h * h / c));
  EXPECT_GT(terzaghi.pressure(0., 0.2 * h * h / c), terzaghi.pressure(0., 0.5 * h * h / c));
}


TEST(DisplacementControlSeries, ShortTimeAndFourierFormsAgreeAndBoundaryValuesHold)
{
  // Requirement: the Fourier and image sums of the ramp-and-hold solution agree to 1e-12 of the
  // response scale H_A eps0 (u to 1e-12 eps0 h) at times around the ramp start, the kink at t0
  // and the hold, where each form converges to well below 1e-12 (the agreement is limited by
  // round-off in the Duhamel difference of two growing ramps).
  const double                    h = 1.5, H_A = 0.6, k = 2e-3, eps0 = 0.02, t0 = 300.;
  const LinearDisplacementControl column(h, H_A, k, ramp_and_hold(eps0, h, t0));
  const double                    c              = column.consolidation_coefficient();
  const double                    scale          = H_A * eps0;
  double                          max_difference = 0.;
  for (const double tau : {0.002, 0.02, 0.1, 0.2, 0.2001, 0.21, 0.3, 0.6, 1.5})
    {
      const double t = tau * h * h / c;
      max_difference =
        std::max(max_difference,
                 std::abs(column.reaction_stress(t, SeriesRepresentation::fourier) -
                          column.reaction_stress(t, SeriesRepresentation::short_time)) /
                   scale);
      for (double xi = 0.; xi <= 1. + 1e-12; xi += 0.1)
        {
          const double z = xi * h;
          max_difference =
            std::max({max_difference,
                      std::abs(column.pressure(z, t, SeriesRepresentation::fourier) -
                               column.pressure(z, t, SeriesRepresentation::short_time)) /
                        scale,
                      std::abs(column.displacement(z, t, SeriesRepresentation::fourier) -
                               column.displacement(z, t, SeriesRepresentation::short_time)) /
                        (eps0 * h)});
        }
      // Boundary values, in both forms: u(0) = 0, u(h) = U(t), p(h) = 0.
      for (const auto s : {SeriesRepresentation::fourier, SeriesRepresentation::short_time})
        {
          EXPECT_NEAR(column.displacement(0., t, s), 0., 1e-15);
          EXPECT_NEAR(column.displacement(h, t, s), column.top_displacement(t), 1e-13 * eps0 * h);
          EXPECT_NEAR(column.pressure(h, t, s), 0., 1e-15);
        }
    }
  std::printf("[ info ] ramp-and-hold: max |Fourier - images| = %.2e (of H_A eps0, eps0 h)\n",
              max_difference);
  EXPECT_LT(max_difference, 1e-12);
  EXPECT_EQ(column.reaction_stress(0.), 0.);
}


TEST(DisplacementControlSeries, RampAndHoldLimits)
{
  // Requirement: the reaction stress relaxes to the equilibrium -H_A eps0 (to 1e-12 relative
  // after tau - tau0 = 5, where the slowest mode has decayed by exp(-5 pi^2) ~ 1e-21), and at t0
  // its magnitude exceeds the equilibrium one, by the closed-form overshoot
  // (h^2/(c t0)) (1/3 - (2/pi^2) S(tau0)) (1e-12 relative, a direct sum of S).
  const double                    h = 1., H_A = 1., k = 1e-3, eps0 = 0.1, t0 = 100.;
  const LinearDisplacementControl column(h, H_A, k, ramp_and_hold(eps0, h, t0));
  const double                    c = column.consolidation_coefficient();
  EXPECT_NEAR(column.equilibrium_stress(), -H_A * eps0, 1e-16);
  EXPECT_NEAR(column.reaction_stress(t0 + 5. * h * h / c) / (-H_A * eps0), 1., 1e-12);
  const double peak = column.reaction_stress(t0);
  EXPECT_GT(std::abs(peak), H_A * eps0);
  const double pi = 3.14159265358979323846, tau0 = c * t0 / (h * h);
  double       S = 0.;
  for (int n = 1; n < 200; ++n)
    S += std::exp(-n * n * pi * pi * tau0) / (n * n);
  const double expected = -H_A * eps0 * (1. + h * h / (c * t0) * (1. / 3. - 2. / (pi * pi) * S));
  EXPECT_NEAR(peak / expected, 1., 1e-12);
  std::printf("[ info ] Mow ramp (tau0 = %.2f): peak stress %.6f = %.4f x equilibrium\n",
              tau0,
              peak,
              peak / column.equilibrium_stress());
  // The peak is at t0: the stress falls in magnitude as soon as the ramp stops.
  EXPECT_LT(std::abs(column.reaction_stress(1.001 * t0)), std::abs(peak));
  EXPECT_LT(std::abs(column.reaction_stress(0.999 * t0)), std::abs(peak));
}


TEST(LinearSeries, MatchFiniteDifferenceSolutionOfTheBiphasicEquations)
{
  // Requirement: the derivation of both closed forms (the reduction to a heat equation, the
  // boundary conditions, Duhamel superposition, signs) is right: a second-order
  // finite-difference solve of the untransformed equations converges to them, its error
  // falling by > 3x (4x expected) when dz and dt are halved, to < 3e-5 of the response scale
  // at N = 800 nodes, dt = 0.1 s (measured ~1e-5, largest just after the step load and the kink
  // at t0, where the time error is largest).
  const double h = 1., H_A = 1., k = 1e-3, eps0 = 0.1, t0 = 100., T = 0.1;

  const LinearDisplacementControl column(h, H_A, k, ramp_and_hold(eps0, h, t0));
  const TerzaghiConsolidation     terzaghi(h, H_A, k, T);
  const std::vector<double>       times = {10., 20., 60., 100., 110., 150., 300., 1000.};
  for (const bool displacement_control : {true, false})
    {
      std::vector<double> errors;
      for (const unsigned int N : {400u, 800u})
        {
          const LinearFiniteDifference fd{h, H_A, k, displacement_control, N};
          const auto states = fd.run(displacement_control ? ramp_and_hold(eps0, h, t0) :
                                                            PiecewiseLinearHistory::constant(-T),
                                     times,
                                     80. / N);
          double error = 0.;
          for (std::size_t i = 0; i < times.size(); ++i)
            {
              const double t   = times[i];
              const auto  &s   = states[i];
              const double mid = fd.displacement_at_node(s, N / 2);
              if (displacement_control)
                error = std::max({error,
                                  std::abs(s.sigma - column.reaction_stress(t)) / (H_A * eps0),
                                  std::abs(s.p[0] - column.pressure(0., t)) / (H_A * eps0),
                                  std::abs(s.p[N / 2] - column.pressure(0.5 * h, t)) / (H_A * eps0),
                                  std::abs(mid - column.displacement(0.5 * h, t)) / (eps0 * h)});
              else
                error = std::max(
                  {error,
                   std::abs(s.p[0] - terzaghi.pressure(0., t)) / T,
                   std::abs(s.p[N / 2] - terzaghi.pressure(0.5 * h, t)) / T,
                   std::abs(mid - terzaghi.displacement(0.5 * h, t)) / terzaghi.final_settlement(),
                   std::abs(-fd.top_displacement(s) - terzaghi.settlement(t)) /
                     terzaghi.final_settlement()});
            }
          errors.push_back(error);
        }
      std::printf("[ info ] %s closed form vs finite differences: %.2e (N = 400), %.2e (N = 800)\n",
                  displacement_control ? "ramp-and-hold" : "Terzaghi",
                  errors[0],
                  errors[1]);
      EXPECT_LT(errors[1], 3e-5);
      EXPECT_GT(errors[0] / errors[1], 3.);
    }
}


// ---------------------------------------------------------------------------------------------
// Finite-strain reference

namespace
{
  /**
   * Outputs of the finite-strain reference with the first-order time error removed by
   * Richardson extrapolation, 2 f(2n) - f(n), from runs on a graded grid and on the same grid
   * with every segment's step count doubled (grading 2).
   */
  struct Extrapolated
  {
    std::vector<double> U, P, p_bottom, p_middle; // p at Z = 0 and Z = h/2
  };

  Extrapolated
  run_extrapolated_in_time(const FiniteStrainConfinedCompression       &column,
                           const Control                                control,
                           const PiecewiseLinearHistory                &history,
                           std::vector<std::pair<double, unsigned int>> segments,
                           const std::vector<double>                   &times,
                           const double                                 height)
  {
    const auto coarse =
      column.run(control, history, make_time_grid(segments, 2.), times, {0., 0.5 * height});
    for (auto &segment : segments)
      segment.second *= 2;
    const auto fine =
      column.run(control, history, make_time_grid(segments, 2.), times, {0., 0.5 * height});
    Extrapolated e;
    for (std::size_t i = 0; i < times.size(); ++i)
      {
        e.U.push_back(2. * fine.top_displacement[i] - coarse.top_displacement[i]);
        e.P.push_back(2. * fine.total_stress[i] - coarse.total_stress[i]);
        e.p_bottom.push_back(2. * fine.pressure[i][0] - coarse.pressure[i][0]);
        e.p_middle.push_back(2. * fine.pressure[i][1] - coarse.pressure[i][1]);
      }
    return e;
  }

  /** Output times tau = 0.01 ... 2 of a Terzaghi comparison, c the consolidation coefficient. */
  std::vector<double>
  terzaghi_times(const double c, const double h)
  {
    std::vector<double> times;
    for (const double tau : {0.01, 0.02, 0.05, 0.1, 0.2, 0.5, 1., 2.})
      times.push_back(tau * h * h / c);
    return times;
  }

  /** Every 10 s from 10 s to 1000 s: the ramp (to t0 = 100 s) and the hold. */
  std::vector<double>
  ramp_times()
  {
    std::vector<double> times;
    for (int i = 1; i <= 100; ++i)
      times.push_back(10. * i);
    return times;
  }

  /** Max over the outputs of the departures of settlement (of T h/H_A) and p (of T). */
  std::pair<double, double>
  terzaghi_departure(const TerzaghiConsolidation &terzaghi,
                     const std::vector<double>   &times,
                     const std::vector<double>   &U,
                     const std::vector<double>   &p_bottom,
                     const std::vector<double>   &p_middle,
                     const double                 h,
                     const double                 T)
  {
    double settlement = 0., pressure = 0.;
    for (std::size_t i = 0; i < times.size(); ++i)
      {
        settlement =
          std::max(settlement,
                   std::abs(-U[i] - terzaghi.settlement(times[i])) / terzaghi.final_settlement());
        pressure = std::max({pressure,
                             std::abs(p_bottom[i] - terzaghi.pressure(0., times[i])) / T,
                             std::abs(p_middle[i] - terzaghi.pressure(0.5 * h, times[i])) / T});
      }
    return {settlement, pressure};
  }

  /** Max over the outputs of the relative stress departure and of the bottom-pressure
   * departure (of the peak stress). */
  std::pair<double, double>
  ramp_departure(const LinearDisplacementControl &linear,
                 const std::vector<double>       &times,
                 const std::vector<double>       &P,
                 const std::vector<double>       &p_bottom,
                 const double                     t0)
  {
    const double peak   = std::abs(linear.reaction_stress(t0));
    double       stress = 0., pressure = 0.;
    for (std::size_t i = 0; i < times.size(); ++i)
      {
        stress   = std::max(stress, std::abs(P[i] / linear.reaction_stress(times[i]) - 1.));
        pressure = std::max(pressure, std::abs(p_bottom[i] - linear.pressure(0., times[i])) / peak);
      }
    return {stress, pressure};
  }
} // namespace


TEST(FiniteStrainReference, TinyLoadMatchesTerzaghi)
{
  // Requirement: at 0.1 % strain the finite-strain solver (load control, step load) reproduces
  // Terzaghi's settlement and pore pressure within 0.1 % of their scales T h/H_A and T.
  // Tolerance: the finite-strain departure is first order in the strain, with coefficients
  // (2 mu + 3 lambda)/(2 H_A) = 1/2 for the stress and 1 for K = k/lam (material of the -10 %
  // case: E = 1, nu = 0), so about 5e-4 here; the discretisation, M = 400 and 2000/4000
  // graded steps extrapolated in time, adds < 1e-5 (test
  // DepartureFromLinearTheoryIsFirstOrderInStrain).
  FiniteStrainConfinedCompression::Parameters prm;
  prm.mu           = 0.5;
  prm.lambda       = 0.;
  prm.permeability = {PermeabilityLaw::as_printed, 4e-4, 6e-4}; // k_zz = p0 + p1 = 1e-3
  prm.n_cells      = 400;
  const double h = 1., H_A = 1., k = 1e-3, c = H_A * k, T = 1e-3 * H_A;

  const FiniteStrainConfinedCompression column(prm);
  const TerzaghiConsolidation           terzaghi(h, H_A, k, T);
  const std::vector<double>             times = terzaghi_times(c, h);
  const Extrapolated                    r     = run_extrapolated_in_time(column,
                                                  Control::traction,
                                                  PiecewiseLinearHistory::constant(-T),
                                                  {{2. * h * h / c, 2000}},
                                                  times,
                                                  h);
  const auto [settlement, pressure] =
    terzaghi_departure(terzaghi, times, r.U, r.p_bottom, r.p_middle, h, T);
  std::printf("[ info ] finite strain at 0.1 %% vs Terzaghi: settlement %.2e, pressure %.2e\n",
              settlement,
              pressure);
  EXPECT_LT(settlement, 1e-3);
  EXPECT_LT(pressure, 1e-3);
}


TEST(FiniteStrainReference, TinyRampMatchesMowClosedForm)
{
  // Requirement: at 0.1 % strain the finite-strain solver (displacement control, ramp and hold)
  // reproduces the linear reaction stress within 0.1 % at every output time (10 s to 1000 s)
  // and the bottom pressure within 0.1 % of the peak stress, and meets the prescribed
  // displacement (1e-14 mm). Tolerance: as for Terzaghi, a first-order finite-strain departure
  // of ~5e-4 plus a discretisation error < 5e-5 (test
  // DepartureFromLinearTheoryIsFirstOrderInStrain).
  FiniteStrainConfinedCompression::Parameters prm;
  prm.mu           = 0.5;
  prm.lambda       = 0.;
  prm.permeability = {PermeabilityLaw::constant, 1e-3, 0.};
  prm.n_cells      = 400;
  const double h = 1., H_A = 1., k = 1e-3, eps0 = 1e-3, t0 = 100.;

  const FiniteStrainConfinedCompression column(prm);
  const LinearDisplacementControl       linear(h, H_A, k, ramp_and_hold(eps0, h, t0));
  const std::vector<double>             times = ramp_times();
  const Extrapolated                    r     = run_extrapolated_in_time(column,
                                                  Control::displacement,
                                                  ramp_and_hold(eps0, h, t0),
                                                  {{t0, 500}, {1000., 1500}},
                                                  times,
                                                  h);
  for (std::size_t i = 0; i < times.size(); ++i)
    EXPECT_NEAR(r.U[i], linear.top_displacement(times[i]), 1e-14);
  const auto [stress, pressure] = ramp_departure(linear, times, r.P, r.p_bottom, t0);
  std::printf("[ info ] finite strain at 0.1 %% vs Mow ramp: stress %.2e (relative), "
              "pressure %.2e (of the peak)\n",
              stress,
              pressure);
  EXPECT_LT(stress, 1e-3);
  EXPECT_LT(pressure, 1e-3);
}


TEST(FiniteStrainReference, DepartureFromLinearTheoryIsFirstOrderInStrain)
{
  // Requirement: the finite-strain solver tends to the linear closed forms as the strain goes
  // to zero, for any material and permeability law: the amplitude extrapolation
  // 2 f(eps) - f(2 eps) (responses per unit strain) removes the O(eps) physical departure and
  // must match Terzaghi and the ramp within 1e-4, the size of the remaining discretisation
  // error (M = 400, time-extrapolated: measured ~5e-6 for Terzaghi, ~4e-5 for the ramp,
  // spatial, falling 4x per halving of dZ). Material with lambda = 2 mu and the isochoric law,
  // whose raw departure at eps = 1e-3 is ~1.2e-3, more than 0.1 %.
  FiniteStrainConfinedCompression::Parameters prm;
  prm.mu           = 0.25;
  prm.lambda       = 0.5;
  prm.permeability = {PermeabilityLaw::isochoric, 4e-4, 6e-4};
  prm.n_cells      = 400;
  const double h = 1., H_A = 1., k = 1e-3, c = H_A * k, eps = 1e-3, t0 = 100.;
  const FiniteStrainConfinedCompression column(prm);

  {
    const std::vector<double> times = terzaghi_times(c, h);
    const Extrapolated        a     = run_extrapolated_in_time(column,
                                                    Control::traction,
                                                    PiecewiseLinearHistory::constant(-eps * H_A),
                                                    {{2. / c, 2000}},
                                                    times,
                                                    h);
    const Extrapolated        b =
      run_extrapolated_in_time(column,
                               Control::traction,
                               PiecewiseLinearHistory::constant(-2. * eps * H_A),
                               {{2. / c, 2000}},
                               times,
                               h);
    std::vector<double> U, p_bottom, p_middle;
    for (std::size_t i = 0; i < times.size(); ++i)
      {
        U.push_back(2. * a.U[i] - 0.5 * b.U[i]);
        p_bottom.push_back(2. * a.p_bottom[i] - 0.5 * b.p_bottom[i]);
        p_middle.push_back(2. * a.p_middle[i] - 0.5 * b.p_middle[i]);
      }
    const TerzaghiConsolidation terzaghi(h, H_A, k, eps * H_A);
    const auto raw = terzaghi_departure(terzaghi, times, a.U, a.p_bottom, a.p_middle, h, eps * H_A);
    const auto extrapolated =
      terzaghi_departure(terzaghi, times, U, p_bottom, p_middle, h, eps * H_A);
    std::printf(
      "[ info ] Terzaghi, lambda = 2 mu, isochoric k: departure at 0.1 %% settlement %.2e, "
      "pressure %.2e; amplitude-extrapolated %.2e, %.2e\n",
      raw.first,
      raw.second,
      extrapolated.first,
      extrapolated.second);
    EXPECT_LT(extrapolated.first, 1e-4);
    EXPECT_LT(extrapolated.second, 1e-4);
  }
  {
    const std::vector<double> times = ramp_times();
    const Extrapolated        a     = run_extrapolated_in_time(column,
                                                    Control::displacement,
                                                    ramp_and_hold(eps, h, t0),
                                                    {{t0, 500}, {1000., 1500}},
                                                    times,
                                                    h);
    const Extrapolated        b     = run_extrapolated_in_time(column,
                                                    Control::displacement,
                                                    ramp_and_hold(2. * eps, h, t0),
                                                    {{t0, 500}, {1000., 1500}},
                                                    times,
                                                    h);
    std::vector<double>       P, p_bottom;
    for (std::size_t i = 0; i < times.size(); ++i)
      {
        P.push_back(2. * a.P[i] - 0.5 * b.P[i]);
        p_bottom.push_back(2. * a.p_bottom[i] - 0.5 * b.p_bottom[i]);
      }
    const LinearDisplacementControl linear(h, H_A, k, ramp_and_hold(eps, h, t0));
    const auto                      raw = ramp_departure(linear, times, a.P, a.p_bottom, t0);
    const auto                      extrapolated = ramp_departure(linear, times, P, p_bottom, t0);
    std::printf("[ info ] ramp, lambda = 2 mu, isochoric k: departure at 0.1 %% stress %.2e, "
                "pressure %.2e; amplitude-extrapolated %.2e, %.2e\n",
                raw.first,
                raw.second,
                extrapolated.first,
                extrapolated.second);
    EXPECT_LT(extrapolated.first, 1e-4);
    EXPECT_LT(extrapolated.second, 1e-4);
  }
}


TEST(FiniteStrainReference, SecondOrderInSpaceFirstOrderInTime)
{
  // Requirement: the finite-volume reference converges at second order in space: with the time
  // grid fixed, successive differences f(M) - f(2M) (a Richardson error estimate) fall by
  // 4 +- 10 % per doubling from M = 25 to 800, for the peak reaction stress at -10 % and the
  // bottom pressure; and at first order in time (factor 2 +- 15 % per halving of the steps at
  // M = 400, asymptotically). The bands allow the pre-asymptotic drift seen at coarse grids.
  FiniteStrainConfinedCompression::Parameters prm;
  prm.permeability                  = {PermeabilityLaw::constant, 1e-3, 0.};
  const PiecewiseLinearHistory ramp = ramp_and_hold(0.1, 1., 100.);
  const std::vector<double>    grid = make_time_grid({{100., 100}, {1000., 400}}, 2.);

  std::vector<double>             stress, pressure;
  const std::vector<unsigned int> cells = {25, 50, 100, 200, 400, 800};
  for (const unsigned int M : cells)
    {
      prm.n_cells  = M;
      const auto r = FiniteStrainConfinedCompression(prm).run(
        Control::displacement, ramp, grid, {100., 200.}, {0.});
      stress.push_back(r.total_stress[0]);
      pressure.push_back(r.pressure[1][0]);
    }
  for (std::size_t i = 0; i + 2 < cells.size(); ++i)
    {
      const double rate_stress =
        std::log2(std::abs(stress[i] - stress[i + 1]) / std::abs(stress[i + 1] - stress[i + 2]));
      const double rate_pressure = std::log2(std::abs(pressure[i] - pressure[i + 1]) /
                                             std::abs(pressure[i + 1] - pressure[i + 2]));
      std::printf("[ info ] M = %4u: |P(M) - P(2M)| = %.3e, rate %.3f; |p(M) - p(2M)| = %.3e, "
                  "rate %.3f\n",
                  cells[i],
                  std::abs(stress[i] - stress[i + 1]),
                  rate_stress,
                  std::abs(pressure[i] - pressure[i + 1]),
                  rate_pressure);
      EXPECT_NEAR(std::pow(2., rate_stress), 4., 0.4);
      EXPECT_NEAR(std::pow(2., rate_pressure), 4., 0.4);
    }

  prm.n_cells = 400;
  const FiniteStrainConfinedCompression column(prm);
  std::vector<double>                   stress_t;
  const std::vector<unsigned int>       steps = {500, 1000, 2000, 4000, 8000};
  for (const unsigned int n : steps)
    stress_t.push_back(column
                         .run(Control::displacement,
                              ramp,
                              make_time_grid({{100., n / 5}, {1000., 4 * n / 5}}, 2.),
                              {200.},
                              {})
                         .total_stress[0]);
  for (std::size_t i = 0; i + 2 < steps.size(); ++i)
    {
      const double ratio =
        std::abs(stress_t[i] - stress_t[i + 1]) / std::abs(stress_t[i + 1] - stress_t[i + 2]);
      std::printf("[ info ] %5u steps: |P(n) - P(2n)| at t = 2 t0 = %.3e, ratio %.3f\n",
                  steps[i],
                  std::abs(stress_t[i] - stress_t[i + 1]),
                  ratio);
      if (i + 3 == steps.size())
        {
          EXPECT_NEAR(ratio, 2., 0.3);
        }
    }
}


TEST(FiniteStrainReference, LoadAndDisplacementControlAgreeOnEachOthersHistories)
{
  // Requirement: the two control modes solve the same discrete equations: feeding one mode
  // the history the other produced, on the same step times, returns the other's input
  // (stress to 1e-10 MPa, displacement to 1e-12 mm: the Newton tolerance 1e-13 on the
  // stretches, amplified by the Jacobian's condition). Here at large strain (~ -18 %).
  FiniteStrainConfinedCompression::Parameters prm;
  prm.lambda       = 0.2;
  prm.permeability = {PermeabilityLaw::isochoric, 2e-4, 8e-4};
  prm.n_cells      = 200;
  const FiniteStrainConfinedCompression column(prm);
  const std::vector<double>             grid = make_time_grid({{100., 200}, {1000., 600}}, 1.5);

  const PiecewiseLinearHistory traction({{0., 0.}, {100., -0.2}, {400., -0.2}, {600., -0.1}});
  const auto                   load = column.run(Control::traction, traction, grid, {}, {});
  std::vector<std::pair<double, double>> U_points;
  for (std::size_t i = 0; i < load.step_times.size(); ++i)
    U_points.emplace_back(load.step_times[i], load.step_top_displacement[i]);
  const auto disp =
    column.run(Control::displacement, PiecewiseLinearHistory(U_points), grid, {}, {});
  double stress_difference = 0.;
  for (std::size_t i = 0; i < grid.size(); ++i)
    stress_difference = std::max(stress_difference,
                                 std::abs(disp.step_total_stress[i + 1] - traction.value(grid[i])));
  std::printf("[ info ] load -> displacement control: max |stress difference| = %.2e MPa; "
              "largest compression %.3f\n",
              stress_difference,
              *std::min_element(load.step_top_displacement.begin(),
                                load.step_top_displacement.end()));
  EXPECT_LT(stress_difference, 1e-10);

  const auto d2 = column.run(Control::displacement, ramp_and_hold(0.15, 1., 100.), grid, {}, {});
  std::vector<std::pair<double, double>> P_points;
  for (std::size_t i = 0; i < d2.step_times.size(); ++i)
    P_points.emplace_back(d2.step_times[i], d2.step_total_stress[i]);
  const auto l2 = column.run(Control::traction, PiecewiseLinearHistory(P_points), grid, {}, {});
  double     displacement_difference = 0.;
  for (std::size_t i = 0; i < d2.step_times.size(); ++i)
    displacement_difference =
      std::max(displacement_difference,
               std::abs(l2.step_top_displacement[i] - d2.step_top_displacement[i]));
  std::printf("[ info ] displacement -> load control: max |displacement difference| = %.2e mm\n",
              displacement_difference);
  EXPECT_LT(displacement_difference, 1e-12);
}


TEST(FiniteStrainReference, ConservesFluidVolumeAndReachesNeoHookeanEquilibrium)
{
  // Requirement: the column's volume change equals the fluid expelled through the top,
  // sum (lam - 1) dZ = -outflow, at every output (round-off and Newton tolerance: 1e-13 mm),
  // the prescribed displacement is met (1e-14 mm), and after a long hold (tau = 5 past the
  // ramp, transients ~exp(-5 pi^2/4 ...) < 1e-9) the column is uniform at lam = 1 + U/h with
  // the reaction P_e(lam) of the neo-Hookean law (1e-8 relative).
  FiniteStrainConfinedCompression::Parameters prm;
  prm.mu           = 0.4;
  prm.lambda       = 0.3;
  prm.permeability = {PermeabilityLaw::as_printed, 0., 1e-3};
  prm.n_cells      = 100;
  const FiniteStrainConfinedCompression column(prm);
  const double                          eps0 = 0.2, t0 = 100.;
  const double                          c     = (prm.lambda + 2. * prm.mu) * 1e-3;
  const double                          t_end = t0 + 5. / c;
  std::vector<double>                   times;
  for (int i = 0; i <= 50; ++i)
    times.push_back(i * t_end / 50.);
  const auto r = column.run(Control::displacement,
                            ramp_and_hold(eps0, 1., t0),
                            make_time_grid({{t0, 200}, {t_end, 2000}}, 2.),
                            times,
                            {0.});
  for (std::size_t i = 0; i < times.size(); ++i)
    {
      EXPECT_NEAR(r.top_displacement[i] + r.outflow[i], 0., 1e-13);
      EXPECT_NEAR(r.top_displacement[i], ramp_and_hold(eps0, 1., t0).value(times[i]), 1e-14);
    }
  for (const double lam : r.final_stretch)
    EXPECT_NEAR(lam, 1. - eps0, 1e-9);
  EXPECT_NEAR(r.total_stress.back() / column.effective_stress(1. - eps0), 1., 1e-8);
  EXPECT_NEAR(r.pressure.back()[0], 0., 1e-9);

  // The same in load control, whose slowest mode decays as exp(-(pi/2)^2 tau): after
  // tau = 12 (< 1e-12 left) the final stretch is P_e^-1(traction).
  const double P  = -0.1;
  const auto   rl = column.run(Control::traction,
                             PiecewiseLinearHistory::constant(P),
                             make_time_grid({{12. / c, 2000}}, 2.),
                             {12. / c},
                             {});
  EXPECT_NEAR(rl.top_displacement[0] + rl.outflow[0], 0., 1e-13);
  EXPECT_NEAR(rl.final_stretch.front(), equilibrium_stretch(column, P), 1e-9);
}


TEST(FiniteStrainReference, TenPercentRampDiffersFromLinearTheory)
{
  // Requirement: at 10 % compression (E = 1, nu = 0, k = 1e-3, h = 1, t0 = 100 s, hold to
  // 1000 s) the finite-strain reaction stress differs from the linear one by a few per cent
  // (asserted between 0.5 % and 20 % at the peak and at the end): a secretly linear solver
  // would fail. Numerical error (M = 400, 4000 steps) is ~1e-4, far inside the band.
  FiniteStrainConfinedCompression::Parameters prm;
  prm.mu           = 0.5; // E / (2 (1 + nu))
  prm.lambda       = 0.;  // E nu / ((1 + nu)(1 - 2 nu))
  prm.permeability = {PermeabilityLaw::constant, 1e-3, 0.};
  prm.n_cells      = 400;
  const double h = 1., H_A = 1., k = 1e-3, eps0 = 0.1, t0 = 100.;

  const LinearDisplacementControl       linear(h, H_A, k, ramp_and_hold(eps0, h, t0));
  const FiniteStrainConfinedCompression column(prm);
  std::vector<double>                   times;
  for (double t = 10.; t <= 1000.; t += 10.)
    times.push_back(t);
  const auto r            = column.run(Control::displacement,
                            ramp_and_hold(eps0, h, t0),
                            make_time_grid({{t0, 1000}, {1000., 3000}}, 2.),
                            times,
                            {});
  double     max_relative = 0.;
  for (std::size_t i = 0; i < times.size(); ++i)
    max_relative =
      std::max(max_relative, std::abs(r.total_stress[i] / linear.reaction_stress(times[i]) - 1.));
  const std::size_t i_peak = 9, i_end = times.size() - 1;
  const double      peak_relative = r.total_stress[i_peak] / linear.reaction_stress(t0) - 1.;
  const double      end_relative  = r.total_stress[i_end] / linear.reaction_stress(1000.) - 1.;
  std::printf("[ info ] -10 %% ramp: peak %.5f (linear %.5f, %+.2f %%), t = 1000 s %.5f "
              "(linear %.5f, %+.2f %%), max over time %.2f %%\n",
              r.total_stress[i_peak],
              linear.reaction_stress(t0),
              100. * peak_relative,
              r.total_stress[i_end],
              linear.reaction_stress(1000.),
              100. * end_relative,
              100. * max_relative);
  ASSERT_EQ(times[i_peak], t0);
  EXPECT_GT(std::abs(peak_relative), 5e-3);
  EXPECT_LT(std::abs(peak_relative), 0.2);
  EXPECT_GT(std::abs(end_relative), 5e-3);
  EXPECT_LT(std::abs(end_relative), 0.2);
}


TEST(FiniteStrainReference, RunsFast)
{
  // Requirement: M = 400 cells and 2000 steps take well under a second (asserted < 1 s, to
  // leave room for a loaded test machine; a few hundredths of a second are typical).
  FiniteStrainConfinedCompression::Parameters prm;
  prm.n_cells = 400;
  const FiniteStrainConfinedCompression column(prm);
  const auto                            start   = std::chrono::steady_clock::now();
  const auto                            r       = column.run(Control::displacement,
                            ramp_and_hold(0.1, 1., 100.),
                            make_time_grid({{100., 200}, {1000., 1800}}),
                            {1000.},
                            {0.});
  const double                          elapsed = seconds_since(start);
  std::printf("[ info ] M = 400, 2000 steps: %.3f s, %u Newton iterations (at most %u per step)\n",
              elapsed,
              r.n_newton_iterations,
              r.max_newton_iterations_per_step);
  EXPECT_LT(elapsed, 1.);
  EXPECT_LE(r.max_newton_iterations_per_step, 6u);
}

// ------------------------------------------------------------------------------------------
// The prestretched incompressible neo-Hookean tube (the venous wall's reference, issue 11)
// ------------------------------------------------------------------------------------------

namespace
{
  /** int_lo^hi f by composite 5-point Gauss-Legendre on n panels (error ~ (h/2)^10 f^(10)). */
  template <typename Function>
  double
  gauss_integral(const Function &f, const double lo, const double hi, const unsigned int n = 64)
  {
    static const double x[5] = {0.,
                                -0.5384693101056830910363,
                                0.5384693101056830910363,
                                -0.9061798459386639927976,
                                0.9061798459386639927976};
    static const double w[5] = {0.5688888888888888888889,
                                0.4786286704993664680413,
                                0.4786286704993664680413,
                                0.2369268850561890875143,
                                0.2369268850561890875143};
    const double        h    = (hi - lo) / n;
    double              s    = 0.;
    for (unsigned int k = 0; k < n; ++k)
      for (unsigned int q = 0; q < 5; ++q)
        s += 0.5 * h * w[q] * f(lo + h * (k + 0.5 + 0.5 * x[q]));
    return s;
  }

  PrestretchedNeoHookeanTube::Parameters
  tube_parameters(const double lambda_z)
  {
    PrestretchedNeoHookeanTube::Parameters p;
    p.lambda_z = lambda_z;
    return p;
  }
} // namespace

// Requirement: the closed-form pressure p_i(a) and reduced axial force equal their defining
// integrals G int (l_t^2 - l_r^2) dr / r and pi G int (2 l_z^2 - l_r^2 - l_t^2) r dr,
// evaluated here by composite Gauss quadrature (error < 1e-15 at 64 panels) from the
// kinematics r^2 = a^2 + (R0^2 - A0^2)/l_z; the pressure increases with a; a(p_i) inverts it.
// Tolerance 1e-12 relative (round-off of the closed form's logarithms).
TEST(PrestretchedTube, ClosedFormAgainstQuadrature)
{
  for (const double lz : {1., 1.7})
    {
      const auto                       prm = tube_parameters(lz);
      const PrestretchedNeoHookeanTube tube(prm);
      const double                     A0         = prm.A * std::sqrt(lz);
      double                           p_previous = -1.;
      for (const double a : {0.6, 0.65, 0.8, 1.2})
        {
          const double b  = std::sqrt(a * a + prm.B * prm.B - prm.A * prm.A);
          const auto   lt = [&](const double r) {
            return r / std::sqrt(A0 * A0 + lz * (r * r - a * a));
          };
          const auto   lr = [&](const double r) { return 1. / (lz * lt(r)); };
          const double p =
            prm.G * gauss_integral(
                      [&](const double r) { return (lt(r) * lt(r) - lr(r) * lr(r)) / r; }, a, b);
          const double F =
            3.14159265358979323846 * prm.G *
            gauss_integral(
              [&](const double r) { return (2. * lz * lz - lr(r) * lr(r) - lt(r) * lt(r)) * r; },
              a,
              b);
          EXPECT_NEAR(tube.pressure(a), p, 1e-12 * std::max(std::abs(p), 1e-3));
          EXPECT_GT(tube.pressure(a), p_previous);
          p_previous        = tube.pressure(a);
          const double ainv = tube.inner_radius(p);
          EXPECT_NEAR(ainv, a, 1e-13);
          EXPECT_NEAR(tube.reduced_axial_force(p), F, 1e-12 * std::abs(F) + 1e-15);
          // the stress boundary conditions and equilibrium, by differences of sigma_rr
          const auto s_in = tube.cauchy_stress(prm.A, p), s_out = tube.cauchy_stress(prm.B, p);
          EXPECT_NEAR(s_in.rr, -p, 1e-14);
          EXPECT_NEAR(s_out.rr, 0., 1e-14);
          const double R = 0.65, h = 1e-5;
          const double r = tube.deformed_radius(R, a);
          const double dr =
            tube.deformed_radius(R + h, a) - tube.deformed_radius(R - h, a); // dr for 2h
          const auto s = tube.cauchy_stress(R, p);
          EXPECT_NEAR((tube.cauchy_stress(R + h, p).rr - tube.cauchy_stress(R - h, p).rr) / dr,
                      (s.thth - s.rr) / r,
                      1e-8);
          // the total axial force by quadrature of sigma_zz over the deformed section
          const double N = 2. * 3.14159265358979323846 *
                           gauss_integral(
                             [&](const double Rq) {
                               // r dr = R dR (plane strain in the prestretched configuration)
                               return tube.cauchy_stress(Rq, p).zz * Rq;
                             },
                             prm.A,
                             prm.B,
                             8);
          EXPECT_NEAR(tube.axial_force(p), N, 1e-10 * std::abs(N) + 1e-15);
        }
    }
}

// Requirement: at p_i = 0 the tube is in its prestretched reference state (a = A, u = 0) and
// the force holding the ends is N = F_red = G (l_z^2 - 1/l_z) pi (B^2 - A^2) (uniform axial
// stress of the incompressible neo-Hookean in uniaxial stretch l_z). Round-off only.
TEST(PrestretchedTube, NoPressure)
{
  const auto                       prm = tube_parameters(1.7);
  const PrestretchedNeoHookeanTube tube(prm);
  EXPECT_NEAR(tube.inner_radius(0.), prm.A, 1e-15);
  EXPECT_NEAR(tube.radial_displacement(0.65, 0.), 0., 1e-15);
  const double N = 0.1 * (1.7 * 1.7 - 1. / 1.7) * 3.14159265358979323846 * (0.49 - 0.36);
  EXPECT_NEAR(tube.axial_force(0.), N, 1e-14);
  EXPECT_NEAR(tube.reduced_axial_force(0.), N, 1e-14);
  const auto s = tube.cauchy_stress(0.62, 0.);
  EXPECT_NEAR(s.rr, 0., 1e-15);
  EXPECT_NEAR(s.thth, 0., 1e-15);
  EXPECT_NEAR(s.zz, 0.1 * (1.7 * 1.7 - 1. / 1.7), 1e-14);
}

// Requirement: for a small pressure and no prestretch the tube is the incompressible
// plane-strain Lame solution u_r(R) = p A^2 B^2 / (2 G (B^2 - A^2) R). The nonlinearity is
// O(p/G) = 1e-5 relative; tolerance 1e-4.
TEST(PrestretchedTube, SmallPressureIsLame)
{
  const auto                       prm = tube_parameters(1.);
  const PrestretchedNeoHookeanTube tube(prm);
  const double                     p = 1e-6;
  for (const double R : {0.6, 0.65, 0.7})
    {
      const double lame = p * 0.36 * 0.49 / (2. * 0.1 * 0.13 * R);
      EXPECT_NEAR(tube.radial_displacement(R, p) / lame, 1., 1e-4) << R;
    }
}

// Requirement: the pressure relation is the stationarity of the potential energy: with
// E(a) = 2 pi int W R0 dR0 the strain energy per unit unloaded length (W = G/2 (I1 - 3),
// computed here by quadrature from the stretches), dE/da = p_i(a) d(pi a^2)/da l_z (the work
// of the pressure on the lumen per unit unloaded length). Central differences in a with
// h = 1e-5: truncation ~h^2 = 1e-10 relative; tolerance 1e-8.
TEST(PrestretchedTube, PressureIsEnergyGradient)
{
  for (const double lz : {1., 1.7})
    {
      const auto                       prm = tube_parameters(lz);
      const PrestretchedNeoHookeanTube tube(prm);
      const double                     A0 = prm.A * std::sqrt(lz), B0 = prm.B * std::sqrt(lz);
      const auto                       E = [&](const double a) {
        return 2. * 3.14159265358979323846 *
               gauss_integral(
                 [&](const double R0) {
                   const double r = std::sqrt(a * a + (R0 * R0 - A0 * A0) / lz);
                   const double lt = r / R0, lr = 1. / (lz * lt);
                   return 0.5 * prm.G * (lt * lt + lr * lr + lz * lz - 3.) * R0;
                 },
                 A0,
                 B0);
      };
      for (const double a : {0.62, 0.7, 0.9})
        {
          const double h    = 1e-5;
          const double dEda = (E(a + h) - E(a - h)) / (2. * h);
          const double work = tube.pressure(a) * 2. * 3.14159265358979323846 * a * lz;
          EXPECT_NEAR(dEda / work, 1., 1e-8) << lz << " " << a;
        }
    }
}
