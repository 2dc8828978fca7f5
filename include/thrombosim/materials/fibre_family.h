#pragma once

/**
 * @file
 * A fibre family (fibrin or collagen) on the microsphere, with a history of generations
 * (MODEL.md section 3, the paper's eqs. 9-12), and the active platelet stress (the paper's
 * section 4).
 *
 * Each direction N^beta of the microsphere (weights w^beta summing to 1) holds generations
 * g = (Delta rho_g, IV_g): mass deposited at time tau_g and the squared stretch
 * IV_g = C(tau_g) : N(x)N of the mixture in that direction at deposition. With
 * IV = C : N(x)N and a_g = lambda_p^2 / IV_g, the generation's stretch squared relative to its
 * natural state is x_g = a_g IV, and
 *
 *   W   = sum_beta w^beta sum_g (Delta rho_g / rho_0) Wbar(x_g),
 *   Wbar(x) = k1 / (4 k2) [exp(k2 (x - 1)^2) - 1]                       (eq. 10)
 *           = k1/4 (x - 1)^2 exprel(k2 (x - 1)^2),  exprel(s) = (e^s - 1)/s,
 *   S   = sum_beta w^beta [sum_g (Delta rho_g/rho_0) 2 Wbar'(x_g) a_g] M^beta,
 *   CC  = sum_beta w^beta [sum_g (Delta rho_g/rho_0) 4 Wbar''(x_g) a_g^2] MM^beta,
 *
 * with M = N(x)N, MM = N(x)N(x)N(x)N. The exprel form is smooth in k2 through k2 = 0, where it
 * is the exact limit k1/4 (x - 1)^2; Wbar' = k1/2 (x - 1) e^s and
 * Wbar'' = k1/2 e^s (1 + 2 s), s = k2 (x - 1)^2, contain no division at all. With
 * tension_only, Wbar = 0 for x <= 1. The generations of a direction are summed into one scalar
 * first, so the tensor work is 45 outer products whatever the length of the history. (The
 * paper's eq. 12 carries a factor 2 because its weights cover half the sphere.)
 *
 * History compression: a new generation whose IV_g differs from that of the newest stored
 * generation of its direction by less than the relative merge tolerance delta is merged into
 * it; the merged IV_g is the mass-weighted harmonic mean, which keeps sum_g m_g a_g (the
 * first moment of the stretch, linear in 1/IV_g) exact, so the stress error is O(delta^2).
 *
 * All tensors are 3x3 (axisymmetric problems included). Functions of C are templated on the
 * number type so that Sacado can check the tangents; the history itself holds doubles. With
 * the Trilinos of Debian's deal.II 9.4 (Sacado::Fad::Exp), a Sacado *expression* times a
 * tensor does not compile: products are wrapped in Number(...) before they scale a tensor.
 */

#include <deal.II/base/exceptions.h>
#include <deal.II/base/symmetric_tensor.h>

#include <thrombosim/materials/microsphere.h>
#include <thrombosim/materials/neo_hookean.h>
#include <thrombosim/materials/reactive_fibre_parameters.h>

#include <array>
#include <cmath>
#include <cstddef>
#include <type_traits>
#include <vector>

namespace thrombosim::materials
{
  namespace internal
  {
    /** The double value of a (possibly nested) Sacado number, for branches and checks. */
    inline double
    scalar_value(const double x)
    {
      return x;
    }

    template <typename Number>
    inline double
    scalar_value(const Number &x)
    {
      return scalar_value(x.val());
    }

    /**
     * exprel(s) = (e^s - 1)/s, with exprel(0) = 1, accurate to round-off for all s. Near 0 the
     * Taylor series sum_n s^n/(n+1)! (17 terms, truncation < 1e-20 for |s| < 1/2) avoids the
     * cancellation of e^s - 1; elsewhere the cancellation costs at most 2.5 ulp.
     */
    template <typename Number>
    inline Number
    exprel(const Number &s)
    {
      if (std::abs(scalar_value(s)) < 0.5)
        {
          Number r = Number(1.);
          for (unsigned int n = 16; n >= 1; --n)
            r = 1. + s * r / double(n + 1);
          return r;
        }
      return (std::exp(s) - 1.) / s;
    }

    /** x^n for an integer n >= 0 (x^0 = 1, also for x = 0). */
    template <typename Number>
    inline Number
    ipow(const Number &x, const unsigned int n)
    {
      Number r = Number(1.);
      for (unsigned int i = 0; i < n; ++i)
        r = r * x;
      return r;
    }

    /** A : B for a symmetric A of any number type and a symmetric double B. */
    template <typename Number>
    inline Number
    contract(const SymmetricTensor<2, 3, Number> &A, const SymmetricTensor<2, 3> &B)
    {
      return A[0][0] * B[0][0] + A[1][1] * B[1][1] + A[2][2] * B[2][2] +
             2. * (A[0][1] * B[0][1] + A[0][2] * B[0][2] + A[1][2] * B[1][2]);
    }

    /** A += s B, elementwise on the independent components (no Voigt factors involved). */
    template <int rank, typename Number, typename Number2>
    inline void
    add_scaled(SymmetricTensor<rank, 3, Number>        &A,
               const Number                            &s,
               const SymmetricTensor<rank, 3, Number2> &B)
    {
      for (unsigned int i = 0; i < SymmetricTensor<rank, 3>::n_independent_components; ++i)
        A.access_raw_entry(i) += s * B.access_raw_entry(i);
    }

    /** CC += A (x) B for symmetric A (double) and B; CC need not be major-symmetric. */
    template <typename Number, typename Number2>
    inline void
    add_outer(SymmetricTensor<4, 3, Number>        &CC,
              const SymmetricTensor<2, 3, Number2> &A,
              const SymmetricTensor<2, 3, Number>  &B)
    {
      // The raw storage of a rank-4 symmetric tensor is the 6x6 matrix of the unrolled
      // index pairs (ij), (kl), row-major; rank-2 raw entries are the components.
      for (unsigned int a = 0; a < 6; ++a)
        for (unsigned int b = 0; b < 6; ++b)
          CC.access_raw_entry(6 * a + b) += A.access_raw_entry(a) * B.access_raw_entry(b);
    }
  } // namespace internal



  /** Wbar and its first two derivatives at one argument x. */
  template <typename Number>
  struct FungValues
  {
    Number W   = Number(0.);
    Number dW  = Number(0.);
    Number d2W = Number(0.);
  };

  /** One generation of fibres in one direction. */
  struct Generation
  {
    /** Apparent referential mass deposited, Delta rho_g (ug/mm^3). */
    double mass;
    /** Squared stretch C : N(x)N of the mixture at deposition, IV_g (-). */
    double IV;
  };

  /** Parameters of a fibre family (MODEL.md section 3, Table 1). */
  /** Sizes of a stored history, for the memory-per-point report. */
  struct HistoryMemory
  {
    /** Generations stored, all directions. */
    std::size_t n_generations = 0;
    /** The longest list of one direction. */
    std::size_t max_generations_per_direction = 0;
    /** Bytes held, the object itself and its heap storage (vector capacities). */
    std::size_t bytes = 0;

    HistoryMemory &
    operator+=(const HistoryMemory &other);
  };

  /**
   * The generations of one fibre family at one quadrature point, per microsphere direction,
   * and the current density of each direction, rho^beta = sum_g Delta rho_g (cached).
   */
  struct FibreFamilyHistory
  {
    std::array<std::vector<Generation>, n_microsphere_directions> generations;
    std::array<double, n_microsphere_directions>                  rho{};

    /** One generation of mass @p mass with IV_g = @p IV in every direction (initial fibrin). */
    void
    initialize_isotropic(const double mass, const double IV = 1.);

    /** Multiplies the mass of every generation of direction @p beta (degradation). */
    void
    scale(const unsigned int beta, const double factor);

    /**
     * Adds a generation to direction @p beta, merged into the newest stored one if
     * |IV - IV_newest| < merge_tolerance IV_newest. A mass <= 0 adds nothing.
     */
    void
    deposit(const unsigned int beta,
            const double       mass,
            const double       IV,
            const double       merge_tolerance);

    /** rho = sum_beta w^beta rho^beta. */
    double
    total_density(const SphereRule &rule) const;

    HistoryMemory
    memory() const;
  };



  /**
   * A fibre family: the strain energy of eq. 10 summed over generations and directions. The
   * sphere rule is not copied and must outlive the object (the default is a static).
   */
  class FibreFamily final
  {
  public:
    /** Per-direction sums over generations, the coefficients of 1, M and MM (see file doc). */
    template <typename Number>
    struct DirectionSums
    {
      Number W  = Number(0.);
      Number s1 = Number(0.);
      Number s2 = Number(0.);
    };

    explicit FibreFamily(const FibreFamilyParameters &parameters,
                         const SphereRule            &rule = microsphere_rule());

    /** Wbar(x), Wbar'(x), Wbar''(x); all zero for x <= 1 with tension_only. */
    template <typename Number>
    FungValues<Number>
    fung(const Number &x) const
    {
      FungValues<Number> f;
      if (prm.tension_only && internal::scalar_value(x) <= 1.)
        return f;
      const Number y = x - 1.;
      const Number s = prm.k2 * y * y;
      Number       e;
      if constexpr (std::is_same_v<Number, double>)
        {
          // One transcendental per generation (this is the innermost loop of the assembly):
          // expm1 is accurate near 0, so e^s - 1 needs neither a series nor a second exp.
          const double em1 = std::expm1(s);
          e                = 1. + em1;
          f.W              = (0.25 * prm.k1) * y * y * (s != 0. ? em1 / s : 1.);
        }
      else
        {
          e   = std::exp(s);
          f.W = (0.25 * prm.k1) * y * y * internal::exprel(s);
        }
      f.dW  = (0.5 * prm.k1) * y * e;
      f.d2W = (0.5 * prm.k1) * e * (1. + 2. * s);
      return f;
    }

    /** Sums over the generations of one direction at squared stretch IV = C : N(x)N. */
    template <typename Number>
    DirectionSums<Number>
    direction_sums(const std::vector<Generation> &generations, const Number &IV) const
    {
      DirectionSums<Number> d;
      const double          lp2 = prm.lambda_p * prm.lambda_p;
      for (const Generation &g : generations)
        {
          const double             a = lp2 / g.IV;
          const double             m = g.mass / prm.rho0;
          const FungValues<Number> f = fung(Number(a * IV));
          d.W += m * f.W;
          d.s1 += (2. * m * a) * f.dW;
          d.s2 += (4. * m * a * a) * f.d2W;
        }
      return d;
    }

    /**
     * Wbar and its derivatives at x = lambda_p^2, the state of a generation in the
     * configuration it was deposited in: such a generation of mass m contributes
     * S = (m/rho_0) 2 lambda_p^2 Wbar'(lambda_p^2) / IV_g M there.
     */
    FungValues<double>
    deposition_values() const
    {
      return fung(prm.lambda_p * prm.lambda_p);
    }

    /**
     * Adds W, S and CC of the stored generations of @p history at right Cauchy-Green tensor
     * @p C (elastic response: history frozen).
     */
    template <typename Number>
    void
    add(const SymmetricTensor<2, 3, Number> &C,
        const FibreFamilyHistory            &history,
        StressResponse<Number>              &r) const
    {
      for (unsigned int b = 0; b < rule->size(); ++b)
        {
          const Number                IV = internal::contract(C, rule->M[b]);
          const DirectionSums<Number> d  = direction_sums(history.generations[b], IV);
          const double                w  = rule->weights[b];
          r.W += w * d.W;
          internal::add_scaled(r.S, Number(w * d.s1), rule->M[b]);
          internal::add_scaled(r.CC, Number(w * d.s2), rule->MM[b]);
        }
    }

    const FibreFamilyParameters &
    parameters() const
    {
      return prm;
    }

    const SphereRule &
    sphere_rule() const
    {
      return *rule;
    }

  private:
    FibreFamilyParameters prm;
    /** Not owned; the default is the static Heo-Xu rule. */
    const SphereRule *rule;
  };
} // namespace thrombosim::materials
