/**
 * @file
 * The mixture problem of a run (problems/mixture_problem.h): its parts wired, the Newton
 * system it is, the history commit, the time loop; and the library's entry points (run,
 * jacobian_error). Set-up: mixture_problem_setup.cc; checkpoints and restart:
 * mixture_problem_checkpoint.cc; log, progress and the Jacobian check:
 * mixture_problem_diagnostics.cc.
 */

#include <deal.II/base/mpi.h>
#include <deal.II/base/multithread_info.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/timer.h>
#include <deal.II/base/utilities.h>

#include <thrombosim/base/exceptions.h>
#include <thrombosim/base/interruption.h>
#include <thrombosim/base/text.h>
#include <thrombosim/base/time_stepper.h>
#include <thrombosim/io/material_parameters.h>
#include <thrombosim/problems/mixture_problem.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <unistd.h>

namespace thrombosim
{
  namespace
  {
    std::string
    share(const double seconds, const double total)
    {
      std::ostringstream s;
      s << std::fixed << std::setprecision(seconds < 10. ? 2 : 1) << seconds << " s ("
        << std::setprecision(0) << 100. * seconds / std::max(total, 1e-300) << " %)";
      return s.str();
    }
  } // namespace


  using namespace dealii;

  namespace
  {
    /** The solid regions' K/G from which auto does not choose amg (linear_solver_settings). */
    constexpr double max_amg_bulk_ratio = 100.;

    LinearSolver::Settings
    linear_solver_settings(const Parameters &par)
    {
      LinearSolver::Settings s;
      using Method     = LinearSolver::Settings::Method;
      s.method         = par.solver.type == "iterative" ? Method::iterative :
                         par.solver.type == "klu"       ? Method::klu :
                         par.solver.type == "mumps"     ? Method::mumps :
                         par.solver.type == "amg"       ? Method::amg :
                         par.solver.type == "direct"    ? Method::direct :
                                                          Method::automatic;
      s.tolerance      = par.solver.tolerance;
      s.max_iterations = par.solver.max_iterations;
      s.amg_threshold = par.axisymmetric ? par.solver.amg_above_axisymmetric : par.solver.amg_above;
      s.amg_reuse     = par.solver.amg_reuse;
      s.p_multigrid   = par.solver.amg_p_multigrid;
      if (!par.mesh.solid_regions.empty())
        {
          // A nearly incompressible wall: on the default 3D thrombus mesh FGMRES with the
          // field-split AMG does not converge at K/G = 100 (nor at the paper's 1e4), with
          // either displacement preconditioner; at K/G = 10 it does (doc/performance.md). So
          // auto takes the direct solver at every size instead of finding out.
          const auto  &w         = par.solid_region;
          const bool   decoupled = w.law == Parameters::SolidRegion::Law::decoupled_neo_hookean;
          const double G         = decoupled ? w.decoupled.G : w.mu;
          const double K         = decoupled ? w.decoupled.K : w.lambda + 2. * w.mu / 3.;
          if (K >= max_amg_bulk_ratio * G)
            s.amg_unsuited =
              "the solid region is nearly incompressible (K/G = " + scientific(K / G) +
              " >= " + scientific(max_amg_bulk_ratio) +
              "), where the field-split AMG does not converge";
        }
      return s;
    }

    NewtonSolver::Settings
    newton_settings(const Parameters &par)
    {
      NewtonSolver::Settings s;
      s.max_iterations     = par.newton.max_iterations;
      s.residual_tolerance = par.newton.residual_tolerance;
      s.update_tolerance   = par.newton.update_tolerance;
      s.absolute_residual  = par.newton.absolute_residual;
      s.line_search        = par.newton.line_search;
      return s;
    }

    BoundaryContext
    boundary_context(const Parameters &par)
    {
      BoundaryContext c;
      for (const auto &sol : par.solutes.list)
        c.solutes.push_back({sol.name, sol.held_fixed, sol.initial});
      c.interface_id = par.mesh.interface_id;
      c.axis_scale   = par.mesh.outer_radius;
      return c;
    }
  } // namespace



  template <int dim>
  MixtureProblem<dim>::MixtureProblem(const Parameters  &par_in,
                                      const bool         quiet_in,
                                      const std::string &prm_text_in)
    : mpi(MPI_COMM_WORLD)
    , par(par_in)
    , quiet(quiet_in)
    , prm_text(prm_text_in)
    , pcout(std::cout, Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0 && !quiet_in)
    , tria(MPI_COMM_WORLD)
    , disc(MPI_COMM_WORLD, par_in.axisymmetric, par_in.solutes.list.size(), tria)
    , material(material_settings(par_in))
    , bcs(disc, par.bc, boundary_context(par_in), curves, material.transport().R_theta_Phi)
    , assembler(disc, material, bcs)
    , linear_solver(linear_solver_settings(par_in))
    , newton(newton_settings(par_in), 2 + par_in.solutes.list.size())
    , writer(disc, assembler, material, par)
  {
    names = {"u", "p"};
    for (const auto &sol : par.solutes.list)
      names.push_back(sol.name);
    try
      {
        curves.parse(par.load_curves);
      }
    catch (const InputError &e)
      {
        throw InputError(std::string("Load curves/Curves: ") + e.what());
      }
    add_stage_curves(par, curves);
    bcs.check_curves_and_components();
    if (!curves.has(par.thrombus.active_stress_curve))
      throw InputError("Thrombus/Active stress curve: '" + par.thrombus.active_stress_curve +
                       "' is not defined in 'Load curves/Curves'");
  }



  template <int dim>
  void
  MixtureProblem<dim>::set_time(const double t)
  {
    step_data.time = t;
    step_data.T_a =
      par.thrombus.active_stress * curves.get(par.thrombus.active_stress_curve).value(t);
    step_data.loads = bcs.face_loads(t);
  }



  template <int dim>
  void
  MixtureProblem<dim>::set_step(const double t_old, const double t_new, const double dt)
  {
    step_data.dt = dt;
    set_time(t_new);
    // The part of the step after Thrombus/Reactions start.
    step_data.reaction_dt = reaction_step(par, t_old, t_new);
  }



  template <int dim>
  void
  MixtureProblem<dim>::set_constraints(const bool homogeneous)
  {
    bcs.make_constraints(homogeneous, solution_ghosted);
  }



  template <int dim>
  void
  MixtureProblem<dim>::assemble(const bool with_matrix, const Vector &state, Vector &rhs)
  {
    TimerOutput::Scope clock(phases, "assembly");
    assembler.assemble(with_matrix, state, rhs, true, step_data, &jacobian);
  }



  template <int dim>
  void
  MixtureProblem<dim>::solve(Vector &rhs, Vector &update)
  {
    try
      {
        TimerOutput::Scope clock(phases, "solve");
        linear_solver.solve(jacobian, update, rhs);
      }
    catch (const dealii::ExceptionBase &e)
      {
        // A singular or failed factorisation: the step is cut like any other failure.
        throw PhysicsError("the linear solver failed: " + exception_summary(e.what()));
      }
    if (const std::string note = linear_solver.take_note(); !note.empty())
      log_line(note);
    if (linear_solver.last_iterations() > 0 && log.is_open())
      log << "    linear solver: " << linear_solver.last_iterations() << " iterations\n";
    bcs.constraints.distribute(update);
  }



  template <int dim>
  void
  MixtureProblem<dim>::field_norms(const Vector        &v,
                                   const bool           skip_constrained,
                                   std::vector<double> &norms) const
  {
    std::vector<double> local(disc.n_fields, 0.);
    norms.assign(disc.n_fields, 0.);
    unsigned int k = 0;
    for (const auto i : disc.owned)
      {
        const unsigned int f = disc.field_of_owned[k++];
        if (skip_constrained && bcs.constraints.is_constrained(i))
          continue;
        local[f] += v[i] * v[i];
      }
    for (unsigned int f = 0; f < disc.n_fields; ++f)
      norms[f] = std::sqrt(Utilities::MPI::sum(local[f], mpi));
  }



  template <int dim>
  void
  MixtureProblem<dim>::state_changed(const Vector &state)
  {
    solution_ghosted = state;
  }



  template <int dim>
  void
  MixtureProblem<dim>::commit_history()
  {
    TimerOutput::Scope             clock(phases, "history");
    double                         n_points = 0.;
    const materials::HistoryMemory memory =
      assembler.commit_history(solution_ghosted, step_data.reaction_dt, step_data.T_a, n_points);
    if (!material.fibres())
      return;
    const double sums[3] = {double(memory.bytes), double(memory.n_generations), n_points};
    double       total[3];
    Utilities::MPI::sum(ArrayView<const double>(sums, 3), mpi, ArrayView<double>(total, 3));
    summary.max_generations = Utilities::MPI::max(memory.max_generations_per_direction, mpi);
    summary.history_bytes_per_point = total[0] / std::max(total[2], 1.);
    history_report = "fibre history: " + scientific(total[1] / std::max(total[2], 1.)) +
                     " generations and " + scientific(summary.history_bytes_per_point) +
                     " bytes per point, at most " + std::to_string(summary.max_generations) +
                     " generations in one direction";
  }



  template <int dim>
  RunSummary
  MixtureProblem<dim>::run()
  {
    Timer      timer;
    const bool root = Utilities::MPI::this_mpi_process(mpi) == 0;
    tty             = root && !quiet && par.output.progress && isatty(STDOUT_FILENO);
    install_signal_handlers();
    // A run that ends by an exception leaves the terminal's progress line finished first.
    struct ProgressGuard
    {
      MixtureProblem *problem;
      ~ProgressGuard()
      {
        problem->end_progress();
      }
    } guard{this};
    const bool restart = !restart_directory.empty();
    open_output_directory(restart);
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

    const TimeStepper::Settings ts = run_time_settings(par, curves);
    TimeStepper                 stepper(ts);

    step_data.dt = ts.initial_step;
    set_time(ts.start_time);
    step_data.reaction_dt = 0.;
    solution_ghosted      = solution;
    position              = LoopPosition();
    position.stage_start  = ts.start_time;
    // The stages, in order: each starts when the time reaches its start.
    const auto start_stages = [&]() {
      while (position.next_stage < par.stages.size() &&
             step_data.time >=
               position.stage_start - 1e-12 * std::max(1., std::abs(position.stage_start)))
        {
          start_stage(par.stages[position.next_stage]);
          position.stage_start += par.stages[position.next_stage].duration;
          ++position.next_stage;
        }
    };
    const bool restarted = restart && resume(stepper);
    if (!restarted)
      {
        start_stages();
        reports->record(solution, solution_ghosted, step_data);
        write_vtu();
      }

    check_step_count(ts);
    const unsigned int first_step = position.step;
    while (!stepper.finished())
      {
        start_stages();
        const double dt    = stepper.next_step();
        const double t_old = step_data.time;
        set_step(t_old, t_old + dt, dt);
        const double  time = step_data.time;
        Vector        saved(solution);
        NewtonHistory hist;
        hist.time = time;
        if (log.is_open())
          log << "step " << position.step + 1 << ": t = " << time << " dt = " << dt << '\n';
        bool converged = false;
        try
          {
            solution_ghosted = solution;
            bcs.compute_dirichlet_targets(time);
            const unsigned int its =
              newton.solve(*this, solution, hist, log.is_open() ? &log : nullptr);
            fault_site("step");
            stepper.accept(its);
            set_time(stepper.time());
            const unsigned int step = ++position.step;
            position.cuts           = 0;
            converged               = true;
            summary.newton_iterations += its;
            summary.newton.push_back(hist);
            // before the commit: the reactions need the old state
            {
              TimerOutput::Scope clock(phases, "output");
              reports->record(solution, solution_ghosted, step_data);
            }
            commit_history();
            if (step % par.output.vtu_every == 0 || stepper.at_must_point() || stepper.finished())
              write_vtu();
            const double elapsed = timer.wall_time();
            const double steps_left =
              stepper.finished() ? 0. : remaining_steps(ts, stepper.next_step());
            const double       eta = steps_left * elapsed / std::max(1u, step - first_step);
            std::ostringstream s;
            s << "step " << std::setw(5) << step << "  t = " << scientific(step_data.time)
              << " s  dt = " << scientific(dt) << " s  Newton " << its << "  elapsed " << std::fixed
              << std::setprecision(1) << elapsed << " s  ETA " << eta << " s ("
              << std::setprecision(0) << steps_left << " steps)";
            log_progress(s.str());
            if (!history_report.empty() && log.is_open())
              log << "  " << history_report << '\n';
            if (step >= par.time.max_steps && !stepper.finished())
              throw InputError("Time/Maximum steps = " + std::to_string(par.time.max_steps) +
                               " reached at t = " + scientific(step_data.time) + " s of " +
                               scientific(par.time.end_time) + " s");
          }
        catch (const PhysicsError &e)
          {
            if (converged)
              throw; // an output of a converged step failed (a probe): not a step to cut
            ++summary.failed_steps;
            ++position.cuts;
            solution         = saved;
            solution_ghosted = solution;
            set_time(t_old);
            log_line("step failed at t = " + scientific(t_old + dt) + " (dt = " + scientific(dt) +
                     "): " + e.what() + "; cutting the step");
            if (position.cuts == 3)
              log_line(
                "  3 cuts in a row have not helped: a failure that does not go away with a "
                "smaller step comes from a load applied at once (ramp it with a load curve, or a "
                "stage), too few Newton iterations (Newton/Max iterations = " +
                std::to_string(par.newton.max_iterations) +
                ") or an inadmissible target (a prescribed state the material cannot take)");
            if (!stepper.reject())
              {
                // The last converged state stays: its checkpoint, and its VTU if not written.
                write_checkpoint(stepper, "the run cannot go on", timer.wall_time());
                if (position.vtu_step != position.step && par.output.vtu)
                  write_vtu();
                throw PhysicsError(
                  "cannot continue at t = " + scientific(t_old) + ": " + e.what() +
                  " even with the minimum step " + scientific(par.time.min_step) +
                  " s; the outputs and the checkpoint hold the last converged state (step " +
                  std::to_string(position.step) + ", t = " + scientific(t_old) + " s)");
              }
          }
        {
          TimerOutput::Scope clock(phases, "output");
          checkpoint_after_step(stepper, converged, timer.wall_time());
        }
      }
    summary.steps        = position.step;
    summary.wall_seconds = timer.wall_time();
    end_progress();
    log_line("done: " + std::to_string(position.step) + " steps, " +
             std::to_string(summary.newton_iterations) + " Newton iterations, " +
             std::to_string(summary.failed_steps) + " failed steps, " +
             (linear_solver.total_iterations() > 0 ?
                std::to_string(linear_solver.total_iterations()) + " linear iterations, " :
                std::string()) +
             (linear_solver.amg_setups() > 0 ?
                std::to_string(linear_solver.amg_setups()) + " AMG set-ups, " :
                std::string()) +
             scientific(summary.wall_seconds) + " s");
    const auto phase_seconds = phases.get_summary_data(TimerOutput::total_wall_time);
    const auto seconds_in    = [&](const std::string &phase) {
      const auto it = phase_seconds.find(phase);
      return it == phase_seconds.end() ? 0. : it->second;
    };
    summary.assembly_seconds = seconds_in("assembly");
    summary.solve_seconds    = seconds_in("solve");
    summary.history_seconds  = seconds_in("history");
    summary.output_seconds   = seconds_in("output");
    const double rest = summary.wall_seconds - summary.assembly_seconds - summary.solve_seconds -
                        summary.history_seconds - summary.output_seconds;
    log_line("time: assembly " + share(summary.assembly_seconds, summary.wall_seconds) +
             ", linear solves " + share(summary.solve_seconds, summary.wall_seconds) +
             ", fibre history " + share(summary.history_seconds, summary.wall_seconds) +
             ", output " + share(summary.output_seconds, summary.wall_seconds) + ", the rest " +
             share(std::max(rest, 0.), summary.wall_seconds));
    return summary;
  }



  template <int dim>
  void
  MixtureProblem<dim>::write_vtu()
  {
    TimerOutput::Scope clock(phases, "output");
    writer.write(position.step, solution_ghosted, step_data);
    position.vtu_step = position.step;
  }



  template class MixtureProblem<2>;
  template class MixtureProblem<3>;



  namespace
  {
    std::string
    used_parameters(ParameterHandler &prm)
    {
      std::ostringstream s;
      prm.print_parameters(s, ParameterHandler::ShortPRM);
      return s.str();
    }
  } // namespace

  namespace
  {
    template <int dim>
    RunSummary
    run_problem(const Parameters &par, const RunOptions &options, const std::string &text)
    {
      MixtureProblem<dim> problem(par, options.quiet, text);
      problem.setup();
      if (options.check_only)
        return problem.setup_summary();
      if (!options.restart_directory.empty())
        problem.set_restart(options.restart_directory,
                            options.restart_if_any,
                            options.force_restart);
      return problem.run();
    }
  } // namespace

  RunSummary
  run(const RunOptions &options)
  {
    ParameterHandler prm;
    Parameters       par = read_parameters(prm, options.input, options.is_text, options.overrides);
    if (!options.output_directory.empty())
      par.output.directory = options.output_directory;
    else if (!options.restart_directory.empty())
      par.output.directory = options.restart_directory; // a restart continues its folder
    const std::string text = used_parameters(prm);
    // The checks against the mesh (boundary ids, regions, sizes) name the parameter; the
    // file they come from is named here.
    const std::string where = options.is_text ? std::string("parameter text") : options.input;
    // --resume: the run's own folder, if it holds a checkpoint.
    RunOptions o = options;
    if (o.restart_if_any && o.restart_directory.empty())
      o.restart_directory = par.output.directory;
    try
      {
        return par.axisymmetric ? run_problem<2>(par, o, text) : run_problem<3>(par, o, text);
      }
    catch (const InputError &e)
      {
        const std::string what = e.what();
        if (what.rfind(where, 0) == 0 || what.rfind("--restart", 0) == 0)
          throw;
        throw InputError(where + ": " + what);
      }
  }

  double
  jacobian_error(const RunOptions  &options,
                 const unsigned int steps,
                 const double       perturbation,
                 std::string       *report)
  {
    ParameterHandler prm;
    Parameters       par = read_parameters(prm, options.input, options.is_text, options.overrides);
    par.output.directory = "";
    if (par.axisymmetric)
      {
        MixtureProblem<2> problem(par, true, "");
        problem.setup();
        return problem.jacobian_error(steps, perturbation, report);
      }
    MixtureProblem<3> problem(par, true, "");
    problem.setup();
    return problem.jacobian_error(steps, perturbation, report);
  }
} // namespace thrombosim
