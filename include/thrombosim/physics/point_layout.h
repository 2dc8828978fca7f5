#pragma once

/**
 * @file
 * The layout of the mixture point's inputs and outputs (physics/mixture_point.h): where each
 * quantity sits in the vectors that the assembly fills, the point function reads and
 * differentiates, and the outputs are read from. The one place these offsets are written.
 *
 *   inputs  x   = (F (9, row-major), p-tilde, Grad p-tilde (3), c_k (N), Grad c_k (3N))
 *   outputs out = (P_fluid (9, row-major), s_w = J - phi_s, W (3), s_k (N), J_k (3N))
 *
 * Fields are numbered as in the assembly: 0 the fluid (p-tilde), 1 + k solute k. A field's
 * value and gradient inputs sit where its storage and flux outputs sit.
 */

namespace thrombosim::physics
{
  struct PointLayout
  {
    explicit PointLayout(const unsigned int n_solutes)
      : n_solutes(n_solutes)
    {}

    unsigned int n_solutes;

    /** Inputs: F_ab at F + 3a + b. */
    static constexpr unsigned int F = 0;
    /** Inputs: p-tilde and its referential gradient (3). */
    static constexpr unsigned int p      = 9;
    static constexpr unsigned int grad_p = 10;

    /** Outputs: the fluid part of the first Piola stress, P_ab at P_fluid + 3a + b. */
    static constexpr unsigned int P_fluid = 0;
    /** Outputs: the fluid volume per reference volume J - phi_s and the referential flux W. */
    static constexpr unsigned int fluid_storage = 9;
    static constexpr unsigned int W             = 10;

    /** Inputs: the concentration of solute k and its gradient (3). */
    unsigned int
    c(const unsigned int k) const
    {
      return 13 + k;
    }
    unsigned int
    grad_c(const unsigned int k) const
    {
      return 13 + n_solutes + 3 * k;
    }

    /** Outputs: the amount (J - phi_s) c_k and the referential flux J_k of solute k. */
    unsigned int
    solute_storage(const unsigned int k) const
    {
      return 13 + k;
    }
    unsigned int
    solute_flux(const unsigned int k) const
    {
      return 13 + n_solutes + 3 * k;
    }

    /** Field f (0 fluid, 1 + k solute k): its value input and storage output. */
    unsigned int
    storage(const unsigned int f) const
    {
      return f == 0 ? fluid_storage : solute_storage(f - 1);
    }
    /** Field f: its gradient input and flux output (3 entries). */
    unsigned int
    flux(const unsigned int f) const
    {
      return f == 0 ? W : solute_flux(f - 1);
    }

    unsigned int
    n_inputs() const
    {
      return 13 + 4 * n_solutes;
    }
    unsigned int
    n_outputs() const
    {
      return 13 + 4 * n_solutes;
    }
  };
} // namespace thrombosim::physics
