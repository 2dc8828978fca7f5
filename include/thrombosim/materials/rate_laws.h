#pragma once

/**
 * @file
 * The rate laws of the thrombus reactions (MODEL.md section 4, the paper's eqs. 3 and 14), per
 * microsphere direction beta with IV = C : N(x)N and integer gamma >= 0:
 *
 *   fibrin degradation  d rho^f/dt = -k0^f IV^gamma c^pl rho^f,
 *   collagen deposition d rho^c/dt = (J - phi_s) M^c k0^c IV^gamma c^fb (1 - rho^c / rho0^c),
 *
 * as instantaneous rates and integrated over a step with IV, J, phi_s and c at the end of the
 * step, by the exact solution of the linear ODE with coefficients frozen there:
 *
 *   rho^f_{n+1} = rho^f_n exp(-k0^f IV^gamma c^pl dt),
 *   rho^c_{n+1} = rho0^c - (rho0^c - rho^c_n) exp(-a dt),
 *   a = (J - phi_s) M^c k0^c IV^gamma c^fb / rho0^c.
 *
 * That is the default (theta = 1). With 0 <= theta < 1 the coefficient of each ODE is the
 * weighted mean theta k_{n+1} + (1 - theta) k_n of its values at the two ends of the step
 * (theta = 1/2: the trapezoidal rule, `Thrombus/Reaction integration = trapezoidal`), k_n the
 * coefficient of the converged state at t_n (stored in the history). The update stays the exact
 * solution of the linear ODE, now for a coefficient linear in time: second order when the
 * coefficient varies within the step (a fibroblast front arriving), exact for any step when it
 * varies linearly, the same as theta = 1 when it does not vary. The derivatives with respect to
 * the end-of-step state are those of theta = 1 times theta.
 *
 * Concentrations enter the rates as max(c, 0): slightly negative nodal values from the
 * transport solve must not reverse a reaction.
 */

#include <thrombosim/materials/fibre_family.h>

#include <algorithm>
#include <cmath>

namespace thrombosim::materials
{
  /** tau^f = 1 / (k0^f c^pl), the paper's normalised time of degradation (s). */
  inline double
  fibrin_time_scale(const FibrinKinetics &k, const double c_pl)
  {
    return 1. / (k.k0 * c_pl);
  }

  /** tau^c = rho0^c / ((1 - phi_s0) M^c k0^c c^fb), at the reference state (s). */
  inline double
  collagen_time_scale(const CollagenKinetics &k,
                      const double            rho0,
                      const double            phi_s0,
                      const double            c_fb)
  {
    return rho0 / ((1. - phi_s0) * k.M * k.k0 * c_fb);
  }

  /** The fibrin ODE's coefficient k0^f IV^gamma max(c_pl, 0) (1/s) at one state. */
  inline double
  fibrin_rate_coefficient(const FibrinKinetics &k, const double IV, const double c_pl)
  {
    return k.k0 * internal::ipow(IV, k.gamma) * std::max(c_pl, 0.);
  }

  /**
   * The collagen ODE's coefficient a = pore M^c k0^c IV^gamma max(c_fb, 0) / rho0 (1/s) at one
   * state, pore = J - phi_r^s.
   */
  inline double
  collagen_rate_coefficient(const CollagenKinetics &k,
                            const double            rho0,
                            const double            pore,
                            const double            IV,
                            const double            c_fb)
  {
    return pore * k.M * k.k0 / rho0 * internal::ipow(IV, k.gamma) * std::max(c_fb, 0.);
  }

  /** One step of fibrin degradation in one direction: rho_{n+1} = factor rho_n. */
  template <typename Number>
  struct FibrinStep
  {
    Number factor        = Number(1.);
    Number dfactor_dIV   = Number(0.);
    Number dfactor_dc_pl = Number(0.);
  };

  /**
   * factor = exp(-(theta k0 IV^gamma max(c_pl, 0) + (1 - theta) k_n) dt) and its partial
   * derivatives; @p k_n is fibrin_rate_coefficient() at t_n (unused when theta = 1).
   */
  template <typename Number>
  FibrinStep<Number>
  fibrin_degradation_step(const FibrinKinetics &k,
                          const Number         &IV,
                          const Number         &c_pl,
                          const double          dt,
                          const double          theta = 1.,
                          const double          k_n   = 0.)
  {
    const bool   active = internal::scalar_value(c_pl) > 0.;
    const Number c      = active ? c_pl : Number(0.);
    const Number IVg    = internal::ipow(IV, k.gamma);
    const Number dIVg =
      (k.gamma == 0) ? Number(0.) : Number(double(k.gamma) * internal::ipow(IV, k.gamma - 1));
    const double tk = theta * k.k0 * dt;

    FibrinStep<Number> s;
    s.factor        = std::exp(-tk * IVg * c - (1. - theta) * k_n * dt);
    s.dfactor_dIV   = -tk * s.factor * dIVg * c;
    s.dfactor_dc_pl = active ? Number(-tk * s.factor * IVg) : Number(0.);
    return s;
  }

  /** One step of collagen deposition in one direction, with partial derivatives. */
  template <typename Number>
  struct CollagenStep
  {
    /** rho_{n+1} (ug/mm^3). */
    Number rho = Number(0.);
    /** rho_{n+1} - rho_n, computed without cancellation. */
    Number deposited   = Number(0.);
    Number drho_dIV    = Number(0.);
    Number drho_dJ     = Number(0.);
    Number drho_dphi_s = Number(0.);
    Number drho_dc_fb  = Number(0.);
  };

  /**
   * rho_{n+1} = rho0 - (rho0 - rho_n) exp(-(theta a + (1 - theta) a_n) dt),
   * a = (J - phi_s) M k0 IV^gamma max(c_fb, 0) / rho0, and its partial derivatives at fixed
   * rho_n. @p rho0 is the family's rho_0^c, @p a_n collagen_rate_coefficient() at t_n (unused
   * when theta = 1).
   */
  template <typename Number>
  CollagenStep<Number>
  collagen_deposition_step(const CollagenKinetics &k,
                           const double            rho0,
                           const double            rho_n,
                           const Number           &IV,
                           const Number           &J,
                           const Number           &phi_s,
                           const Number           &c_fb,
                           const double            dt,
                           const double            theta = 1.,
                           const double            a_n   = 0.)
  {
    const bool   active = internal::scalar_value(c_fb) > 0.;
    const Number c      = active ? c_fb : Number(0.);
    const double B      = theta * k.M * k.k0 / rho0;
    const Number IVg    = internal::ipow(IV, k.gamma);
    const Number dIVg =
      (k.gamma == 0) ? Number(0.) : Number(double(k.gamma) * internal::ipow(IV, k.gamma - 1));
    const Number pore = J - phi_s;
    const Number x    = (B * dt) * pore * IVg * c + (1. - theta) * a_n * dt; // mean a dt
    const double gap  = rho0 - rho_n;
    // dt drho/da = gap dt exp(-a dt)
    const Number drho_da = (gap * dt) * std::exp(-x);

    CollagenStep<Number> s;
    s.deposited   = gap * x * internal::exprel(Number(-x)); // gap (1 - e^-x)
    s.rho         = rho_n + s.deposited;
    s.drho_dIV    = drho_da * B * pore * dIVg * c;
    s.drho_dJ     = drho_da * B * IVg * c;
    s.drho_dphi_s = -s.drho_dJ;
    s.drho_dc_fb  = active ? Number(drho_da * B * pore * IVg) : Number(0.);
    return s;
  }

  /** The instantaneous fibrin rate d rho^{f,beta}/dt of a direction (MODEL.md section 4). */
  inline double
  fibrin_rate(const FibrinKinetics &k, const double IV, const double c_pl, const double rho_f)
  {
    return -k.k0 * internal::ipow(IV, k.gamma) * std::max(c_pl, 0.) * rho_f;
  }

  /** The instantaneous collagen rate d rho^{c,beta}/dt of a direction (MODEL.md section 4). */
  inline double
  collagen_rate(const CollagenKinetics &k,
                const double            rho0,
                const double            pore, // J - phi_r^s
                const double            IV,
                const double            c_fb,
                const double            rho_c)
  {
    return pore * k.M * k.k0 * internal::ipow(IV, k.gamma) * std::max(c_fb, 0.) *
           (1. - rho_c / rho0);
  }
} // namespace thrombosim::materials
