#pragma once

/**
 * @file
 * The reactive fibre matrix of the thrombus: the rate laws of rate_laws.h coupled to the fibre
 * stresses of fibre_family.h at a quadrature point (MODEL.md sections 3, 4).
 *
 * Per microsphere direction beta, with IV = C : N(x)N, integer gamma >= 0:
 *
 *   fibrin degradation  d rho^f/dt = -k0^f IV^gamma c^pl rho^f,
 *   collagen deposition d rho^c/dt = (J - phi_s) M^c k0^c IV^gamma c^fb (1 - rho^c / rho0^c),
 *
 * integrated over a step with IV, J, phi_s and c at the end of the step, by the exact
 * solution of the linear ODE with coefficients frozen there:
 *
 *   rho^f_{n+1} = rho^f_n exp(-k0^f IV^gamma c^pl dt),
 *   rho^c_{n+1} = rho0^c - (rho0^c - rho^c_n) exp(-a dt),
 *   a = (J - phi_s) M^c k0^c IV^gamma c^fb / rho0^c.
 *
 * (Or, with ReactiveFibreParameters::theta < 1, each coefficient the weighted mean of its
 * values at t_{n+1} and at t_n: rate_laws.h. The t_n values are kept in the history.)
 *
 * The referential solid volume fraction phi_s = phi_s0 + sum_xi (rho^xi - rho^xi(0)) / rho_T^xi
 * (rho^xi = sum_beta w^beta rho^{xi,beta}) is written incrementally,
 *
 *   g(phi) = phi - phi_n - sum_beta w^beta [(rho^f_{n+1} - rho^f_n) / rho_T^f
 *                                         + (rho^c_{n+1}(phi) - rho^c_n) / rho_T^c] = 0,
 *
 * and is implicit in the collagen update. g is increasing (g' >= 1) and convex, so the scalar
 * Newton solve is unique and robust; its sensitivities follow from implicit differentiation,
 * dphi/dq = -g_q / g_phi. rho_T = infinity (volume effect off) makes phi = phi_n.
 *
 * Concentrations enter the rates as max(c, 0): slightly negative nodal values from the
 * transport solve must not reverse a reaction.
 */

#include <deal.II/base/symmetric_tensor.h>

#include <thrombosim/base/exceptions.h>
#include <thrombosim/materials/fibre_family.h>
#include <thrombosim/materials/microsphere.h>
#include <thrombosim/materials/neo_hookean.h>
#include <thrombosim/materials/rate_laws.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>
#include <type_traits>

namespace thrombosim::materials
{
  /** The committed state at t_n of one quadrature point: both histories and phi_r^s. */
  struct ReactiveFibreHistory
  {
    FibreFamilyHistory fibrin;
    FibreFamilyHistory collagen;
    /** Referential solid volume fraction phi_r^s at t_n. */
    double phi_s = 0.;
    /** The rate coefficients at t_n per direction (rate_laws.h), for theta < 1 (1/s). */
    std::array<double, n_microsphere_directions> fibrin_rate{};
    std::array<double, n_microsphere_directions> collagen_rate{};

    HistoryMemory
    memory() const
    {
      HistoryMemory m = fibrin.memory();
      m += collagen.memory();
      m.bytes += sizeof(*this) - 2 * sizeof(FibreFamilyHistory);
      return m;
    }
  };

  /**
   * The end-of-step values of the latest evaluation (fixed size, no allocation during
   * Newton). commit() turns them into history.
   */
  struct ReactiveFibreTrial
  {
    std::array<double, n_microsphere_directions> IV{};
    std::array<double, n_microsphere_directions> fibrin_factor{};
    std::array<double, n_microsphere_directions> collagen_deposited{};
    std::array<double, n_microsphere_directions> rho_f{};
    std::array<double, n_microsphere_directions> rho_c{};
    std::array<double, n_microsphere_directions> fibrin_rate{};
    std::array<double, n_microsphere_directions> collagen_rate{};
    double                                       phi_s = 0.;
    bool                                         valid = false;
  };

  /**
   * Everything a quadrature point of the thrombus stores, ready for
   * dealii::CellDataStorage<cell_iterator, ReactiveFibrePointState>: the committed history
   * @p old (t_n) and the @p trial values written by each evaluation at t_{n+1}. A failed
   * or repeated Newton iteration simply overwrites trial; old changes only in commit().
   */
  struct ReactiveFibrePointState
  {
    ReactiveFibreHistory old;
    ReactiveFibreTrial   trial;

    /** The memory-per-point report (the trial block is included in bytes). */
    HistoryMemory
    memory() const
    {
      HistoryMemory m = old.memory();
      m.bytes += sizeof(trial);
      return m;
    }
  };

  /** Local reaction quantities at t_{n+1} and their sensitivities, for the global Jacobian. */
  template <typename Number>
  struct ReactionResponse
  {
    /** phi_r^s at t_{n+1}. */
    Number                        phi_s = Number(0.);
    SymmetricTensor<2, 3, Number> dphi_s_dC;
    Number                        dphi_s_dc_pl = Number(0.);
    Number                        dphi_s_dc_fb = Number(0.);
    /** dS/dc of the total fibre stress (the C-derivative is in StressResponse::CC). */
    SymmetricTensor<2, 3, Number> dS_dc_pl;
    SymmetricTensor<2, 3, Number> dS_dc_fb;
    /** Total apparent densities sum_beta w^beta rho^beta at t_{n+1}. */
    Number rho_f = Number(0.);
    Number rho_c = Number(0.);
  };



  /**
   * Fibrin and collagen of the thrombus with their kinetics: the end-of-step fibre stress as a
   * function of (C, c^pl, c^fb) at t_{n+1}, given the history at t_n.
   *
   * Trial state: the fibrin generations of direction beta scaled by factor^beta, the collagen
   * history unchanged plus, per direction, a new generation of mass
   * Delta rho^beta = rho^{c,beta}_{n+1} - rho^{c,beta}_n at IV_g = IV^beta_{n+1}, which
   * contributes S = (Delta rho/rho_0^c) 2 lambda_p^2 Wbar'(lambda_p^2)/IV M. The new generation
   * stays separate during Newton; history compression happens only in commit(), so the
   * residual and the consistent tangent describe the same function.
   *
   * CC returned = 2 dS/dC in total, through the stretch of the fibres and through the
   * dependence of the end-of-step masses (and of the new generation's IV_g) on C, J and
   * phi_s(C): the per-direction part sum_beta c^beta MM^beta, plus T1 (x) C^-1 and
   * T2 (x) dphi_s/dC. It lacks the major symmetry whenever reactions are active.
   *
   * Use, per quadrature point of the thrombus (state in CellDataStorage):
   * @code
   *   matrix.initialize(state);                                   // once, at t = 0
   *   // every Newton iteration of a step t_n -> t_n + dt:
   *   StressResponse<double> r;  ground.add(C, r);  add_active_stress(C, T_a, r);
   *   ReactionResponse<double> out;
   *   matrix.evaluate(C, c_pl, c_fb, dt, state.old, r, out, &state.trial);
   *   // after convergence, at every point:
   *   matrix.commit(state);
   * @endcode
   * dt = 0 switches the reactions off (load steps before day 0). The mixture-volume source
   * sum_xi rho_hat^xi / rho_T^xi of the backward Euler step is (out.phi_s - old.phi_s)/dt.
   * The sphere rule is not copied and must outlive the object.
   */
  class ReactiveFibreMatrix final
  {
  public:
    explicit ReactiveFibreMatrix(const ReactiveFibreParameters &parameters,
                                 const SphereRule              &rule = microsphere_rule())
      : prm(parameters)
      , fibrin_family(parameters.fibrin, rule)
      , collagen_family(parameters.collagen, rule)
    {
      if (!(prm.rho_T_f > 0. && prm.rho_T_c > 0. && prm.phi_s0 >= 0. && prm.phi_s0 < 1. &&
            prm.fibrin_kinetics.k0 >= 0. && prm.collagen_kinetics.k0 >= 0. &&
            prm.collagen_kinetics.M > 0. && prm.theta >= 0. && prm.theta <= 1.))
        {
          std::ostringstream msg;
          msg << "Reactive fibre parameters out of range (rho_T^f = " << prm.rho_T_f
              << ", rho_T^c = " << prm.rho_T_c << " ug/mm^3, phi_s0 = " << prm.phi_s0
              << ", k0^f = " << prm.fibrin_kinetics.k0 << ", k0^c = " << prm.collagen_kinetics.k0
              << ", M^c = " << prm.collagen_kinetics.M << ", theta = " << prm.theta
              << "): allowed are rho_T > 0 (inf allowed), 0 <= phi_s0 < 1, k0 >= 0, M > 0, "
                 "0 <= theta <= 1.";
          throw InputError(msg.str());
        }
    }

    /**
     * Initial state: isotropic fibrin rho_0^f with IV_g = 1, the initial collagen, phi_s0, and
     * the rate coefficients of the reference configuration (C = I) at the initial
     * concentrations @p c_pl and @p c_fb (the first step's t_n values when theta < 1).
     */
    void
    initialize(ReactiveFibrePointState &state, const double c_pl = 0., const double c_fb = 0.) const
    {
      state.old.fibrin.initialize_isotropic(prm.fibrin.rho0, 1.);
      if (prm.rho_c_initial > 0.)
        state.old.collagen.initialize_isotropic(prm.rho_c_initial,
                                                prm.collagen.lambda_p * prm.collagen.lambda_p);
      else
        {
          for (auto &list : state.old.collagen.generations)
            list.clear();
          state.old.collagen.rho.fill(0.);
        }
      state.old.phi_s = prm.phi_s0;
      state.old.fibrin_rate.fill(fibrin_rate_coefficient(prm.fibrin_kinetics, 1., c_pl));
      state.old.collagen_rate.fill(collagen_rate_coefficient(
        prm.collagen_kinetics, prm.collagen.rho0, 1. - prm.phi_s0, 1., c_fb));
      state.trial       = ReactiveFibreTrial();
      state.trial.phi_s = prm.phi_s0;
    }

    /**
     * Adds W, S and the total CC of both fibre families at the end of a step of length @p dt
     * (dt = 0: reactions off) to @p r, fills @p out, and, if @p trial is given, stores the
     * end-of-step values there for commit(). Throws PhysicsError if J <= phi_s.
     */
    template <typename Number>
    void
    evaluate(const SymmetricTensor<2, 3, Number> &C,
             const Number                        &c_pl,
             const Number                        &c_fb,
             const double                         dt,
             const ReactiveFibreHistory          &old,
             StressResponse<Number>              &r,
             ReactionResponse<Number>            &out,
             ReactiveFibreTrial                  *trial = nullptr) const;

    /** Applies the trial values to the history (degradation, deposition with merging). */
    void
    commit(ReactiveFibrePointState &state) const
    {
      Assert(state.trial.valid, dealii::ExcMessage("commit() without a trial evaluation."));
      if (!state.trial.valid) // never apply a stale or default (all-zero) trial block
        return;
      for (unsigned int b = 0; b < n_microsphere_directions; ++b)
        {
          state.old.fibrin.scale(b, state.trial.fibrin_factor[b]);
          state.old.collagen.deposit(b,
                                     state.trial.collagen_deposited[b],
                                     state.trial.IV[b],
                                     prm.collagen.merge_tolerance);
        }
      state.old.phi_s         = state.trial.phi_s;
      state.old.fibrin_rate   = state.trial.fibrin_rate;
      state.old.collagen_rate = state.trial.collagen_rate;
      state.trial.valid       = false;
    }

    const ReactiveFibreParameters &
    parameters() const
    {
      return prm;
    }

    const FibreFamily &
    fibrin() const
    {
      return fibrin_family;
    }

    const FibreFamily &
    collagen() const
    {
      return collagen_family;
    }

    /**
     * The local solve g(phi) = 0 in doubles (see file doc), with a_beta dt = (J - phi) A_beta
     * dt + x0_beta (x0: the part of a step's exponent fixed at t_n; none if null). Exposed for
     * tests.
     */
    double
    solve_phi_s(const double                                        phi_n,
                const double                                        fibrin_volume_change,
                const std::array<double, n_microsphere_directions> &A,
                const std::array<double, n_microsphere_directions> &gap,
                const double                                        J,
                const double                                        dt,
                const std::array<double, n_microsphere_directions> *x0 = nullptr) const
    {
      const double inv_rho_T = 1. / prm.rho_T_c;
      double       phi       = phi_n + fibrin_volume_change;
      if (inv_rho_T == 0. || dt == 0.)
        return phi;
      const SphereRule &rule = fibrin_family.sphere_rule();
      for (unsigned int it = 0; it < 50; ++it)
        {
          double g  = phi - phi_n - fibrin_volume_change;
          double dg = 1.;
          for (unsigned int b = 0; b < n_microsphere_directions; ++b)
            {
              const double x = (J - phi) * A[b] * dt + (x0 != nullptr ? (*x0)[b] : 0.);
              g -= rule.weights[b] * inv_rho_T * gap[b] * x * internal::exprel(-x);
              dg += rule.weights[b] * inv_rho_T * gap[b] * A[b] * dt * std::exp(-x);
            }
          const double dphi = -g / dg;
          phi += dphi;
          if (!std::isfinite(phi))
            break;
          if (std::abs(dphi) <= 1e-15 * std::max(1., std::abs(phi)))
            return phi;
        }
      std::ostringstream msg;
      msg << "The local solve for phi_s did not converge (J = " << J << ", phi_n = " << phi_n
          << ", dt = " << dt << " s).";
      throw PhysicsError(msg.str());
    }

  private:
    ReactiveFibreParameters prm;
    FibreFamily             fibrin_family;
    FibreFamily             collagen_family;
  };



  template <typename Number>
  void
  ReactiveFibreMatrix::evaluate(const SymmetricTensor<2, 3, Number> &C,
                                const Number                        &c_pl,
                                const Number                        &c_fb,
                                const double                         dt,
                                const ReactiveFibreHistory          &old,
                                StressResponse<Number>              &r,
                                ReactionResponse<Number>            &out,
                                ReactiveFibreTrial                  *trial) const
  {
    using internal::scalar_value;
    constexpr unsigned int n           = n_microsphere_directions;
    const SphereRule      &rule        = fibrin_family.sphere_rule();
    const double           inv_rho_T_f = 1. / prm.rho_T_f;
    const double           inv_rho_T_c = 1. / prm.rho_T_c;
    const double           rho0_c      = prm.collagen.rho0;

    const Number                        J     = std::sqrt(dealii::determinant(C));
    const SymmetricTensor<2, 3, Number> C_inv = dealii::invert(C);

    // Fibrin does not depend on phi_s: explicit. Collect the data of the phi_s solve.
    std::array<Number, n>             IV;
    std::array<FibrinStep<Number>, n> fs;
    std::array<double, n>             A, gap, x0;
    const double                      theta                = prm.theta;
    double                            fibrin_volume_change = 0.;
    const double                      c_fb_value           = std::max(scalar_value(c_fb), 0.);
    const double B = prm.collagen_kinetics.M * prm.collagen_kinetics.k0 / rho0_c;
    for (unsigned int b = 0; b < n; ++b)
      {
        IV[b] = internal::contract(C, rule.M[b]);
        fs[b] =
          fibrin_degradation_step(prm.fibrin_kinetics, IV[b], c_pl, dt, theta, old.fibrin_rate[b]);
        fibrin_volume_change +=
          rule.weights[b] * inv_rho_T_f * old.fibrin.rho[b] * (scalar_value(fs[b].factor) - 1.);
        A[b] =
          theta * B * internal::ipow(scalar_value(IV[b]), prm.collagen_kinetics.gamma) * c_fb_value;
        x0[b]  = (1. - theta) * old.collagen_rate[b] * dt;
        gap[b] = rho0_c - old.collagen.rho[b];
      }

    const double J_value = scalar_value(J);
    const double phi_star =
      solve_phi_s(old.phi_s, fibrin_volume_change, A, gap, J_value, dt, theta < 1. ? &x0 : nullptr);
    if (!(J_value - phi_star > 0.))
      {
        std::ostringstream msg;
        msg << "Inadmissible state: J = " << J_value << " <= phi_s = " << phi_star
            << " (the pores would close).";
        throw PhysicsError(msg.str());
      }

    // With a differentiable number type, one Newton step in that type from the converged
    // double solution carries the implicit-function derivatives -g_q / g_phi.
    Number phi_s = Number(phi_star);
    if constexpr (!std::is_same_v<Number, double>)
      {
        Number g     = Number(phi_star - old.phi_s);
        Number g_phi = Number(1.);
        for (unsigned int b = 0; b < n; ++b)
          {
            const CollagenStep<Number> s = collagen_deposition_step(prm.collagen_kinetics,
                                                                    rho0_c,
                                                                    old.collagen.rho[b],
                                                                    IV[b],
                                                                    J,
                                                                    Number(phi_star),
                                                                    c_fb,
                                                                    dt,
                                                                    theta,
                                                                    old.collagen_rate[b]);
            const double               w = rule.weights[b];
            g -= (w * inv_rho_T_f * old.fibrin.rho[b]) * (fs[b].factor - 1.) +
                 (w * inv_rho_T_c) * s.deposited;
            g_phi -= (w * inv_rho_T_c) * s.drho_dphi_s;
          }
        phi_s = phi_s - g / g_phi;
      }

    std::array<CollagenStep<Number>, n> cs;
    for (unsigned int b = 0; b < n; ++b)
      cs[b] = collagen_deposition_step(prm.collagen_kinetics,
                                       rho0_c,
                                       old.collagen.rho[b],
                                       IV[b],
                                       J,
                                       phi_s,
                                       c_fb,
                                       dt,
                                       theta,
                                       old.collagen_rate[b]);

    // Implicit differentiation of g(phi; C, c) = 0.
    Number                        g_phi = Number(1.), g_J = Number(0.);
    Number                        g_c_pl = Number(0.), g_c_fb = Number(0.);
    SymmetricTensor<2, 3, Number> g_C;
    for (unsigned int b = 0; b < n; ++b)
      {
        const double w = rule.weights[b];
        internal::add_scaled(g_C,
                             Number(-(w * inv_rho_T_f * old.fibrin.rho[b]) * fs[b].dfactor_dIV -
                                    (w * inv_rho_T_c) * cs[b].drho_dIV),
                             rule.M[b]);
        g_J -= (w * inv_rho_T_c) * cs[b].drho_dJ;
        g_phi -= (w * inv_rho_T_c) * cs[b].drho_dphi_s;
        g_c_pl -= (w * inv_rho_T_f * old.fibrin.rho[b]) * fs[b].dfactor_dc_pl;
        g_c_fb -= (w * inv_rho_T_c) * cs[b].drho_dc_fb;
      }
    g_C += Number(0.5 * g_J * J) * C_inv; // dJ/dC = J C^-1 / 2

    out.phi_s        = phi_s;
    out.dphi_s_dC    = Number(-1. / g_phi) * g_C;
    out.dphi_s_dc_pl = -g_c_pl / g_phi;
    out.dphi_s_dc_fb = -g_c_fb / g_phi;
    out.rho_f        = Number(0.);
    out.rho_c        = Number(0.);

    // Stress: one scalar per direction for M and for MM, then the outer products.
    const FungValues<double> dep = collagen_family.deposition_values();
    const double             lp2 = prm.collagen.lambda_p * prm.collagen.lambda_p;
    const double             K   = 2. * lp2 * dep.dW / rho0_c;
    const double             K_W = dep.W / rho0_c;

    SymmetricTensor<2, 3, Number> T1, T2, dS_dc_pl, dS_dc_fb;
    for (unsigned int b = 0; b < n; ++b)
      {
        const double                             w = rule.weights[b];
        const FibreFamily::DirectionSums<Number> df =
          fibrin_family.direction_sums(old.fibrin.generations[b], IV[b]);
        const FibreFamily::DirectionSums<Number> dc =
          collagen_family.direction_sums(old.collagen.generations[b], IV[b]);
        const Number &factor = fs[b].factor;
        const Number &m      = cs[b].deposited;
        const Number  K_IV   = K / IV[b];

        r.W += w * (factor * df.W + dc.W + K_W * m);
        const Number s_b = w * (factor * df.s1 + dc.s1 + K_IV * m);
        const Number c_b = w * (factor * df.s2 + 2. * df.s1 * fs[b].dfactor_dIV + dc.s2 +
                                2. * K_IV * (cs[b].drho_dIV - m / IV[b]));
        internal::add_scaled(r.S, s_b, rule.M[b]);
        internal::add_scaled(r.CC, c_b, rule.MM[b]);

        internal::add_scaled(T1, Number(w * K_IV * cs[b].drho_dJ * J), rule.M[b]);
        internal::add_scaled(T2, Number(2. * w * K_IV * cs[b].drho_dphi_s), rule.M[b]);
        internal::add_scaled(dS_dc_pl, Number(w * df.s1 * fs[b].dfactor_dc_pl), rule.M[b]);
        internal::add_scaled(dS_dc_fb, Number(w * K_IV * cs[b].drho_dc_fb), rule.M[b]);

        out.rho_f += (w * old.fibrin.rho[b]) * factor;
        out.rho_c += w * cs[b].rho;
      }
    internal::add_outer(r.CC, T1, C_inv);
    internal::add_outer(r.CC, T2, out.dphi_s_dC);
    out.dS_dc_pl = dS_dc_pl + Number(0.5 * out.dphi_s_dc_pl) * T2;
    out.dS_dc_fb = dS_dc_fb + Number(0.5 * out.dphi_s_dc_fb) * T2;

    if (trial != nullptr)
      {
        for (unsigned int b = 0; b < n; ++b)
          {
            trial->IV[b]                 = scalar_value(IV[b]);
            trial->fibrin_factor[b]      = scalar_value(fs[b].factor);
            trial->collagen_deposited[b] = scalar_value(cs[b].deposited);
            trial->rho_f[b]              = old.fibrin.rho[b] * trial->fibrin_factor[b];
            trial->rho_c[b]              = scalar_value(cs[b].rho);
            trial->fibrin_rate[b] =
              fibrin_rate_coefficient(prm.fibrin_kinetics, scalar_value(IV[b]), scalar_value(c_pl));
            trial->collagen_rate[b] = collagen_rate_coefficient(
              prm.collagen_kinetics, rho0_c, J_value - phi_star, scalar_value(IV[b]), c_fb_value);
          }
        trial->phi_s = scalar_value(phi_s);
        trial->valid = true;
      }
  }
} // namespace thrombosim::materials
