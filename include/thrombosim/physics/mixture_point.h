#pragma once

/**
 * @file
 * The mixture's pressure, volume and transport terms at one quadrature point, as functions of
 * the point inputs x = (F, p-tilde, Grad p-tilde, c_i, Grad c_i), in referential (Total
 * Lagrangian) form. MODEL.md sections 1, 2 and 5; Ateshian's multiphasic theory for ideal,
 * uncharged solutes:
 *
 *   p   = p-tilde + R theta Phi sum_i c_i
 *   w   = -k (grad p-tilde + R theta sum_i (d_i / d_free_i) grad c_i)          (spatial)
 *   j_i = d_i (-phi_w grad c_i + (c_i / d_free_i) w),   phi_w = 1 - phi_r^s / J
 *   k(J, b, phi_s), d_i(J, b, phi_s)   (materials/transport_law.h: eqs. 16, 17 or a registered law)
 *
 * with grad = F^-T Grad, and the referential fluxes W = J F^-1 w, J_i = J F^-1 j_i. Outputs
 * (their offsets, and those of the inputs, in physics/point_layout.h):
 *
 *   P_fluid = -p J F^-T                  (the fluid part of the first Piola stress)
 *   s_w     = J - phi_r^s                (fluid volume per reference volume)
 *   W                                    (referential fluid flux)
 *   s_i     = (J - phi_r^s) c_i          (solute amount per reference volume)
 *   J_i                                  (referential solute flux)
 *
 * Templated on the number type: the assembly evaluates it with Sacado forward AD to obtain
 * the exact derivatives of every output with respect to every input (the consistent Jacobian
 * of all u-p-c couplings), and the tests compare those with finite differences.
 */

#include <thrombosim/materials/transport_law.h>
#include <thrombosim/physics/point_layout.h>

#include <array>
#include <cmath>
#include <memory>
#include <vector>

namespace thrombosim::physics
{
  /** Transport properties of one solute. */
  struct SoluteTransport
  {
    /** d(J, b, phi_s), mm^2/s (eq. 17). */
    std::shared_ptr<const materials::TransportLaw> diffusivity;
    /** Free diffusivity, mm^2/s (> 0). */
    double d_free = 0.;
  };

  struct MixtureTransport
  {
    /** k(J, b, phi_s), mm^4/(N s) (eq. 16). */
    std::shared_ptr<const materials::TransportLaw> permeability;
    double                       R_theta     = 8.314e-6 * 310.; ///< R theta, N mm/nmol
    double                       R_theta_Phi = 8.314e-6 * 310.; ///< R theta Phi
    std::vector<SoluteTransport> solutes;
  };

  /** F^-1 = cof(F)^T / J, written out for any number type. */
  template <typename Number>
  std::array<std::array<Number, 3>, 3>
  inverse(const std::array<std::array<Number, 3>, 3> &F, const Number &J)
  {
    std::array<std::array<Number, 3>, 3> F_inv;
    F_inv[0][0] = (F[1][1] * F[2][2] - F[1][2] * F[2][1]) / J;
    F_inv[0][1] = (F[0][2] * F[2][1] - F[0][1] * F[2][2]) / J;
    F_inv[0][2] = (F[0][1] * F[1][2] - F[0][2] * F[1][1]) / J;
    F_inv[1][0] = (F[1][2] * F[2][0] - F[1][0] * F[2][2]) / J;
    F_inv[1][1] = (F[0][0] * F[2][2] - F[0][2] * F[2][0]) / J;
    F_inv[1][2] = (F[0][2] * F[1][0] - F[0][0] * F[1][2]) / J;
    F_inv[2][0] = (F[1][0] * F[2][1] - F[1][1] * F[2][0]) / J;
    F_inv[2][1] = (F[0][1] * F[2][0] - F[0][0] * F[2][1]) / J;
    F_inv[2][2] = (F[0][0] * F[1][1] - F[0][1] * F[1][0]) / J;
    return F_inv;
  }

  /**
   * Evaluates the outputs at inputs @p x (layouts: PointLayout) and the referential
   * solid volume fraction @p phi_s (a number of the same type when the reactions make it depend
   * on the state, so that its sensitivity can be chained in). @p out must have
   * PointLayout::n_outputs() entries. Written with plain arrays so that any Sacado Fad type works
   * (deal.II's tensors know only some of them).
   */
  template <typename Number, typename PhiNumber = double>
  void
  evaluate_mixture_point(const MixtureTransport    &t,
                         const std::vector<Number> &x,
                         const PhiNumber           &phi_s,
                         std::vector<Number>       &out)
  {
    using std::pow;
    using M3 = std::array<std::array<Number, 3>, 3>;
    using V3 = std::array<Number, 3>;
    const PointLayout  L(t.solutes.size());
    const unsigned int N = L.n_solutes;

    M3 F;
    for (unsigned int a = 0; a < 3; ++a)
      for (unsigned int b = 0; b < 3; ++b)
        F[a][b] = x[L.F + 3 * a + b];
    const Number J = F[0][0] * (F[1][1] * F[2][2] - F[1][2] * F[2][1]) -
                     F[0][1] * (F[1][0] * F[2][2] - F[1][2] * F[2][0]) +
                     F[0][2] * (F[1][0] * F[2][1] - F[1][1] * F[2][0]);
    const M3 F_inv = inverse(F, J);
    M3       b;
    for (unsigned int a = 0; a < 3; ++a)
      for (unsigned int c = 0; c < 3; ++c)
        b[a][c] = F[a][0] * F[c][0] + F[a][1] * F[c][1] + F[a][2] * F[c][2];
    const Number phi_w = 1. - phi_s / J;
    const Number phi(phi_s); // the laws take one number type

    // grad = F^-T Grad: (grad)_a = sum_B F_inv[B][a] Grad_B
    auto spatial = [&](const unsigned int offset) {
      V3 g;
      for (unsigned int a = 0; a < 3; ++a)
        g[a] = F_inv[0][a] * x[offset] + F_inv[1][a] * x[offset + 1] + F_inv[2][a] * x[offset + 2];
      return g;
    };
    // J F^-1 v
    auto pull_back = [&](const V3 &v) {
      V3 r;
      for (unsigned int A = 0; A < 3; ++A)
        r[A] = J * (F_inv[A][0] * v[0] + F_inv[A][1] * v[1] + F_inv[A][2] * v[2]);
      return r;
    };

    Number p_total = x[L.p];
    for (unsigned int i = 0; i < N; ++i)
      p_total += t.R_theta_Phi * x[L.c(i)];

    std::vector<V3> grad_c(N);
    V3              drive = spatial(L.grad_p);
    for (unsigned int i = 0; i < N; ++i)
      {
        const SoluteTransport &s = t.solutes[i];
        grad_c[i]                = spatial(L.grad_c(i));
        if (t.R_theta != 0.)
          {
            const V3 dg = s.diffusivity->apply(J, phi, b, grad_c[i]);
            for (unsigned int a = 0; a < 3; ++a)
              drive[a] += (t.R_theta / s.d_free) * dg[a];
          }
      }
    V3 w = t.permeability->apply(J, phi, b, drive);
    for (unsigned int a = 0; a < 3; ++a)
      w[a] = -w[a];

    // P_fluid = -p J F^-T
    for (unsigned int a = 0; a < 3; ++a)
      for (unsigned int B = 0; B < 3; ++B)
        out[L.P_fluid + 3 * a + B] = -p_total * J * F_inv[B][a];
    out[L.fluid_storage] = J - phi_s;
    const V3 W           = pull_back(w);
    for (unsigned int a = 0; a < 3; ++a)
      out[L.W + a] = W[a];
    for (unsigned int i = 0; i < N; ++i)
      {
        const SoluteTransport &s = t.solutes[i];
        const Number           c = x[L.c(i)];
        out[L.solute_storage(i)] = (J - phi_s) * c;
        V3 v;
        for (unsigned int a = 0; a < 3; ++a)
          v[a] = -phi_w * grad_c[i][a] + (c / s.d_free) * w[a];
        const V3 Jr = pull_back(s.diffusivity->apply(J, phi, b, v));
        for (unsigned int a = 0; a < 3; ++a)
          out[L.solute_flux(i) + a] = Jr[a];
      }
  }
} // namespace thrombosim::physics
