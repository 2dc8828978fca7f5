/**
 * @file
 * The mixture problem's console and diagnostics (problems/mixture_problem.h): the run's first
 * line and its "done:" and "time:" lines (io/run_log.h writes them), and the Jacobian check
 * against finite differences (the blocks compared by solvers/jacobian_check.h).
 */

#include <deal.II/base/mpi.h>
#include <deal.II/base/multithread_info.h>
#include <deal.II/base/timer.h>
#include <deal.II/lac/full_matrix.h>

#include <thrombosim/base/exceptions.h>
#include <thrombosim/base/text.h>
#include <thrombosim/io/solver_parameters.h>
#include <thrombosim/problems/mixture_problem.h>
#include <thrombosim/solvers/jacobian_check.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

namespace thrombosim
{
  using namespace dealii;

  template <int dim>
  void
  MixtureProblem<dim>::log_start()
  {
    const unsigned int     n_ranks = Utilities::MPI::n_mpi_processes(mpi);
    LinearSolver::Settings solver  = linear_solver_settings(par);
    const auto             method  = LinearSolver::resolve(solver, summary.n_dofs, n_ranks, true);
    log_line("thrombosim: " + std::string(par.axisymmetric ? "axisymmetric" : "3d") + ", " +
             std::to_string(summary.n_cells) + " cells, " + std::to_string(summary.n_dofs) +
             " dofs, volume " + scientific(summary.reference_volume) + " mm^3, " +
             std::to_string(n_ranks) + " rank(s) x " +
             std::to_string(MultithreadInfo::n_threads()) + " thread(s), linear solver " +
             LinearSolver::name(method));
    // Say so where only what is known against amg kept auto from it.
    const std::string unsuited = solver.amg_unsuited;
    solver.amg_unsuited.clear();
    if (!unsuited.empty() && method != LinearSolver::Settings::Method::amg &&
        LinearSolver::resolve(solver, summary.n_dofs, n_ranks, true) ==
          LinearSolver::Settings::Method::amg)
      log_line("  Linear solver/Type = auto: direct above Amg above too: " + unsuited);
  }



  template <int dim>
  void
  MixtureProblem<dim>::log_end(const TimeLoop &loop)
  {
    summary.steps        = loop.step();
    summary.wall_seconds = clock.wall_time();
    run_log.end_progress();
    RunLog::Totals totals;
    totals.steps             = loop.step();
    totals.newton_iterations = summary.newton_iterations;
    totals.failed_steps      = summary.failed_steps;
    totals.linear_iterations = linear_solver.total_iterations();
    totals.amg_setups        = linear_solver.amg_setups();
    totals.factorisations = summary.factorisations = linear_solver.factorisations();
    totals.jacobians                               = summary.jacobian_assemblies;
    totals.wall_seconds                            = summary.wall_seconds;
    log_line(RunLog::done_line(totals));
    const auto phase_seconds = phases.get_summary_data(TimerOutput::total_wall_time);
    const auto seconds_in    = [&](const std::string &phase) {
      const auto it = phase_seconds.find(phase);
      return it == phase_seconds.end() ? 0. : it->second;
    };
    summary.assembly_seconds = seconds_in("assembly");
    summary.solve_seconds    = seconds_in("solve");
    summary.history_seconds  = seconds_in("history");
    summary.output_seconds   = seconds_in("output");
    RunLog::Phases p;
    p.assembly = summary.assembly_seconds;
    p.solve    = summary.solve_seconds;
    p.history  = summary.history_seconds;
    p.output   = summary.output_seconds;
    log_line(RunLog::time_line(p, summary.wall_seconds));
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
        assembler.assemble(s, rp, step_data, AssemblyOptions::unconstrained());
        s[j] -= 2 * h;
        s.compress(VectorOperation::insert);
        assembler.assemble(s, rm, step_data, AssemblyOptions::unconstrained());
        // rhs = -R
        for (unsigned int i = 0; i < n; ++i)
          KFD(i, j) = -(rp[i] - rm[i]) / (2 * h);
      }
    return jacobian_block_error(K, KFD, disc.field_of_owned, names, report);
  }

  template class MixtureProblem<2>;
  template class MixtureProblem<3>;
} // namespace thrombosim
