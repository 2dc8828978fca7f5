#include <thrombosim/problems/analytic/finite_strain_1d.h>

#include "analytic_internal.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

namespace thrombosim::problems
{
  using analytic_internal::require_positive;

  // ------------------------------------------------------------------------------------------
  // Time grid

  std::vector<double>
  make_time_grid(const std::vector<std::pair<double, unsigned int>> &segments, const double grading)
  {
    require_positive(grading, "grading", "make_time_grid");
    std::vector<double> times;
    double              start = 0.;
    for (const auto &[end, n] : segments)
      {
        if (!(end > start) || n == 0)
          {
            std::ostringstream message;
            message << "thrombosim::problems::make_time_grid: segment (" << end << ", " << n
                    << ") must end after " << start << " and have at least one step.";
            throw std::invalid_argument(message.str());
          }
        for (unsigned int i = 1; i <= n; ++i)
          times.push_back(
            i == n ? end : start + (end - start) * std::pow(static_cast<double>(i) / n, grading));
        start = end;
      }
    return times;
  }


  // ------------------------------------------------------------------------------------------
  // FiniteStrainConfinedCompression

  namespace
  {
    /**
     * Thomas algorithm for A x = d with two right-hand sides at once (one elimination).
     * lower[k] multiplies x[k-1] in row k (lower[0] unused), upper[k] x[k+1] (upper[M-1]
     * unused). d1, d2 are overwritten by the solutions; work has size M. @p d2 may be null.
     */
    void
    solve_tridiagonal(const std::vector<double> &lower,
                      const std::vector<double> &diag,
                      const std::vector<double> &upper,
                      std::vector<double>       &d1,
                      std::vector<double>       *d2,
                      std::vector<double>       &work)
    {
      const std::size_t M = diag.size();
      double            m = diag[0];
      work[0]             = upper[0] / m;
      d1[0] /= m;
      if (d2)
        (*d2)[0] /= m;
      for (std::size_t k = 1; k < M; ++k)
        {
          m       = diag[k] - lower[k] * work[k - 1];
          work[k] = (k + 1 < M) ? upper[k] / m : 0.;
          d1[k]   = (d1[k] - lower[k] * d1[k - 1]) / m;
          if (d2)
            (*d2)[k] = ((*d2)[k] - lower[k] * (*d2)[k - 1]) / m;
        }
      for (std::size_t k = M - 1; k-- > 0;)
        {
          d1[k] -= work[k] * d1[k + 1];
          if (d2)
            (*d2)[k] -= work[k] * (*d2)[k + 1];
        }
    }
  } // namespace


  FiniteStrainConfinedCompression::FiniteStrainConfinedCompression(const Parameters &parameters)
    : prm(parameters)
  {
    require_positive(prm.height, "height", "FiniteStrainConfinedCompression");
    require_positive(prm.mu, "mu", "FiniteStrainConfinedCompression");
    if (!(prm.lambda >= 0.))
      throw std::invalid_argument(
        "thrombosim::problems::FiniteStrainConfinedCompression: lambda = " +
        std::to_string(prm.lambda) + " is not allowed; it must be >= 0.");
    if (prm.n_cells < 2)
      throw std::invalid_argument(
        "thrombosim::problems::FiniteStrainConfinedCompression: n_cells = " +
        std::to_string(prm.n_cells) + " is not allowed; at least 2 cells are needed.");
    // Checks the law and its coefficients once.
    const double K = referential_permeability_zz(prm.permeability, 1., 1.);
    require_positive(K, "reference permeability K_zz(1)", "FiniteStrainConfinedCompression");
  }


  double
  FiniteStrainConfinedCompression::effective_stress(const double lam) const
  {
    return (prm.mu * (lam * lam - 1.) + prm.lambda * std::log(lam)) / lam;
  }


  double
  FiniteStrainConfinedCompression::effective_stress_derivative(const double lam) const
  {
    return prm.mu * (1. + 1. / (lam * lam)) + prm.lambda * (1. - std::log(lam)) / (lam * lam);
  }


  std::pair<double, double>
  FiniteStrainConfinedCompression::permeability_zz(const double lam) const
  {
    const double p0 = prm.permeability.p0;
    const double p1 = prm.permeability.p1;
    switch (prm.permeability.law)
      {
        case PermeabilityLaw::constant:
          return {p0 / lam, -p0 / (lam * lam)};
        case PermeabilityLaw::as_printed:
          return {(p0 + p1) / lam, -(p0 + p1) / (lam * lam)};
        case PermeabilityLaw::isochoric:
          {
            const double cbrt_lam = std::cbrt(lam);
            return {p0 / lam + p1 * cbrt_lam, -p0 / (lam * lam) + p1 / (3. * cbrt_lam * cbrt_lam)};
          }
      }
    return {0., 0.};
  }


  namespace
  {
    /** The argument checks of FiniteStrainConfinedCompression::run(); @p where heads each
     * message. */
    void
    check_run_arguments(const std::string            &where,
                        const double                  height,
                        const bool                    displacement_control,
                        const PiecewiseLinearHistory &history,
                        const std::vector<double>    &step_times,
                        const std::vector<double>    &output_times,
                        const std::vector<double>    &output_Z)
    {
      if (step_times.empty())
        throw std::invalid_argument(where + "no time steps.");
      for (std::size_t i = 0; i < step_times.size(); ++i)
        if (!(step_times[i] > (i == 0 ? 0. : step_times[i - 1])))
          throw std::invalid_argument(where + "step time " + std::to_string(step_times[i]) +
                                      " does not exceed the previous one; step times must "
                                      "increase strictly from t = 0.");
      for (const double t : output_times)
        if (!(t >= 0. && t <= step_times.back()))
          throw std::invalid_argument(where + "output time " + std::to_string(t) +
                                      " is outside [0, " + std::to_string(step_times.back()) +
                                      "].");
      for (const double Z : output_Z)
        if (!(Z >= 0. && Z <= height))
          throw std::invalid_argument(where + "output point Z = " + std::to_string(Z) +
                                      " is outside [0, h].");
      if (displacement_control && std::abs(history.value(0.)) > 1e-14 * height)
        throw std::invalid_argument(where + "the top displacement at t = 0 is " +
                                    std::to_string(history.value(0.)) +
                                    "; it must be 0 (no fluid can have moved yet).");
    }


    /**
     * The state of one run() of FiniteStrainConfinedCompression: the cell stretches, their
     * stresses and permeabilities, the bordered tridiagonal system, the total stress P and the
     * per-step records (t = 0 first).
     */
    struct ColumnMarch
    {
      ColumnMarch(const FiniteStrainConfinedCompression             &model,
                  const FiniteStrainConfinedCompression::Parameters &prm,
                  const bool                                         displacement_control,
                  const double                                       P_initial,
                  const std::size_t                                  n_steps,
                  const std::vector<double>                         &output_Z)
        : model(model)
        , prm(prm)
        , displacement_control(displacement_control)
        , M(prm.n_cells)
        , h(prm.height)
        , dZ(h / M)
        , output_Z(output_Z)
        , lam(M, 1.)
        , lam_old(M)
        , lam_trial(M)
        , Pe(M)
        , dPe(M)
        , K(M)
        , dK(M)
        , lower(M)
        , diag(M)
        , upper(M)
        , R(M)
        , D(M)
        , x2(M)
        , work(M)
        , P(P_initial)
      {
        const std::size_t n_Z = output_Z.size();
        s_U.reserve(n_steps + 1);
        s_P.reserve(n_steps + 1);
        s_Q.reserve(n_steps + 1);
        s_p.reserve((n_steps + 1) * n_Z);
        for (unsigned int i = 0; i < M; ++i)
          Pe[i] = model.effective_stress(lam[i]);
      }

      /** p at @p Z from the current Pe and P: linear between centres, 0 at the top. */
      double
      pressure_at(const double Z) const
      {
        const double s = Z / dZ - 0.5;
        if (s <= 0.)
          return Pe[0] - P;
        if (s >= M - 1.)
          return (Pe[M - 1] - P) * (h - Z) / (0.5 * dZ);
        const unsigned int i = static_cast<unsigned int>(s);
        const double       w = s - i;
        return (1. - w) * (Pe[i] - P) + w * (Pe[i + 1] - P);
      }

      /** Appends U, P, the outflow and p at the output points to the records. */
      void
      record()
      {
        double U = 0.;
        for (unsigned int i = 0; i < M; ++i)
          U += (lam[i] - 1.) * dZ;
        s_U.push_back(U);
        s_P.push_back(P);
        s_Q.push_back(outflow);
        for (const double Z : output_Z)
          s_p.push_back(pressure_at(Z));
      }

      /**
       * Fills Pe, dPe, K, dK at the stretch lam_in and the residual R (scaled per unit dZ,
       * so that it reads as a stretch change) and, if asked, the Jacobian. Returns the
       * max-norm of the residual, the constraint g = (sum lam dZ - h - U)/h included.
       */
      double
      evaluate(const std::vector<double> &lam_in,
               const double               P_in,
               const double               dt,
               const double               U_target,
               const bool                 jacobian,
               double                    &g)
      {
        const double r = dt / dZ;
        for (unsigned int i = 0; i < M; ++i)
          {
            Pe[i]                 = model.effective_stress(lam_in[i]);
            dPe[i]                = model.effective_stress_derivative(lam_in[i]);
            std::tie(K[i], dK[i]) = model.permeability_zz(lam_in[i]);
            R[i]                  = lam_in[i] - lam_old[i];
          }
        if (jacobian)
          {
            std::fill(lower.begin(), lower.end(), 0.);
            std::fill(upper.begin(), upper.end(), 0.);
            std::fill(diag.begin(), diag.end(), 1.);
          }
        for (unsigned int i = 0; i + 1 < M; ++i)
          {
            // Interior face between cells i and i+1; P cancels from the pressure difference.
            const double K_f   = 0.5 * (K[i] + K[i + 1]);
            const double dPe_f = Pe[i + 1] - Pe[i];
            const double W     = -K_f * dPe_f / dZ;
            R[i] += r * W;
            R[i + 1] -= r * W;
            if (jacobian)
              {
                const double dW_left  = (-0.5 * dK[i] * dPe_f + K_f * dPe[i]) / dZ;
                const double dW_right = (-0.5 * dK[i + 1] * dPe_f - K_f * dPe[i + 1]) / dZ;
                diag[i] += r * dW_left;
                upper[i] += r * dW_right;
                lower[i + 1] -= r * dW_left;
                diag[i + 1] -= r * dW_right;
              }
          }
        {
          // Top face, p = 0 at half a cell from the last centre.
          const unsigned int i = M - 1;
          const double       p = Pe[i] - P_in;
          const double       W = 2. * K[i] * p / dZ;
          R[i] += r * W;
          if (jacobian)
            {
              diag[i] += r * 2. * (dK[i] * p + K[i] * dPe[i]) / dZ;
              border = -r * 2. * K[i] / dZ;
            }
        }
        double norm = 0.;
        for (unsigned int i = 0; i < M; ++i)
          norm = std::max(norm, std::abs(R[i]));
        g = 0.;
        if (displacement_control)
          {
            double sum = 0.;
            for (unsigned int i = 0; i < M; ++i)
              sum += lam_in[i] - 1.;
            g    = (sum * dZ - U_target) / h;
            norm = std::max(norm, std::abs(g));
          }
        return norm;
      }

      /**
       * The Newton direction D (and dP) of the current residual and Jacobian:
       * A dlam + b dP = -R, (1/M) sum dlam = -g.
       */
      double
      newton_direction(const double g)
      {
        for (unsigned int i = 0; i < M; ++i)
          D[i] = -R[i];
        double dP = 0.;
        if (displacement_control)
          {
            std::fill(x2.begin(), x2.end(), 0.);
            x2[M - 1] = border;
            solve_tridiagonal(lower, diag, upper, D, &x2, work);
            double sum_D = 0., sum_x2 = 0.;
            for (unsigned int i = 0; i < M; ++i)
              {
                sum_D += D[i];
                sum_x2 += x2[i];
              }
            dP = (sum_D / M + g) / (sum_x2 / M);
            for (unsigned int i = 0; i < M; ++i)
              D[i] -= dP * x2[i];
          }
        else
          solve_tridiagonal(lower, diag, upper, D, nullptr, work);
        return dP;
      }

      /**
       * One implicit Euler step of length @p dt to the time @p t (P already prescribed in
       * load control): Newton from the last state. Returns the iterations taken; throws
       * std::runtime_error, headed by @p where, if Newton does not converge.
       */
      unsigned int
      solve_step(const double t, const double dt, const double U_target, const std::string &where)
      {
        lam_old = lam;

        bool         converged = false;
        unsigned int it        = 0;
        double       g         = 0.;
        double       norm      = evaluate(lam, P, dt, U_target, true, g);
        while (it < prm.max_newton_iterations && !converged)
          {
            ++it;
            const double dP = newton_direction(g);

            // Damping only to keep every stretch positive: no stretch may lose more than
            // half its value in one iteration. (A residual-decrease line search would mix the
            // scales of the constraint and of the balance equations and stall the first
            // iteration of a displacement step, where only the constraint is violated.)
            double alpha = 1.;
            for (unsigned int i = 0; i < M; ++i)
              if (D[i] < 0.)
                alpha = std::min(alpha, 0.5 * lam[i] / -D[i]);
            for (unsigned int i = 0; i < M; ++i)
              lam_trial[i] = lam[i] + alpha * D[i];
            const double new_norm   = evaluate(lam_trial, P + alpha * dP, dt, U_target, true, g);
            double       max_update = 0.;
            for (unsigned int i = 0; i < M; ++i)
              max_update = std::max(max_update, std::abs(alpha * D[i]));
            lam.swap(lam_trial);
            P += alpha * dP;
            norm      = new_norm;
            converged = (max_update < prm.newton_tolerance || norm < 1e-15);
          }
        if (!converged || !std::isfinite(norm))
          {
            std::ostringstream message;
            message << where << "Newton did not converge at t = " << t << " (dt = " << dt
                    << ") within " << prm.max_newton_iterations << " iterations; residual max-norm "
                    << norm << ".";
            throw std::runtime_error(message.str());
          }
        return it;
      }

      /** Adds the converged step's implicit top flux (Pe, K of the converged state). */
      void
      add_outflow(const double dt)
      {
        outflow += dt * 2. * K[M - 1] * (Pe[M - 1] - P) / dZ;
      }

      const FiniteStrainConfinedCompression             &model;
      const FiniteStrainConfinedCompression::Parameters &prm;
      const bool                                         displacement_control;
      const unsigned int                                 M;
      const double                                       h;
      const double                                       dZ;
      const std::vector<double>                         &output_Z;

      std::vector<double> lam, lam_old, lam_trial;
      std::vector<double> Pe, dPe, K, dK;
      std::vector<double> lower, diag, upper, R, D, x2, work;
      double              border = 0.; // dR_{M-1}/dP

      // The total stress: prescribed in load control, the border unknown in displacement
      // control. Before any fluid moves, P = P(0) and p = -P(0).
      double P;
      double outflow = 0.;

      // Per step: U, P, outflow and p at the output points; t = 0 first.
      std::vector<double> s_U, s_P, s_Q, s_p;
    };


    /** The records of @p march at @p output_times, linear in time between steps. */
    void
    interpolate_outputs(const ColumnMarch                        &march,
                        const std::vector<double>                &output_times,
                        FiniteStrainConfinedCompression::Results &results)
    {
      const std::size_t n_Z = march.output_Z.size();
      for (const double t : output_times)
        {
          const auto upper_it =
            std::lower_bound(results.step_times.begin(), results.step_times.end(), t);
          std::size_t  j1 = std::min<std::size_t>(upper_it - results.step_times.begin(),
                                                 results.step_times.size() - 1);
          std::size_t  j0 = (j1 == 0) ? 0 : j1 - 1;
          const double t0 = results.step_times[j0];
          const double t1 = results.step_times[j1];
          const double w  = (j1 == j0) ? 1. : (t - t0) / (t1 - t0);
          auto         mix =
            [&](const std::vector<double> &v, const std::size_t stride, const std::size_t offset) {
              return (1. - w) * v[j0 * stride + offset] + w * v[j1 * stride + offset];
            };
          results.times.push_back(t);
          results.top_displacement.push_back(mix(march.s_U, 1, 0));
          results.total_stress.push_back(mix(march.s_P, 1, 0));
          results.outflow.push_back(mix(march.s_Q, 1, 0));
          std::vector<double> p(n_Z);
          for (std::size_t i = 0; i < n_Z; ++i)
            p[i] = mix(march.s_p, n_Z, i);
          results.pressure.push_back(std::move(p));
        }
    }
  } // namespace


  FiniteStrainConfinedCompression::Results
  FiniteStrainConfinedCompression::run(const Control                 control,
                                       const PiecewiseLinearHistory &history,
                                       const std::vector<double>    &step_times,
                                       const std::vector<double>    &output_times,
                                       const std::vector<double>    &output_Z) const
  {
    const std::string where = "thrombosim::problems::FiniteStrainConfinedCompression::run: ";
    const bool        displacement_control = (control == Control::displacement);
    check_run_arguments(
      where, prm.height, displacement_control, history, step_times, output_times, output_Z);

    ColumnMarch march(*this,
                      prm,
                      displacement_control,
                      displacement_control ? 0. : history.value(0.),
                      step_times.size(),
                      output_Z);
    Results     results;
    march.record();

    double t_old = 0.;
    for (const double t : step_times)
      {
        const double dt       = t - t_old;
        const double U_target = displacement_control ? history.value(t) : 0.;
        if (!displacement_control)
          march.P = history.value(t);
        const unsigned int it = march.solve_step(t, dt, U_target, where);
        results.n_newton_iterations += it;
        results.max_newton_iterations_per_step =
          std::max(results.max_newton_iterations_per_step, it);
        march.add_outflow(dt);
        march.record();
        t_old = t;
      }

    results.step_times.reserve(step_times.size() + 1);
    results.step_times.push_back(0.);
    results.step_times.insert(results.step_times.end(), step_times.begin(), step_times.end());
    results.step_top_displacement = march.s_U;
    results.step_total_stress     = march.s_P;
    results.final_stretch         = march.lam;
    interpolate_outputs(march, output_times, results);
    return results;
  }
} // namespace thrombosim::problems
