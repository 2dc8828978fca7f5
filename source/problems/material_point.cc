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

#include "material_point_internal.h"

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
  } // namespace



  namespace point_internal
  {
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
  } // namespace point_internal



  PointSummary
  run_material_point(const RunOptions &options)
  {
    dealii::ParameterHandler prm;
    Parameters par = read_parameters(prm, options.input, options.is_text, options.overrides);
    if (!options.output_directory.empty())
      par.output.directory = options.output_directory;
    std::ostringstream text;
    prm.print_parameters(text, dealii::ParameterHandler::ShortPRM);
    point_internal::MaterialPointDriver driver(
      par, options.is_text ? std::string("parameter text") : options.input, options.quiet);
    return driver.run(text.str());
  }
} // namespace thrombosim
