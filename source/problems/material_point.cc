/**
 * @file
 * The material-point driver (see material_point.h): one drained point of the thrombus under a
 * prescribed F(t), or a diagonal F with some stretches found from prescribed Cauchy normal
 * stresses, with the run's material (physics/mixture_material.h), the one the finite-element
 * problem evaluates.
 *
 * Per time step t_n -> t_{n+1} (the steps of the finite-element run, TimeStepper with the
 * load-curve breakpoints as must-points), with every evaluation of the step taken from the
 * same committed history at t_n:
 *
 *   S(F) = S^g(C) + S^a(C; T^a(t_{n+1})) + S^{f+c}(C, c^pl(t_{n+1}), c^fb(t_{n+1}), dt_r),
 *   sigma = J^-1 F S F^T,
 *
 * dt_r the part of the step after Thrombus/Reactions start. On a stress-controlled axis a of
 * a diagonal F, R_a = sigma_aa - f_a(t) value_a = 0 is solved by Newton's method with the
 * consistent tangent: with sigma_aa = lambda_a^2 S_aa / J, dJ/dlambda_b = J / lambda_b and
 * dS_aa/dlambda_b = (dS_aa/dC_bb) 2 lambda_b = CC_aabb lambda_b (CC = 2 dS/dC),
 *
 *   d sigma_aa / d lambda_b = (2 lambda_a S_aa delta_ab + lambda_a^2 CC_aabb lambda_b) / J
 *                             - sigma_aa / lambda_b.
 *
 * CC includes the dependence of the end-of-step fibre masses on C (it lacks the major
 * symmetry then); the Jacobian is used as it is, unsymmetric.
 */

#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/symmetric_tensor.h>
#include <deal.II/base/tensor.h>
#include <deal.II/base/timer.h>

#include <thrombosim/base/exceptions.h>
#include <thrombosim/base/load_curve.h>
#include <thrombosim/base/time_stepper.h>
#include <thrombosim/io/material_parameters.h>
#include <thrombosim/io/output_files.h>
#include <thrombosim/io/parameters.h>
#include <thrombosim/materials/fibre_family.h>
#include <thrombosim/materials/microsphere.h>
#include <thrombosim/materials/neo_hookean.h>
#include <thrombosim/materials/rate_laws.h>
#include <thrombosim/materials/reactive_fibres.h>
#include <thrombosim/physics/mixture_material.h>
#include <thrombosim/problems/material_point.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

namespace thrombosim
{
  namespace
  {
    using dealii::SymmetricTensor;
    using dealii::Tensor;
    namespace mat = materials;

    constexpr unsigned int n_dir = mat::n_microsphere_directions;

    /** Everything one evaluation of the point gives at a deformation gradient F. */
    struct PointResponse
    {
      Tensor<2, 3>                  F;
      SymmetricTensor<2, 3>         C;
      double                        J = 1.;
      mat::StressResponse<double>   r;
      mat::ReactionResponse<double> reaction;
      Tensor<2, 3>                  sigma;
    };

    /** The loads of one instant: concentrations, active tension, reaction step. */
    struct Loads
    {
      double c_pl     = 0.;
      double c_fb     = 0.;
      double T_a      = 0.;
      double dt_react = 0.;
    };

    std::string
    format_number(const double x)
    {
      std::ostringstream s;
      s << std::setprecision(6) << x;
      return s.str();
    }

    /** Solves the k x k system K x = b (k <= 3) by elimination with partial pivoting. */
    bool
    solve_small(std::array<std::array<double, 3>, 3> K,
                std::array<double, 3>                b,
                const unsigned int                   k,
                std::array<double, 3>               &x)
    {
      double scale = 0.;
      for (unsigned int i = 0; i < k; ++i)
        for (unsigned int j = 0; j < k; ++j)
          scale = std::max(scale, std::abs(K[i][j]));
      if (!(scale > 0.) || !std::isfinite(scale))
        return false;
      for (unsigned int c = 0; c < k; ++c)
        {
          unsigned int p = c;
          for (unsigned int i = c + 1; i < k; ++i)
            if (std::abs(K[i][c]) > std::abs(K[p][c]))
              p = i;
          if (!(std::abs(K[p][c]) > 1e-14 * scale))
            return false;
          std::swap(K[p], K[c]);
          std::swap(b[p], b[c]);
          for (unsigned int i = c + 1; i < k; ++i)
            {
              const double f = K[i][c] / K[c][c];
              for (unsigned int j = c; j < k; ++j)
                K[i][j] -= f * K[c][j];
              b[i] -= f * b[c];
            }
        }
      for (unsigned int c = k; c-- > 0;)
        {
          double s = b[c];
          for (unsigned int j = c + 1; j < k; ++j)
            s -= K[c][j] * x[j];
          x[c] = s / K[c][c];
        }
      return true;
    }

    /**
     * The driver. Owns the parameters, the load curves, the material (the same composition
     * as the finite-element problem's) and the one point state.
     */
    class MaterialPointDriver final
    {
    public:
      MaterialPointDriver(const Parameters &par, const std::string &where, const bool quiet);

      PointSummary
      run(const std::string &parameter_text);

    private:
      const Parameters               par;
      const std::string              where; // the input's name, for messages
      const bool                     quiet;
      LoadCurveRegistry              curves;
      const physics::MixtureMaterial material;
      mat::ReactiveFibreParameters   fibre_parameters;
      /** The reactive fibres of the material, or null. */
      const mat::ReactiveFibreMatrix *matrix = nullptr;
      mat::ReactiveFibrePointState    state;
      double                          c_pl_base = 0., c_fb_base = 0.;
      double                          tau_f = 0., tau_c = 0.;
      bool                            full_F = false;
      Tensor<2, 3>                    F_given;
      std::vector<unsigned int>       stress_axes;
      std::array<bool, 3>             stress_controlled{{false, false, false}};
      /** The current stretches (diagonal F); the stress-controlled ones are the guess. */
      std::array<double, 3> lambda{{1., 1., 1.}};
      PointSummary          summary;

      Loads
      loads(const double t, const double dt_react) const;

      /** Stretches of the stretch-controlled axes (diagonal F) at @p t. */
      void
      prescribe_stretches(const double t);

      PointResponse
      evaluate(const Tensor<2, 3> &F, const Loads &l, const bool store_trial);

      /** The equilibrium of the step ending at @p t: F and the stress, trial state stored. */
      PointResponse
      solve(const double t, const Loads &l);

      void
      set_up_tables();

      void
      record(const double t, const PointResponse &p, const Loads &l);

      /**
       * Writes parameters.prm and the heads of the CSV files (rank 0, unless the output
       * directory is empty); record() then appends each row as it is computed.
       */
      void
      open_files(const std::string &parameter_text);

      /** The CSV files in the order point, fibrin, collagen, fibrin_rate, collagen_rate. */
      std::vector<std::unique_ptr<AppendedFile>> files;
    };



    MaterialPointDriver::MaterialPointDriver(const Parameters  &par_in,
                                             const std::string &where_in,
                                             const bool         quiet_in)
      : par(par_in)
      , where(where_in)
      , quiet(quiet_in)
      , material(material_settings(par_in))
    {
      const auto input_error = [&](const std::string &what) {
        return InputError(where + ": " + what);
      };
      try
        {
          curves.parse(par.load_curves);
          add_stage_curves(par, curves);
        }
      catch (const InputError &e)
        {
          throw input_error(std::string("Load curves/Curves: ") + e.what());
        }
      const auto check_curve = [&](const std::string &name, const std::string &parameter) {
        if (!curves.has(name))
          throw input_error(parameter + ": load curve '" + name +
                            "' is not defined in 'Load curves/Curves'");
      };
      check_curve(par.thrombus.active_stress_curve, "Thrombus/Active stress curve");
      check_curve(par.point.plasmin_curve, "Point/Plasmin curve");
      check_curve(par.point.fibroblast_curve, "Point/Fibroblast curve");

      const char *axis_names[3] = {"x", "y", "z"};
      full_F                    = !par.point.deformation_gradient.empty();
      if (full_F)
        {
          check_curve(par.point.deformation_curve, "Point/Deformation curve");
          if (par.point.deformation_gradient.size() != 9)
            throw input_error("Point/Deformation gradient: needs 9 values (row-major)");
          for (unsigned int i = 0; i < 3; ++i)
            for (unsigned int j = 0; j < 3; ++j)
              F_given[i][j] = par.point.deformation_gradient[3 * i + j];
          const double J = dealii::determinant(F_given);
          if (!(J > par.material.phi_s0))
            throw input_error("Point/Deformation gradient: det F = " + format_number(J) +
                              " must exceed Material/Solid volume fraction = " +
                              format_number(par.material.phi_s0) + " (the pores would close)");
        }
      else
        {
          for (unsigned int a = 0; a < 3; ++a)
            {
              const std::string parameter = std::string("Point/Axis ") + axis_names[a];
              check_curve(par.point.curve[a], parameter);
              stress_controlled[a] = par.point.mode[a] == "stress";
              if (stress_controlled[a])
                stress_axes.push_back(a);
              else if (par.point.mode[a] != "stretch")
                throw input_error(parameter + ": mode '" + par.point.mode[a] +
                                  "' must be 'stretch' or 'stress'");
            }
          // The stretches of stress-controlled axes are determined: at the reference state the
          // ground substance's tangent on k such axes is lambda 1 1^T + 2 mu I, with
          // determinant (2 mu)^(k-1) (2 mu + k lambda) > 0, since Material/Ground substance/mu
          // is at least 1e-12 MPa by its range (parameter_declarations.cc).
        }

      const auto base_concentration = [&](const std::string &solute, const double constant) {
        if (solute.empty())
          return constant;
        for (const auto &s : par.solutes.list)
          if (s.name == solute)
            return s.initial;
        throw input_error("Thrombus: solute '" + solute + "' is not in Solutes/Names");
      };
      c_pl_base =
        base_concentration(par.thrombus.plasmin_solute, par.thrombus.plasmin_concentration);
      c_fb_base =
        base_concentration(par.thrombus.fibroblast_solute, par.thrombus.fibroblast_concentration);

      fibre_parameters                       = reactive_fibre_parameters(par);
      const mat::ReactiveFibreParameters &fp = fibre_parameters;
      if (c_pl_base > 0. && fp.fibrin_kinetics.k0 > 0.)
        tau_f = mat::fibrin_time_scale(fp.fibrin_kinetics, c_pl_base);
      if (c_fb_base > 0. && fp.collagen_kinetics.k0 > 0.)
        tau_c =
          mat::collagen_time_scale(fp.collagen_kinetics, fp.collagen.rho0, fp.phi_s0, c_fb_base);
      matrix = material.fibres();
      if (matrix)
        matrix->initialize(state);
    }



    Loads
    MaterialPointDriver::loads(const double t, const double dt_react) const
    {
      Loads l;
      l.c_pl = c_pl_base * curves.get(par.point.plasmin_curve).value(t);
      l.c_fb = c_fb_base * curves.get(par.point.fibroblast_curve).value(t);
      l.T_a  = par.thrombus.active_stress * curves.get(par.thrombus.active_stress_curve).value(t);
      l.dt_react = dt_react;
      return l;
    }



    void
    MaterialPointDriver::prescribe_stretches(const double t)
    {
      for (unsigned int a = 0; a < 3; ++a)
        if (!stress_controlled[a])
          lambda[a] = 1. + curves.get(par.point.curve[a]).value(t) * (par.point.value[a] - 1.);
    }



    PointResponse
    MaterialPointDriver::evaluate(const Tensor<2, 3> &F, const Loads &l, const bool store_trial)
    {
      PointResponse p;
      p.F = F;
      p.J = dealii::determinant(F);
      if (!(p.J > 0.) || !std::isfinite(p.J))
        throw PhysicsError("inadmissible deformation: det F = " + format_number(p.J));
      if (!matrix && !(p.J > par.material.phi_s0))
        throw PhysicsError("Inadmissible state: J = " + format_number(p.J) + " <= phi_s = " +
                           format_number(par.material.phi_s0) + " (the pores would close).");
      p.C = dealii::symmetrize(dealii::transpose(F) * F);
      material.solid_response(p.C,
                              l.c_pl,
                              l.c_fb,
                              l.dt_react,
                              l.T_a,
                              matrix ? &state : nullptr,
                              nullptr,
                              store_trial,
                              p.r,
                              p.reaction);
      p.sigma = (1. / p.J) * F * Tensor<2, 3>(p.r.S) * dealii::transpose(F);
      for (unsigned int i = 0; i < 3; ++i)
        for (unsigned int j = 0; j < 3; ++j)
          if (!std::isfinite(p.sigma[i][j]))
            throw PhysicsError("the stress is not finite at det F = " + format_number(p.J));
      return p;
    }



    PointResponse
    MaterialPointDriver::solve(const double t, const Loads &l)
    {
      if (full_F)
        {
          const double f = curves.get(par.point.deformation_curve).value(t);
          Tensor<2, 3> F = dealii::unit_symmetric_tensor<3>();
          F += f * (F_given - Tensor<2, 3>(dealii::unit_symmetric_tensor<3>()));
          return evaluate(F, l, true);
        }

      prescribe_stretches(t);
      const unsigned int    k = stress_axes.size();
      std::array<double, 3> target{};
      for (unsigned int i = 0; i < k; ++i)
        {
          const unsigned int a = stress_axes[i];
          target[i]            = par.point.value[a] * curves.get(par.point.curve[a]).value(t);
        }
      const auto diagonal = [](const std::array<double, 3> &s) {
        Tensor<2, 3> F;
        for (unsigned int a = 0; a < 3; ++a)
          F[a][a] = s[a];
        return F;
      };
      // |R|_inf and the scale it is converged against: the largest stress of the state (or
      // target), floored by the ground substance's stress at a strain of 1e-6 so that a state
      // that is stress-free everywhere converges too.
      const auto residual = [&](const PointResponse &p, std::array<double, 3> &R) {
        double norm = 0.;
        for (unsigned int i = 0; i < k; ++i)
          {
            const unsigned int a = stress_axes[i];
            R[i]                 = p.sigma[a][a] - target[i];
            norm                 = std::max(norm, std::abs(R[i]));
          }
        return norm;
      };
      const auto tolerance = [&](const PointResponse &p) {
        double scale = 1e-6 * (par.material.mu + par.material.lambda);
        for (unsigned int i = 0; i < k; ++i)
          scale = std::max(scale, std::abs(target[i]));
        for (unsigned int i = 0; i < 3; ++i)
          for (unsigned int j = 0; j < 3; ++j)
            scale = std::max(scale, std::abs(p.sigma[i][j]));
        return 1e-12 * scale;
      };

      PointResponse p = evaluate(diagonal(lambda), l, true);
      if (k == 0)
        return p;
      constexpr unsigned int max_iterations = 50;
      std::array<double, 3>  R{};
      double                 norm = residual(p, R);
      for (unsigned int it = 0; norm > tolerance(p); ++it)
        {
          if (it == max_iterations)
            throw PhysicsError("Point: Newton on the stress-controlled stretches did not "
                               "converge in " +
                               std::to_string(max_iterations) + " iterations at t = " +
                               format_number(t) + " s (residual " + format_number(norm) + " MPa)");
          std::array<std::array<double, 3>, 3> K{};
          for (unsigned int i = 0; i < k; ++i)
            for (unsigned int j = 0; j < k; ++j)
              {
                const unsigned int a = stress_axes[i], b = stress_axes[j];
                K[i][j] = (lambda[a] * lambda[a] * p.r.CC[a][a][b][b] * lambda[b] +
                           (a == b ? 2. * lambda[a] * p.r.S[a][a] : 0.)) /
                            p.J -
                          p.sigma[a][a] / lambda[b];
              }
          std::array<double, 3> minus_R{}, delta{};
          for (unsigned int i = 0; i < k; ++i)
            minus_R[i] = -R[i];
          if (!solve_small(K, minus_R, k, delta))
            throw PhysicsError("Point: the stress-controlled stretches are undetermined at t = " +
                               format_number(t) + " s (singular tangent)");
          double step = 0., size = 0.;
          for (unsigned int i = 0; i < k; ++i)
            {
              step = std::max(step, std::abs(delta[i]));
              size = std::max(size, std::abs(lambda[stress_axes[i]]));
            }
          // Backtracking on |R|: a stretch must stay positive and the state admissible. An
          // update at round-off level is taken whole and ends the iteration (the residual is
          // then as small as the arithmetic allows).
          const bool            round_off = step <= 1e-14 * size;
          bool                  accepted  = false;
          std::string           inadmissible;
          std::array<double, 3> trial_lambda;
          for (double alpha = 1.; alpha > 1e-6 && !accepted; alpha *= 0.5)
            {
              trial_lambda  = lambda;
              bool positive = true;
              for (unsigned int i = 0; i < k; ++i)
                {
                  trial_lambda[stress_axes[i]] += alpha * delta[i];
                  positive = positive && trial_lambda[stress_axes[i]] > 0.;
                }
              if (!positive)
                continue;
              try
                {
                  PointResponse         q = evaluate(diagonal(trial_lambda), l, true);
                  std::array<double, 3> Rq{};
                  const double          nq = residual(q, Rq);
                  if (round_off || nq < (1. - 1e-4 * alpha) * norm)
                    {
                      accepted = true;
                      lambda   = trial_lambda;
                      p        = q;
                      R        = Rq;
                      norm     = nq;
                    }
                }
              catch (const PhysicsError &e)
                {
                  // An inadmissible trial state: shorten the update.
                  inadmissible = e.what();
                }
            }
          if (!accepted)
            throw PhysicsError(
              "Point: the line search on the stress-controlled stretches failed at t = " +
              format_number(t) + " s (residual " + format_number(norm) + " MPa" +
              (inadmissible.empty() ? std::string() : "; last trial: " + inadmissible) + ")");
          if (round_off)
            break;
        }
      return p;
    }



    void
    MaterialPointDriver::set_up_tables()
    {
      summary.point.columns = {
        "time",     "t_over_tau_f", "t_over_tau_c", "lambda_x",    "lambda_y", "lambda_z",
        "J",        "sigma_xx",     "sigma_yy",     "sigma_zz",    "sigma_xy", "sigma_xz",
        "sigma_yz", "S_xx",         "S_yy",         "S_zz",        "rho_f",    "rho_c",
        "phi_s",    "c_pl",         "c_fb",         "generations", "bytes"};
      std::vector<std::string> columns{"time"};
      for (unsigned int b = 0; b < n_dir; ++b)
        {
          std::ostringstream s;
          s << 'd' << std::setw(2) << std::setfill('0') << b + 1;
          columns.push_back(s.str());
        }
      for (Table *t :
           {&summary.fibrin, &summary.collagen, &summary.fibrin_rate, &summary.collagen_rate})
        t->columns = columns;
    }



    void
    MaterialPointDriver::record(const double t, const PointResponse &p, const Loads &l)
    {
      const auto &rule = mat::microsphere_rule();
      const auto &prm  = fibre_parameters;
      // The history is committed: its densities are those of the end of the step.
      double rho_f = 0., rho_c = 0.;
      if (matrix)
        {
          rho_f = state.old.fibrin.total_density(rule);
          rho_c = state.old.collagen.total_density(rule);
        }
      const double             phi_s  = matrix ? state.old.phi_s : par.material.phi_s0;
      const mat::HistoryMemory memory = matrix ? state.old.collagen.memory() : mat::HistoryMemory();
      summary.point.rows.push_back({t,
                                    tau_f > 0. ? t / tau_f : 0.,
                                    tau_c > 0. ? t / tau_c : 0.,
                                    p.F[0][0],
                                    p.F[1][1],
                                    p.F[2][2],
                                    p.J,
                                    p.sigma[0][0],
                                    p.sigma[1][1],
                                    p.sigma[2][2],
                                    p.sigma[0][1],
                                    p.sigma[0][2],
                                    p.sigma[1][2],
                                    p.r.S[0][0],
                                    p.r.S[1][1],
                                    p.r.S[2][2],
                                    rho_f,
                                    rho_c,
                                    phi_s,
                                    l.c_pl,
                                    l.c_fb,
                                    double(memory.n_generations),
                                    double(matrix ? state.memory().bytes : 0)});

      // Instantaneous rates at the end-of-step state (MODEL.md section 4), with the rate
      // laws' max(c, 0); zero while the reactions are off.
      const bool          on = t > par.thrombus.reactions_start;
      std::vector<double> fibrin{t}, collagen{t}, fibrin_rate{t}, collagen_rate{t};
      for (unsigned int b = 0; b < n_dir; ++b)
        {
          const double rf = matrix ? state.old.fibrin.rho[b] : 0.;
          const double rc = matrix ? state.old.collagen.rho[b] : 0.;
          const double IV = mat::internal::contract(p.C, rule.M[b]);
          fibrin.push_back(rf);
          collagen.push_back(rc);
          double df = 0., dc = 0.;
          if (matrix && on)
            {
              df = mat::fibrin_rate(prm.fibrin_kinetics, IV, l.c_pl, rf);
              dc = mat::collagen_rate(
                prm.collagen_kinetics, prm.collagen.rho0, p.J - phi_s, IV, l.c_fb, rc);
            }
          fibrin_rate.push_back(df);
          collagen_rate.push_back(dc);
        }
      summary.fibrin.rows.push_back(fibrin);
      summary.collagen.rows.push_back(collagen);
      summary.fibrin_rate.rows.push_back(fibrin_rate);
      summary.collagen_rate.rows.push_back(collagen_rate);

      if (!files.empty())
        {
          const Table *tables[5] = {&summary.point,
                                    &summary.fibrin,
                                    &summary.collagen,
                                    &summary.fibrin_rate,
                                    &summary.collagen_rate};
          for (unsigned int i = 0; i < 5; ++i)
            {
              // The row as table_csv() writes it: one number format for every file.
              Table row;
              row.rows.push_back(tables[i]->rows.back());
              const std::string text = table_csv(row);
              files[i]->append(text.substr(text.find('\n') + 1));
            }
        }
    }



    void
    MaterialPointDriver::open_files(const std::string &parameter_text)
    {
      if (par.output.directory.empty() ||
          dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) != 0)
        return;
      namespace fs = std::filesystem;
      make_directory(par.output.directory);
      if (!parameter_text.empty())
        write_atomically(par.output.directory + "/parameters.prm", parameter_text);
      // A relative Output file is in the output directory, an absolute one where it says.
      const fs::path    file      = fs::path(par.point.output_file).is_absolute() ?
                                      fs::path(par.point.output_file) :
                                      fs::path(par.output.directory) / par.point.output_file;
      const std::string parameter = "Point/Output file";
      if (file.has_parent_path())
        make_directory(file.parent_path().string(), parameter);
      files.push_back(
        std::make_unique<AppendedFile>(file.string(), table_csv(summary.point), parameter));

      // point.csv -> point_fibrin.csv, ...
      std::string stem = file.string();
      if (stem.size() > 4 && stem.substr(stem.size() - 4) == ".csv")
        stem.resize(stem.size() - 4);
      for (const auto &[table, suffix] :
           {std::make_pair(&summary.fibrin, "_fibrin.csv"),
            std::make_pair(&summary.collagen, "_collagen.csv"),
            std::make_pair(&summary.fibrin_rate, "_fibrin_rate.csv"),
            std::make_pair(&summary.collagen_rate, "_collagen_rate.csv")})
        files.push_back(
          std::make_unique<AppendedFile>(stem + suffix, direction_table_csv(*table), parameter));
    }



    PointSummary
    MaterialPointDriver::run(const std::string &parameter_text)
    {
      dealii::Timer timer;
      set_up_tables();
      open_files(parameter_text);
      const bool progress = !quiet && par.output.progress &&
                            dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0;

      // The steps of a finite-element run of the same parameters.
      TimeStepper stepper(run_time_settings(par, curves));

      // The initial state: the loads of t = 0, reactions off.
      double time = stepper.time();
      {
        const Loads         l = loads(time, 0.);
        const PointResponse p = solve(time, l);
        record(time, p, l);
      }

      unsigned int next_tell = 1;
      try
        {
          while (!stepper.finished())
            {
              const double dt    = stepper.next_step();
              const double t_old = time;
              const double t_new = t_old + dt;
              // The part of the step after the reactions start.
              const double                dt_react = reaction_step(par, t_old, t_new);
              const Loads                 l        = loads(t_new, dt_react);
              const std::array<double, 3> saved    = lambda;
              try
                {
                  const PointResponse p = solve(t_new, l);
                  stepper.accept(1);
                  time = stepper.time();
                  if (matrix)
                    matrix->commit(state);
                  ++summary.steps;
                  record(time, p, l);
                }
              catch (const PhysicsError &e)
                {
                  lambda = saved;
                  if (!stepper.reject())
                    throw PhysicsError("cannot continue at t = " + format_number(t_old) +
                                       " s: " + e.what() + " even with the minimum step " +
                                       format_number(par.time.min_step) + " s");
                  continue;
                }
              while (progress && next_tell <= 10 &&
                     time >= 0.1 * next_tell * par.time.end_time * (1. - 1e-12))
                {
                  const std::size_t last = summary.point.rows.size() - 1;
                  std::cout << "point: " << std::setw(3) << 10 * next_tell
                            << " %  t = " << format_number(time) << " s  step " << summary.steps
                            << "  rho_f = " << format_number(summary.point.at(last, "rho_f"))
                            << "  rho_c = " << format_number(summary.point.at(last, "rho_c"))
                            << std::endl;
                  ++next_tell;
                }
            }
        }
      catch (const PhysicsError &)
        {
          // What was computed is in the files already (record() appends each row).
          throw;
        }
      if (matrix)
        summary.max_generations = state.old.collagen.memory().max_generations_per_direction;
      summary.wall_seconds = timer.wall_time();
      return summary;
    }
  } // namespace



  PointSummary
  run_material_point(const RunOptions &options)
  {
    dealii::ParameterHandler prm;
    Parameters par = read_parameters(prm, options.input, options.is_text, options.overrides);
    if (!options.output_directory.empty())
      par.output.directory = options.output_directory;
    std::ostringstream text;
    prm.print_parameters(text, dealii::ParameterHandler::ShortPRM);
    MaterialPointDriver driver(par,
                               options.is_text ? std::string("parameter text") : options.input,
                               options.quiet);
    return driver.run(text.str());
  }
} // namespace thrombosim
