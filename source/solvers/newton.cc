/**
 * @file
 * Newton's method with a backtracking line search (solvers/newton.h).
 */

#include <thrombosim/base/exceptions.h>
#include <thrombosim/base/text.h>
#include <thrombosim/solvers/newton.h>

#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

namespace thrombosim
{
  NewtonSolver::NewtonSolver(const Settings &settings, const unsigned int n_fields)
    : s(settings)
    , n_fields(n_fields)
    , solution_scale(n_fields, 0.)
    , residual_run(n_fields, 0.)
  {}



  unsigned int
  NewtonSolver::solve(NonlinearSystem         &system,
                      NonlinearSystem::Vector &solution,
                      NewtonHistory           &hist,
                      std::ostream            *log)
  {
    using Vector                          = NonlinearSystem::Vector;
    const std::vector<std::string> &names = system.field_names();
    NonlinearSystem::Vector         rhs(solution), newton_update(solution);
    const Settings                 &np = s;
    std::vector<double>             ref(n_fields, 0.), res(n_fields, 0.), sol(n_fields, 0.);
    std::vector<double>             last_upd(n_fields, 0.);
    std::vector<double>            &scale = solution_scale;
    std::fill(last_upd.begin(), last_upd.end(), std::numeric_limits<double>::infinity());
    hist.residual.clear();
    hist.update.clear();
    auto merit = [&](const std::vector<double> &r) {
      double m = 0.;
      for (unsigned int f = 0; f < n_fields; ++f)
        m += std::pow(r[f] / std::max(ref[f], 1e-300), 2);
      return std::sqrt(m);
    };

    unsigned int worst = 0; // the field with the largest relative residual
    for (unsigned int it = 0; it <= np.max_iterations; ++it)
      {
        system.set_constraints(it > 0);
        system.assemble(true, solution, rhs);
        system.field_norms(rhs, true, res);
        // A NaN or Inf never converges and would poison the run's scales: fail at once.
        for (unsigned int f = 0; f < n_fields; ++f)
          if (!std::isfinite(res[f]))
            throw PhysicsError("the residual of field '" + names[f] +
                               "' is not finite (NaN or Inf) in Newton iteration " +
                               std::to_string(it));
        for (unsigned int f = 0; f < n_fields; ++f)
          if (it <= 1)
            {
              ref[f]          = std::max(ref[f], res[f]);
              residual_run[f] = std::max(residual_run[f], ref[f]);
            }
        system.field_norms(solution, true, sol);

        bool converged = it > 0;
        for (unsigned int f = 0; f < n_fields; ++f)
          {
            const bool r_ok =
              res[f] <= np.residual_tolerance * residual_run[f] || res[f] <= np.absolute_residual;
            // Relative to the largest norm the field has had in the run: a field that decays
            // to zero (the pore pressure after consolidation) must not demand ever more digits.
            scale[f]        = std::max(scale[f], sol[f]);
            const bool u_ok = last_upd[f] <= np.update_tolerance * std::max(scale[f], 1e-12) ||
                              last_upd[f] <= 1e-15;
            converged = converged && r_ok && u_ok;
          }
        std::vector<double> rr(n_fields), uu(n_fields);
        for (unsigned int f = 0; f < n_fields; ++f)
          {
            rr[f] = res[f] / std::max(ref[f], 1e-300);
            uu[f] = it == 0 ? 1. : last_upd[f] / std::max(scale[f], 1e-300);
          }
        worst = 0;
        for (unsigned int f = 1; f < n_fields; ++f)
          if (rr[f] > rr[worst])
            worst = f;
        hist.residual.push_back(rr);
        hist.update.push_back(uu);
        {
          std::ostringstream s;
          s << "    it " << std::setw(2) << it;
          for (unsigned int f = 0; f < n_fields; ++f)
            s << "  |R_" << names[f] << "| " << scientific(res[f]) << " (" << scientific(rr[f], 2)
              << ")";
          for (unsigned int f = 0; f < n_fields; ++f)
            s << "  |du_" << names[f] << "| " << scientific(uu[f], 2);
          if (log)
            *log << s.str() << '\n';
        }
        if (converged)
          return it;
        if (it == np.max_iterations)
          break;

        system.solve(rhs, newton_update);
        // Update norms over all dofs (the constrained ones carry the boundary increment).
        system.field_norms(newton_update, false, last_upd);

        // Backtracking line search on the normalised residual, from the second iteration on
        // (the first carries the boundary increment and is taken whole).
        const double m0    = merit(res);
        double       alpha = 1.;
        Vector       trial(solution);
        trial.add(alpha, newton_update);
        if (np.line_search && it > 0)
          {
            system.set_constraints(true);
            for (unsigned int ls = 0; ls < 6; ++ls)
              {
                bool                ok = true;
                std::vector<double> r_trial(n_fields, 0.);
                try
                  {
                    system.assemble(false, trial, rhs);
                    system.field_norms(rhs, true, r_trial);
                    bool small = true; // at the round-off floor there is nothing to decrease
                    for (unsigned int f = 0; f < n_fields; ++f)
                      small = small && (r_trial[f] <= np.residual_tolerance * residual_run[f] ||
                                        r_trial[f] <= np.absolute_residual);
                    ok = small || merit(r_trial) <= (1. - 1e-4 * alpha) * m0;
                  }
                catch (const PhysicsError &)
                  {
                    ok = false;
                  }
                if (ok)
                  break;
                alpha *= 0.5;
                trial = solution;
                trial.add(alpha, newton_update);
              }
            if (alpha < 1. && log)
              *log << "    line search: step " << alpha << '\n';
          }
        solution = trial;
        system.state_changed(solution);
        for (unsigned int f = 0; f < n_fields; ++f)
          last_upd[f] *= alpha;
      }
    throw PhysicsError("Newton did not converge in " + std::to_string(np.max_iterations) +
                       " iterations (largest relative residual: field '" + names[worst] + "', " +
                       scientific(hist.residual.back()[worst], 2) + ")");
  }
} // namespace thrombosim
