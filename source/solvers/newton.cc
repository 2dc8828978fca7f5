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
  namespace
  {
    /** The line search's merit: the residuals relative to @p ref, in quadrature. */
    double
    merit(const std::vector<double> &r, const std::vector<double> &ref)
    {
      double m = 0.;
      for (unsigned int f = 0; f < r.size(); ++f)
        m += std::pow(r[f] / std::max(ref[f], 1e-300), 2);
      return std::sqrt(m);
    }
  } // namespace



  NewtonSolver::Norms::Norms(const unsigned int n_fields)
    : ref(n_fields, 0.)
    , residual(n_fields, 0.)
    , solution(n_fields, 0.)
    , update(n_fields, std::numeric_limits<double>::infinity())
  {}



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
    NonlinearSystem::Vector rhs(solution), newton_update(solution);
    Norms                   n(n_fields);
    hist.residual.clear();
    hist.update.clear();
    const bool reuse = s.jacobian_reuse.scope != JacobianReuse::Scope::never;
    // A step starts on a fresh Jacobian, or on the last step's if it may and that converged.
    bool fresh =
      !reuse || !kept_jacobian || s.jacobian_reuse.scope != JacobianReuse::Scope::across_steps;
    kept_jacobian = false; // until this solve converges
    // The iterate before the last update and whether that update came from a kept Jacobian:
    // an inadmissible iterate it led to is taken back, and the update found again afresh.
    NonlinearSystem::Vector previous(reuse ? solution : NonlinearSystem::Vector());
    bool                    at_start = true, previous_at_start = true, from_kept = false;
    bool                    rhs_current = false; // rhs is already -R(solution): the line search's
    unsigned int            worst       = 0;     // the field with the largest relative residual
    for (unsigned int it = 0; it <= s.max_iterations; ++it)
      {
        // The first update (from the step's start) carries the Dirichlet increment.
        system.set_constraints(!at_start);
        try
          {
            // Without a new Jacobian the line search's last residual serves as it is.
            if (fresh || !rhs_current)
              system.assemble(fresh, solution, rhs);
            measure_residual(system, rhs, it, n);
          }
        catch (const PhysicsError &e)
          {
            if (!from_kept)
              throw;
            if (log)
              *log << "    back to the last iterate, the kept Jacobian's update failed: "
                   << e.what() << '\n';
            solution = previous;
            system.state_changed(solution);
            at_start  = previous_at_start;
            fresh     = true;
            from_kept = false;
            std::fill(n.update.begin(), n.update.end(), std::numeric_limits<double>::infinity());
            continue;
          }
        system.field_norms(solution, true, n.solution);
        const bool done = converged(n) && it > 0;
        worst           = record(system.field_names(), n, it, hist, log);
        if (done)
          {
            kept_jacobian = reuse;
            return it;
          }
        if (it == s.max_iterations)
          break;

        find_update(system, solution, rhs, newton_update, fresh, n, log);
        if (reuse)
          {
            previous          = solution;
            previous_at_start = at_start;
            from_kept         = !fresh;
          }
        // Backtracking on the normalised residual, except from the step's start (that update
        // carries the boundary increment and is taken whole).
        const double alpha = line_search(
          system, solution, newton_update, rhs, n, s.line_search && !at_start, rhs_current, log);
        at_start = false;
        for (unsigned int f = 0; f < n_fields; ++f)
          n.update[f] *= alpha;
        // A cut step says the direction was poor: the next iterate's Jacobian then.
        fresh = !reuse || alpha < 1.;
      }
    throw PhysicsError("Newton did not converge in " + std::to_string(s.max_iterations) +
                       " iterations (largest relative residual: field '" +
                       system.field_names()[worst] + "', " +
                       scientific(hist.residual.back()[worst], 2) + ")");
  }



  void
  NewtonSolver::measure_residual(const NonlinearSystem         &system,
                                 const NonlinearSystem::Vector &rhs,
                                 const unsigned int             it,
                                 Norms                         &n)
  {
    system.field_norms(rhs, true, n.residual);
    // A NaN or Inf never converges and would poison the run's scales: fail at once.
    for (unsigned int f = 0; f < n_fields; ++f)
      if (!std::isfinite(n.residual[f]))
        throw PhysicsError("the residual of field '" + system.field_names()[f] +
                           "' is not finite (NaN or Inf) in Newton iteration " +
                           std::to_string(it));
    for (unsigned int f = 0; f < n_fields; ++f)
      if (it <= 1)
        {
          n.ref[f]        = std::max(n.ref[f], n.residual[f]);
          residual_run[f] = std::max(residual_run[f], n.ref[f]);
        }
  }



  bool
  NewtonSolver::converged(const Norms &n)
  {
    bool ok = true;
    for (unsigned int f = 0; f < n_fields; ++f)
      {
        const bool r_ok = n.residual[f] <= s.residual_tolerance * residual_run[f] ||
                          n.residual[f] <= s.absolute_residual;
        // Relative to the largest norm the field has had in the run: a field that decays
        // to zero (the pore pressure after consolidation) must not demand ever more digits.
        solution_scale[f] = std::max(solution_scale[f], n.solution[f]);
        const bool u_ok = n.update[f] <= s.update_tolerance * std::max(solution_scale[f], 1e-12) ||
                          n.update[f] <= 1e-15;
        ok = ok && r_ok && u_ok;
      }
    return ok;
  }



  unsigned int
  NewtonSolver::record(const std::vector<std::string> &names,
                       const Norms                    &n,
                       const unsigned int              it,
                       NewtonHistory                  &hist,
                       std::ostream                   *log) const
  {
    std::vector<double> rr(n_fields), uu(n_fields);
    for (unsigned int f = 0; f < n_fields; ++f)
      {
        rr[f] = n.residual[f] / std::max(n.ref[f], 1e-300);
        uu[f] = it == 0 ? 1. : n.update[f] / std::max(solution_scale[f], 1e-300);
      }
    unsigned int worst = 0;
    for (unsigned int f = 1; f < n_fields; ++f)
      if (rr[f] > rr[worst])
        worst = f;
    hist.residual.push_back(rr);
    hist.update.push_back(uu);
    if (log)
      {
        std::ostringstream o;
        o << "    it " << std::setw(2) << it;
        for (unsigned int f = 0; f < n_fields; ++f)
          o << "  |R_" << names[f] << "| " << scientific(n.residual[f]) << " ("
            << scientific(rr[f], 2) << ")";
        for (unsigned int f = 0; f < n_fields; ++f)
          o << "  |du_" << names[f] << "| " << scientific(uu[f], 2);
        *log << o.str() << '\n';
      }
    return worst;
  }



  void
  NewtonSolver::find_update(NonlinearSystem               &system,
                            const NonlinearSystem::Vector &solution,
                            NonlinearSystem::Vector       &rhs,
                            NonlinearSystem::Vector       &update,
                            bool                          &fresh,
                            Norms                         &n,
                            std::ostream                  *log)
  {
    std::vector<double> du(n_fields, 0.);
    system.solve(rhs, update, fresh);
    // Update norms over all dofs (the constrained ones carry the boundary increment).
    system.field_norms(update, false, du);
    if (!fresh)
      if (const double theta = contraction(du, n); theta > s.jacobian_reuse.max_contraction)
        {
          // The kept Jacobian no longer contracts: this iterate's, under the same constraints.
          if (log)
            *log << "    Jacobian refactorised: the kept one contracted the update by "
                 << scientific(theta, 2) << '\n';
          system.assemble(true, solution, rhs);
          system.solve(rhs, update, true);
          system.field_norms(update, false, du);
          fresh = true;
        }
    n.update = du;
  }



  double
  NewtonSolver::contraction(const std::vector<double> &du, const Norms &n) const
  {
    double theta = 0.;
    for (unsigned int f = 0; f < n_fields; ++f)
      {
        const bool small =
          du[f] <= s.update_tolerance * std::max(solution_scale[f], 1e-12) || du[f] <= 1e-15;
        if (!small)
          theta = std::max(theta, du[f] / n.update[f]);
      }
    return theta;
  }



  double
  NewtonSolver::line_search(NonlinearSystem               &system,
                            NonlinearSystem::Vector       &solution,
                            const NonlinearSystem::Vector &update,
                            NonlinearSystem::Vector       &rhs,
                            const Norms                   &n,
                            const bool                     search,
                            bool                          &rhs_current,
                            std::ostream                  *log) const
  {
    rhs_current                   = false;
    const double            m0    = merit(n.residual, n.ref);
    double                  alpha = 1.;
    NonlinearSystem::Vector trial(solution);
    trial.add(alpha, update);
    if (search)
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
                  small = small && (r_trial[f] <= s.residual_tolerance * residual_run[f] ||
                                    r_trial[f] <= s.absolute_residual);
                ok = small || merit(r_trial, n.ref) <= (1. - 1e-4 * alpha) * m0;
              }
            catch (const PhysicsError &)
              {
                ok = false;
              }
            if (ok)
              {
                rhs_current = true;
                break;
              }
            alpha *= 0.5;
            trial = solution;
            trial.add(alpha, update);
          }
        if (alpha < 1. && log)
          *log << "    line search: step " << alpha << '\n';
      }
    solution = trial;
    system.state_changed(solution);
    return alpha;
  }
} // namespace thrombosim
