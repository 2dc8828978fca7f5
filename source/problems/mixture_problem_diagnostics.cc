/**
 * @file
 * The mixture problem's console and diagnostics (problems/mixture_problem.h): the log and the
 * progress display, the step-count guard and the ETA, and the Jacobian check against finite
 * differences.
 */

#include <deal.II/base/mpi.h>
#include <deal.II/lac/full_matrix.h>

#include <thrombosim/base/exceptions.h>
#include <thrombosim/base/text.h>
#include <thrombosim/problems/mixture_problem.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <random>
#include <sstream>
#include <vector>

namespace thrombosim
{
  using namespace dealii;

  template <int dim>
  void
  MixtureProblem<dim>::log_line(const std::string &s)
  {
    if (log.is_open())
      log << s << '\n' << std::flush;
    if (quiet || Utilities::MPI::this_mpi_process(mpi) != 0)
      return;
    // On a terminal the line replaces the progress display, which is redrawn after it.
    if (tty)
      std::cout << "\r\033[K" << s << '\n' << progress_text << std::flush;
    else
      std::cout << s << '\n' << std::flush;
  }



  template <int dim>
  void
  MixtureProblem<dim>::log_progress(const std::string &s)
  {
    if (log.is_open())
      log << s << '\n' << std::flush;
    if (quiet || Utilities::MPI::this_mpi_process(mpi) != 0)
      return;
    if (tty)
      {
        progress_text = s;
        std::cout << "\r\033[K" << s << std::flush;
      }
    else
      std::cout << s << '\n' << std::flush;
  }



  template <int dim>
  void
  MixtureProblem<dim>::end_progress()
  {
    if (tty && !progress_text.empty() && !quiet && Utilities::MPI::this_mpi_process(mpi) == 0)
      std::cout << '\n' << std::flush;
    progress_text.clear();
  }



  template <int dim>
  void
  MixtureProblem<dim>::check_step_count(const TimeStepper::Settings &ts) const
  {
    // The fewest steps the run can take: every segment at its largest step, every must-point.
    double n = ts.must_points.size(), covered = 0.;
    for (const auto &g : ts.segments)
      {
        n += (g.end - g.start) / g.max_step;
        covered += g.end - g.start;
      }
    n += std::max(0., ts.end_time - ts.start_time - covered) / ts.max_step;
    if (n > double(par.time.max_steps))
      throw InputError("Time/Maximum steps = " + std::to_string(par.time.max_steps) +
                       ": this run needs at least " + scientific(n) +
                       " steps (End time, Maximum step, Must points, Stages)");
  }



  template <int dim>
  double
  MixtureProblem<dim>::remaining_steps(const TimeStepper::Settings &ts, const double dt_next) const
  {
    // Steps left if the step grows by the growth factor up to the largest step between the
    // must-points ahead and restarts from the initial step at each (cuts ignored).
    const double g         = ts.growth;
    const auto   steps_for = [&](const double L, const double dt0, const double M) {
      if (L <= 0.)
        return 0.;
      if (g > 1. + 1e-12 && dt0 < M)
        {
          const double n_grow  = std::ceil(std::log(M / dt0) / std::log(g));
          const double covered = dt0 * (std::pow(g, n_grow) - 1.) / (g - 1.);
          return covered >= L ? std::ceil(std::log(1. + L * (g - 1.) / dt0) / std::log(g)) :
                                  n_grow + std::ceil((L - covered) / M);
        }
      return std::ceil(L / std::max(dt0, 1e-300));
    };
    std::vector<double> ahead;
    for (const double m : ts.must_points)
      if (m > step_data.time && m < ts.end_time)
        ahead.push_back(m);
    for (const auto &seg : ts.segments)
      for (const double m : {seg.start, seg.end})
        if (m > step_data.time && m < ts.end_time)
          ahead.push_back(m);
    ahead.push_back(ts.end_time);
    std::sort(ahead.begin(), ahead.end());
    double steps = 0., from = step_data.time, dt0 = dt_next;
    for (const double m : ahead)
      {
        if (m <= from)
          continue;
        double M = ts.max_step;
        for (const auto &seg : ts.segments)
          if (from >= seg.start && from < seg.end)
            M = seg.max_step;
        steps += steps_for(m - from, std::min(dt0, M), M);
        from = m;
        dt0  = ts.reset_at_must_points ? ts.initial_step : M;
        for (const auto &seg : ts.segments)
          if (std::abs(m - seg.start) <= 1e-12 * std::max(1., std::abs(m)))
            dt0 = seg.initial_step;
      }
    return std::max(0., steps);
  }



  template <int dim>
  double
  MixtureProblem<dim>::jacobian_error(const unsigned int steps,
                                      const double       perturbation,
                                      std::string       *report)
  {
    // March a few steps so that the state is deformed and the history non-trivial.
    const double dt   = par.time.initial_step;
    double       time = 0.;
    set_time(0.);
    for (unsigned int s = 0; s < steps; ++s)
      {
        time += dt;
        set_step(time - dt, time, dt);
        solution_ghosted = solution;
        bcs.compute_dirichlet_targets(time);
        NewtonHistory h;
        newton.solve(*this, solution, h, nullptr);
        commit_history();
      }
    // Perturb the state randomly (the Jacobian must be right away from equilibrium too).
    std::mt19937                           gen(42);
    std::uniform_real_distribution<double> dist(-1., 1.);
    for (const auto i : disc.owned)
      solution[i] += perturbation * dist(gen) * std::max(1e-3, std::abs(solution[i]));
    solution.compress(VectorOperation::insert);
    solution_ghosted = solution;
    time += dt;
    set_step(time - dt, time, dt);

    bcs.constraints.clear();
    bcs.constraints.reinit(disc.relevant);
    bcs.constraints.close();
    Vector rhs(disc.owned, mpi);
    assemble(true, solution, rhs);
    const unsigned int n = disc.dof_handler.n_dofs();
    AssertThrow(Utilities::MPI::n_mpi_processes(mpi) == 1,
                ExcMessage("the Jacobian check runs on one rank"));
    FullMatrix<double> K(n, n), KFD(n, n);
    for (unsigned int i = 0; i < n; ++i)
      for (auto it = jacobian.begin(i); it != jacobian.end(i); ++it)
        K(i, it->column()) = it->value();
    Vector rp(disc.owned, mpi), rm(disc.owned, mpi);
    for (unsigned int j = 0; j < n; ++j)
      {
        const double h = 1e-6 * std::max(1e-3, std::abs(solution[j]));
        Vector       s(solution);
        s[j] += h;
        s.compress(VectorOperation::insert);
        assembler.assemble(false, s, rp, false, step_data, nullptr);
        s[j] -= 2 * h;
        s.compress(VectorOperation::insert);
        assembler.assemble(false, s, rm, false, step_data, nullptr);
        // rhs = -R
        for (unsigned int i = 0; i < n; ++i)
          KFD(i, j) = -(rp[i] - rm[i]) / (2 * h);
      }
    // Per field-pair block, so that a small block (the dt-scaled flow terms) is held to the
    // same relative standard as the stiffness. Each block is measured against the larger of
    // its analytic and its finite-difference norm, so that a coupling left out of the assembly
    // (a block zero analytically, not by differences) has error 1. The differences' round-off
    // is about eps |R| / h = 1e-10 of the row field's largest entry (measured: 4e-11, the
    // smallest block of the tests, 1.6e-3 of its row, agrees to 2.5e-8 of itself), so a block
    // is measured against at least 1e-3 of its row's largest entry: there round-off is 1e-7
    // of the norm, and a block that should be there is seen down to 1e-9 of its row (1e-6 of
    // 1e-3).
    const double       floor    = 1e-3;
    const unsigned int n_fields = disc.n_fields;
    using Blocks                = std::vector<std::vector<double>>;
    Blocks kmax(n_fields, std::vector<double>(n_fields, 0.)), fdmax = kmax, err = kmax;
    for (unsigned int i = 0; i < n; ++i)
      for (unsigned int j = 0; j < n; ++j)
        {
          const unsigned int a = disc.field_of_owned[i], b = disc.field_of_owned[j];
          kmax[a][b]  = std::max(kmax[a][b], std::abs(K(i, j)));
          fdmax[a][b] = std::max(fdmax[a][b], std::abs(KFD(i, j)));
          err[a][b]   = std::max(err[a][b], std::abs(K(i, j) - KFD(i, j)));
        }
    double             worst = 0.;
    std::ostringstream table;
    for (unsigned int a = 0; a < n_fields; ++a)
      {
        double row = 0.;
        for (unsigned int b = 0; b < n_fields; ++b)
          row = std::max({row, kmax[a][b], fdmax[a][b]});
        for (unsigned int b = 0; b < n_fields; ++b)
          {
            const double norm = std::max({kmax[a][b], fdmax[a][b], floor * row});
            const double e    = norm > 0. ? err[a][b] / norm : 0.;
            worst             = std::max(worst, e);
            table << "  " << names[a] << "-" << names[b] << ": max|K| " << scientific(kmax[a][b])
                  << ", max|K_FD| " << scientific(fdmax[a][b]) << ", error " << scientific(e)
                  << "\n";
          }
      }
    if (report != nullptr)
      *report = table.str();
    return worst;
  }

  template class MixtureProblem<2>;
  template class MixtureProblem<3>;
} // namespace thrombosim
