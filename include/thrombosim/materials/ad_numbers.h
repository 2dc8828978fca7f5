#pragma once

/**
 * @file
 * The number types the assembly evaluates a point with: double for the residual, forward AD
 * (Sacado, in Debian's Trilinos) for the exact derivatives. Fixed storage while the point
 * inputs fit (no heap traffic in the quadrature loop), dynamic beyond that (more than four
 * solutes). A law with a virtual interface provides one overload per type (TransportLaw).
 */

#include <deal.II/differentiation/ad/sacado_number_types.h>

namespace thrombosim::ad
{
  /** Inputs of a point that fit the fixed storage of Static. */
  constexpr unsigned int max_static_inputs = 32;

  using Static  = Sacado::Fad::SLFad<double, max_static_inputs>;
  using Dynamic = Sacado::Fad::DFad<double>;
} // namespace thrombosim::ad
