#pragma once

/**
 * @file
 * Microsphere directions and weights (MODEL.md section 3, the paper's eqs. 9-11).
 *
 * The fully symmetric degree-15 cubature rule of Heo and Xu, Math. Comp. 70 (2001) 269-279
 * (cited by the paper as "Heo and Yuan"): 90 points on the unit sphere in five octahedral
 * orbits, i.e. 45 antipodal pairs. Fibre energies are even in N, so one point of each pair is
 * kept with twice its weight; the 45 weights sum to 1, and
 *
 *   <f> = 1/(4 pi) \int_{S^2} f(N) dA  ~=  sum_beta w^beta f(N^beta),
 *
 * exactly for every even polynomial f of degree <= 14 (in particular
 * sum w N(x)N = I/3 and sum w N(x)N(x)N(x)N = (dd + dd + dd)/15).
 *
 * The representative of each antipodal pair is the one whose last non-zero coordinate is
 * positive (the convention of ../shared/data/microsphere45.csv).
 */

#include <deal.II/base/symmetric_tensor.h>
#include <deal.II/base/tensor.h>

#include <string>
#include <vector>

namespace thrombosim::materials
{
  /** Number of microsphere directions of the Heo-Xu rule after antipodal reduction. */
  constexpr unsigned int n_microsphere_directions = 45;

  /**
   * A cubature rule on the unit sphere for even integrands: directions N^beta, weights w^beta
   * (summing to 1, so that the rule gives the sphere average), and the structure tensors
   * M^beta = N(x)N and MM^beta = N(x)N(x)N(x)N, precomputed because every stress evaluation
   * needs them.
   */
  struct SphereRule
  {
    std::vector<dealii::Tensor<1, 3>>          directions;
    std::vector<double>                        weights;
    std::vector<dealii::SymmetricTensor<2, 3>> M;
    std::vector<dealii::SymmetricTensor<4, 3>> MM;

    unsigned int
    size() const
    {
      return static_cast<unsigned int>(weights.size());
    }

    /** Fills M and MM from the directions. */
    void
    compute_structure_tensors();
  };

  /**
   * Builds the 45-direction Heo-Xu rule from its five orbit generators (MODEL.md section 3
   * table): all permutations and sign changes, one representative per antipodal pair,
   * doubled weights. Deterministic order: orbit by orbit, lexicographic within an orbit.
   */
  SphereRule
  make_heo_xu_45_rule();

  /** The Heo-Xu rule, built once (thread-safe static initialisation). */
  const SphereRule &
  microsphere_rule();

  /**
   * Reads a rule from a CSV file with header line "x,y,z,w" and one direction per line
   * (the format of ../shared/data/microsphere45.csv). Directions are used as given.
   * Throws InputError naming the file and line on malformed input.
   */
  SphereRule
  read_sphere_rule_csv(const std::string &filename);
} // namespace thrombosim::materials
