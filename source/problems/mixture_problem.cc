/**
 * @file
 * The mixture problem of a run (problems/mixture_problem.h) and the library's entry points.
 */

#include <deal.II/base/function.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/multithread_info.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/timer.h>
#include <deal.II/base/utilities.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/hp/fe_values.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/sparsity_tools.h>
#include <deal.II/numerics/vector_tools.h>

#include <thrombosim/base/exceptions.h>
#include <thrombosim/base/interruption.h>
#include <thrombosim/base/text.h>
#include <thrombosim/base/time_stepper.h>
#include <thrombosim/io/material_parameters.h>
#include <thrombosim/io/output_files.h>
#include <thrombosim/problems/meshes.h>
#include <thrombosim/problems/mixture_problem.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <random>
#include <set>
#include <sstream>
#include <unistd.h>

namespace thrombosim
{
  using namespace dealii;

  namespace
  {
    LinearSolver::Settings
    linear_solver_settings(const Parameters &par)
    {
      LinearSolver::Settings s;
      using Method     = LinearSolver::Settings::Method;
      s.method         = par.solver.type == "iterative" ? Method::iterative :
                         par.solver.type == "klu"       ? Method::klu :
                         par.solver.type == "mumps"     ? Method::mumps :
                                                          Method::direct;
      s.tolerance      = par.solver.tolerance;
      s.max_iterations = par.solver.max_iterations;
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
    , bcs(disc, par, curves, material.transport().R_theta_Phi)
    , assembler(disc, material, bcs)
    , linear_solver(linear_solver_settings(par_in))
    , newton(newton_settings(par_in), 2 + par_in.solutes.list.size())
    , writer(disc, assembler, material, par)
  {
    names = {"u", "p"};
    for (const auto &sol : par.solutes.list)
      names.push_back(sol.name);
    curves.parse(par.load_curves);
    add_stage_curves(par, curves);
    for (const auto *list : {&par.bc.displacement,
                             &par.bc.pressure,
                             &par.bc.fluid_pressure,
                             &par.bc.fluid_flux,
                             &par.bc.concentration,
                             &par.bc.solute_flux})
      for (const BoundaryEntry &e : *list)
        if (!curves.has(e.curve))
          throw InputError("Boundary conditions: boundary " + std::to_string(e.boundary_id) +
                           " uses load curve '" + e.curve +
                           "', which 'Load curves/Curves' does not define");
    if (!curves.has(par.thrombus.active_stress_curve))
      throw InputError("Thrombus/Active stress curve: '" + par.thrombus.active_stress_curve +
                       "' is not defined in 'Load curves/Curves'");
    for (const BoundaryEntry &e : par.bc.displacement)
      {
        const std::string              allowed = par.axisymmetric ? "r z" : "x y z";
        const std::vector<std::string> ok      = thrombosim::words(allowed);
        if (ok.end() == std::find(ok.begin(), ok.end(), e.component))
          throw InputError("Boundary conditions/Displacement: component '" + e.component +
                           "' of boundary " + std::to_string(e.boundary_id) +
                           " is not one of: " + allowed);
      }
  }



  template <int dim>
  void
  MixtureProblem<dim>::check_boundary_ids() const
  {
    std::vector<types::boundary_id>              local = tria.get_boundary_ids();
    std::vector<std::vector<types::boundary_id>> all   = Utilities::MPI::all_gather(mpi, local);
    std::set<types::boundary_id>                 ids;
    for (const auto &v : all)
      ids.insert(v.begin(), v.end());
    auto check = [&](const std::vector<BoundaryEntry> &list, const std::string &name) {
      for (const BoundaryEntry &e : list)
        if (!ids.count(e.boundary_id))
          {
            std::string present;
            for (const auto id : ids)
              present += " " + std::to_string(id);
            throw InputError("Boundary conditions/" + name + ": the mesh has no boundary id " +
                             std::to_string(e.boundary_id) + " (ids present:" + present + ")");
          }
    };
    check(par.bc.displacement, "Displacement");
    check(par.bc.pressure, "Pressure");
    check(par.bc.fluid_pressure, "Fluid pressure");
    check(par.bc.fluid_flux, "Fluid flux");
    if (!par.mesh.solid_regions.empty())
      ids.insert(par.mesh.interface_id);
    check(par.bc.concentration, "Concentration");
    check(par.bc.solute_flux, "Solute flux");
    for (const unsigned int id : par.output.boundary_reports)
      {
        if (!par.mesh.solid_regions.empty() && id == par.mesh.interface_id)
          throw InputError("Output/Boundary reports: " + std::to_string(id) +
                           " is the mixture/solid interface (Mesh/Interface id), which is "
                           "inside the mesh; only outer boundaries can be reported");
        if (!ids.count(id))
          throw InputError("Output/Boundary reports: the mesh has no boundary id " +
                           std::to_string(id));
      }
    // Every solid region must name cells of the mesh.
    std::set<types::material_id> materials;
    for (const auto &cell : tria.active_cell_iterators())
      if (cell->is_locally_owned())
        materials.insert(cell->material_id());
    std::set<types::material_id> all_materials;
    for (const auto &v : Utilities::MPI::all_gather(
           mpi, std::vector<types::material_id>(materials.begin(), materials.end())))
      all_materials.insert(v.begin(), v.end());
    for (const unsigned int id : par.mesh.solid_regions)
      if (!all_materials.count(id))
        {
          std::string present;
          for (const auto m : all_materials)
            present += " " + std::to_string(m);
          throw InputError("Mesh/Solid regions: no cell has material id " + std::to_string(id) +
                           " (ids present:" + present + ")");
        }
  }



  template <int dim>
  void
  MixtureProblem<dim>::setup()
  {
    make_mesh<dim>(par, tria);
    check_boundary_ids();
    disc.distribute(par);
    solution.reinit(disc.owned, mpi);
    solution_ghosted.reinit(disc.owned, disc.relevant, mpi);
    set_initial_state();

    // The sparsity pattern must hold every Dirichlet coupling that any constraint set makes.
    bcs.compute_dirichlet_targets(0.);
    bcs.make_constraints(false, solution_ghosted);
    DynamicSparsityPattern dsp(disc.relevant);
    DoFTools::make_sparsity_pattern(disc.dof_handler, dsp, bcs.constraints, true);
    SparsityTools::distribute_sparsity_pattern(dsp, disc.owned, mpi, disc.relevant);
    linear_solver.release(); // its factorisation refers to the old matrix
    jacobian.reinit(disc.owned, disc.owned, dsp, mpi);

    std::vector<double> c0;
    for (unsigned int k = 0; k < disc.n_solutes; ++k)
      c0.push_back(initial_concentration(k));
    assembler.setup_history(c0);
    set_time(0.);
    step_data.reaction_dt = 0.;
    commit_history(); // the storage terms of the initial state, region values included
    {
      std::set<types::material_id> local_ids;
      for (const auto &cell : disc.dof_handler.active_cell_iterators())
        if (cell->is_locally_owned() && !disc.is_solid(cell))
          local_ids.insert(cell->material_id());
      std::set<types::material_id> all_ids;
      for (const auto &v : Utilities::MPI::all_gather(
             mpi, std::vector<types::material_id>(local_ids.begin(), local_ids.end())))
        all_ids.insert(v.begin(), v.end());
      mixture_ids.assign(all_ids.begin(), all_ids.end());
    }
    {
      hp::FEValues<dim> fv(disc.mapping,
                           disc.fe,
                           disc.quadrature,
                           update_quadrature_points | update_JxW_values);
      double            volume = 0.;
      for (const auto &cell : disc.dof_handler.active_cell_iterators())
        if (cell->is_locally_owned())
          {
            fv.reinit(cell);
            const auto &v = fv.get_present_fe_values();
            for (unsigned int q = 0; q < v.n_quadrature_points; ++q)
              volume += v.JxW(q) * disc.weight(v.quadrature_point(q));
          }
      summary.reference_volume = Utilities::MPI::sum(volume, mpi);
    }
    summary.n_dofs  = disc.dof_handler.n_dofs();
    summary.n_cells = tria.n_global_active_cells();
    reports = std::make_unique<Reports<dim>>(disc, assembler, material, par, mixture_ids, summary);
    checkpoints = std::make_unique<Checkpoints<dim>>(disc, assembler, par, prm_text);
  }



  template <int dim>
  void
  MixtureProblem<dim>::set_restart(const std::string &directory,
                                   const bool         if_any,
                                   const bool         force)
  {
    restart_directory = directory;
    restart_if_any    = if_any;
    force_restart     = force;
  }



  template <int dim>
  void
  MixtureProblem<dim>::set_initial_state()
  {
    // Initial state: u = 0, c = the initial concentrations, and p-tilde such that the fluid
    // pressure p = p-tilde + R theta Phi sum c is zero.
    {
      std::vector<double> initial(disc.n_components, 0.);
      for (unsigned int k = 0; k < disc.n_solutes; ++k)
        {
          initial[dim + 1 + k] = initial_concentration(k);
          initial[dim] -= material.transport().R_theta_Phi * initial_concentration(k);
        }
      VectorTools::interpolate(disc.mapping,
                               disc.dof_handler,
                               Functions::ConstantFunction<dim>(initial),
                               solution);
      // Per-region initial concentrations (and the matching p-tilde), cell by cell; a dof shared
      // by several cells of the region is corrected once.
      std::vector<types::global_dof_index>                       dofs;
      std::set<std::pair<types::global_dof_index, unsigned int>> corrected;
      for (unsigned int k = 0; k < disc.n_solutes; ++k)
        for (const auto &[id, value] : set_by_stage(k) ?
                                         std::vector<std::pair<unsigned int, double>>() :
                                         par.solutes.list[k].initial_by_region)
          for (const auto &cell : disc.dof_handler.active_cell_iterators())
            if (cell->is_locally_owned() && cell->material_id() == id && !disc.is_solid(cell))
              {
                const auto &cfe = cell->get_fe();
                dofs.resize(cfe.n_dofs_per_cell());
                cell->get_dof_indices(dofs);
                for (unsigned int i = 0; i < dofs.size(); ++i)
                  if (disc.owned.is_element(dofs[i]))
                    {
                      const unsigned int c = cfe.system_to_component_index(i).first;
                      if (c == dim + 1 + k)
                        solution[dofs[i]] = value;
                      else if (c == dim && corrected.insert({dofs[i], k}).second)
                        solution[dofs[i]] =
                          double(solution[dofs[i]]) -
                          material.transport().R_theta_Phi * (value - par.solutes.list[k].initial);
                    }
              }
      solution.compress(VectorOperation::insert);
      solution_ghosted = solution;
    }
  }



  template <int dim>
  bool
  MixtureProblem<dim>::set_by_stage(const unsigned int k) const
  {
    for (const Parameters::Stage &st : par.stages)
      for (const std::string &name : st.set_solutes)
        if (name == par.solutes.list[k].name)
          return true;
    return false;
  }



  template <int dim>
  double
  MixtureProblem<dim>::initial_concentration(const unsigned int k) const
  {
    return set_by_stage(k) ? 0. : par.solutes.list[k].initial;
  }



  template <int dim>
  void
  MixtureProblem<dim>::start_stage(const Parameters::Stage &stage)
  {
    log_line("stage " + stage.name + " from t = " + scientific(step_data.time) + " s");
    if (stage.set_solutes.empty())
      return;
    // Each solute the stage sets goes from 0 to its initial (or region) concentration in the
    // mixture cells, at constant fluid pressure p = p-tilde + R theta Phi sum c.
    std::vector<types::global_dof_index> dofs;
    std::set<types::global_dof_index>    done;
    for (const std::string &name : stage.set_solutes)
      {
        const unsigned int k   = bcs.solute_index(name);
        const auto        &sol = par.solutes.list[k];
        done.clear();
        for (const auto &cell : disc.dof_handler.active_cell_iterators())
          if (cell->is_locally_owned() && !disc.is_solid(cell))
            {
              double value = sol.initial;
              for (const auto &[id, v] : sol.initial_by_region)
                if (cell->material_id() == id)
                  value = v;
              const auto &cfe = cell->get_fe();
              dofs.resize(cfe.n_dofs_per_cell());
              cell->get_dof_indices(dofs);
              for (unsigned int i = 0; i < dofs.size(); ++i)
                if (disc.owned.is_element(dofs[i]) && done.insert(dofs[i]).second)
                  {
                    const unsigned int c = cfe.system_to_component_index(i).first;
                    if (c == dim + 1 + k)
                      solution[dofs[i]] = value;
                    else if (c == dim)
                      // Written, not added: mixing add and set on a Trilinos vector makes a
                      // rank assemble (collectively) when the mode switches: a deadlock.
                      solution[dofs[i]] =
                        double(solution[dofs[i]]) - material.transport().R_theta_Phi * value;
                  }
            }
      }
    solution.compress(VectorOperation::insert);
    solution_ghosted = solution;
    // The storage terms of the new state: the step after it sees no jump.
    commit_history();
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
    assembler.assemble(with_matrix, state, rhs, true, step_data, &jacobian);
  }



  template <int dim>
  void
  MixtureProblem<dim>::solve(Vector &rhs, Vector &update)
  {
    try
      {
        linear_solver.solve(jacobian, update, rhs);
      }
    catch (const dealii::ExceptionBase &e)
      {
        // A singular or failed factorisation: the step is cut like any other failure.
        throw PhysicsError("the linear solver failed: " + exception_summary(e.what()));
      }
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
    if (!par.output.directory.empty())
      {
        // Rank 0 makes the folder; every rank learns whether it could, so that a failure
        // ends all of them with the same message (and none waits in a barrier).
        std::string failure;
        if (root)
          try
            {
              make_directory(par.output.directory);
              write_atomically(par.output.directory + "/parameters.prm", prm_text);
              // A restart continues the log; a new run starts it, and the checkpoints of an
              // earlier run in the folder would only mislead a later --resume.
              if (!restart)
                {
                  std::error_code ec;
                  std::filesystem::remove_all(par.output.directory + "/checkpoints", ec);
                }
              log.open(par.output.directory + "/log.txt",
                       restart ? std::ios::app : std::ios::trunc);
              if (!log)
                throw InputError("Output/Directory (or -o): cannot write '" + par.output.directory +
                                 "/log.txt'");
            }
          catch (const std::exception &e)
            {
              failure = e.what();
            }
        failure = Utilities::MPI::broadcast(mpi, failure, 0);
        if (!failure.empty())
          throw InputError(failure);
      }
    log_line("thrombosim: " + std::string(par.axisymmetric ? "axisymmetric" : "3d") + ", " +
             std::to_string(summary.n_cells) + " cells, " + std::to_string(summary.n_dofs) +
             " dofs, volume " + scientific(summary.reference_volume) + " mm^3, " +
             std::to_string(Utilities::MPI::n_mpi_processes(mpi)) + " rank(s) x " +
             std::to_string(MultithreadInfo::n_threads()) + " thread(s)");

    const TimeStepper::Settings ts = run_time_settings(par, curves);
    TimeStepper                 stepper(ts);

    step_data.dt = ts.initial_step;
    set_time(ts.start_time);
    step_data.reaction_dt = 0.;
    solution_ghosted      = solution;
    // The stages, in order: each starts when the time reaches its start.
    std::size_t next_stage   = 0;
    double      stage_start  = ts.start_time;
    const auto  start_stages = [&]() {
      while (next_stage < par.stages.size() &&
             step_data.time >= stage_start - 1e-12 * std::max(1., std::abs(stage_start)))
        {
          start_stage(par.stages[next_stage]);
          stage_start += par.stages[next_stage].duration;
          ++next_stage;
        }
    };
    unsigned int step = 0, cuts = 0;
    unsigned int vtu_step = 0; // the step of the last VTU output

    // Checkpoints: the state after a converged step (doc/running.md).
    double     last_checkpoint = 0.;
    const auto checkpoint      = [&](const std::string &why) {
      last_checkpoint = timer.wall_time();
      if (par.output.directory.empty())
        return;
      RunState rs;
      rs.step        = step;
      rs.cuts        = cuts;
      rs.next_stage  = next_stage;
      rs.stage_start = stage_start;
      rs.stepper     = stepper.state();
      rs.newton      = newton.scales();
      rs.summary     = summary;
      rs.pvd_records = writer.records();
      checkpoints->write(par.output.directory, rs, solution);
      if (log.is_open())
        log << "checkpoint after step " << step << " at t = " << step_data.time << " (" << why
            << ")\n";
    };
    const auto write_vtu = [&]() {
      writer.write(step, solution_ghosted, step_data);
      vtu_step = step;
    };

    bool restarted = false;
    if (restart)
      {
        RunState                 rs;
        std::vector<std::string> messages;
        restarted = checkpoints->read(restart_directory, force_restart, rs, solution, messages);
        for (const std::string &m : messages)
          log_line(m);
        if (!restarted && !restart_if_any)
          throw InputError("--restart: " + restart_directory +
                           " holds no checkpoint (no checkpoints/step-* folder)");
        if (restarted)
          {
            step        = rs.step;
            cuts        = rs.cuts;
            next_stage  = rs.next_stage;
            stage_start = rs.stage_start;
            stepper.restore(rs.stepper);
            newton.restore(rs.newton);
            summary.steps                   = rs.summary.steps;
            summary.failed_steps            = rs.summary.failed_steps;
            summary.newton_iterations       = rs.summary.newton_iterations;
            summary.probes                  = rs.summary.probes;
            summary.boundaries              = rs.summary.boundaries;
            summary.amounts                 = rs.summary.amounts;
            summary.newton                  = rs.summary.newton;
            summary.direction_tables        = rs.summary.direction_tables;
            summary.max_generations         = rs.summary.max_generations;
            summary.history_bytes_per_point = rs.summary.history_bytes_per_point;
            writer.restore_records(rs.pvd_records);
            vtu_step         = step;
            solution_ghosted = solution;
            set_time(stepper.time());
          }
      }
    if (!restarted)
      {
        start_stages();
        reports->record(solution, solution_ghosted, step_data);
        write_vtu();
      }

    check_step_count(ts);
    const unsigned int first_step = step;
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
          log << "step " << step + 1 << ": t = " << time << " dt = " << dt << '\n';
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
            ++step;
            cuts      = 0;
            converged = true;
            summary.newton_iterations += its;
            summary.newton.push_back(hist);
            // before the commit: the reactions need the old state
            reports->record(solution, solution_ghosted, step_data);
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
            ++cuts;
            solution         = saved;
            solution_ghosted = solution;
            set_time(t_old);
            log_line("step failed at t = " + scientific(t_old + dt) + " (dt = " + scientific(dt) +
                     "): " + e.what() + "; cutting the step");
            if (cuts == 3)
              log_line(
                "  3 cuts in a row have not helped: a failure that does not go away with a "
                "smaller step comes from a load applied at once (ramp it with a load curve, or a "
                "stage), too few Newton iterations (Newton/Max iterations = " +
                std::to_string(par.newton.max_iterations) +
                ") or an inadmissible target (a prescribed state the material cannot take)");
            if (!stepper.reject())
              {
                // The last converged state stays: its checkpoint, and its VTU if not written.
                checkpoint("the run cannot go on");
                if (vtu_step != step && par.output.vtu)
                  write_vtu();
                throw PhysicsError(
                  "cannot continue at t = " + scientific(t_old) + ": " + e.what() +
                  " even with the minimum step " + scientific(par.time.min_step) +
                  " s; the outputs and the checkpoint hold the last converged state (step " +
                  std::to_string(step) + ", t = " + scientific(t_old) + " s)");
              }
          }
        // Every rank takes the same decision: a signal may reach one rank only, the wall
        // clock is rank 0's.
        const bool by_steps =
          converged && par.checkpoint.every_steps > 0 && step % par.checkpoint.every_steps == 0;
        const bool by_must = converged && par.checkpoint.must_points && stepper.at_must_point();
        const unsigned int flags[2] = {static_cast<unsigned int>(pending_signal()),
                                       root && par.checkpoint.every_seconds > 0. &&
                                           timer.wall_time() - last_checkpoint >=
                                             par.checkpoint.every_seconds ?
                                         1u :
                                         0u};
        unsigned int       all[2];
        Utilities::MPI::max(ArrayView<const unsigned int>(flags, 2),
                            mpi,
                            ArrayView<unsigned int>(all, 2));
        if (all[0] != 0)
          {
            checkpoint("signal " + std::to_string(all[0]));
            if (vtu_step != step && par.output.vtu)
              write_vtu();
            end_progress();
            const std::string where = par.output.directory.empty() ?
                                        std::string("no output directory: no checkpoint") :
                                        "checkpoint in " + par.output.directory + "/checkpoints";
            log_line("stopped by signal " + std::to_string(all[0]) + " after step " +
                     std::to_string(step) + " at t = " + scientific(step_data.time) + " s (" +
                     where + ")");
            throw Interrupted("stopped by signal " + std::to_string(all[0]) + " after step " +
                              std::to_string(step) + " at t = " + scientific(step_data.time) +
                              " s (" + where + "); continue with the same command and --resume");
          }
        if (!stepper.finished() && (by_steps || by_must || (converged && all[1] != 0)))
          checkpoint(by_steps ? "Checkpoint/Every steps" :
                     by_must  ? "Checkpoint/At must points" :
                                "Checkpoint/Every seconds");
      }
    summary.steps        = step;
    summary.wall_seconds = timer.wall_time();
    end_progress();
    log_line("done: " + std::to_string(step) + " steps, " +
             std::to_string(summary.newton_iterations) + " Newton iterations, " +
             std::to_string(summary.failed_steps) + " failed steps, " +
             scientific(summary.wall_seconds) + " s");
    return summary;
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
  jacobian_error(const RunOptions &options, const unsigned int steps, const double perturbation)
  {
    ParameterHandler prm;
    Parameters       par = read_parameters(prm, options.input, options.is_text, options.overrides);
    par.output.directory = "";
    if (par.axisymmetric)
      {
        MixtureProblem<2> problem(par, true, "");
        problem.setup();
        return problem.jacobian_error(steps, perturbation);
      }
    MixtureProblem<3> problem(par, true, "");
    problem.setup();
    return problem.jacobian_error(steps, perturbation);
  }
} // namespace thrombosim
