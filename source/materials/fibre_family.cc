#include <thrombosim/base/exceptions.h>
#include <thrombosim/materials/fibre_family.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace thrombosim::materials
{
  FibreFamilyParameters
  FibreFamilyParameters::fibrin()
  {
    FibreFamilyParameters p;
    p.k1 = 0.01;
    return p;
  }



  FibreFamilyParameters
  FibreFamilyParameters::collagen()
  {
    FibreFamilyParameters p;
    p.k1       = 1.031;
    p.k2       = 6.559;
    p.lambda_p = 1.04;
    return p;
  }



  HistoryMemory &
  HistoryMemory::operator+=(const HistoryMemory &other)
  {
    n_generations += other.n_generations;
    max_generations_per_direction =
      std::max(max_generations_per_direction, other.max_generations_per_direction);
    bytes += other.bytes;
    return *this;
  }



  void
  FibreFamilyHistory::initialize_isotropic(const double mass, const double IV)
  {
    for (unsigned int b = 0; b < n_microsphere_directions; ++b)
      {
        generations[b].assign(1, Generation{mass, IV});
        rho[b] = mass;
      }
  }



  void
  FibreFamilyHistory::scale(const unsigned int beta, const double factor)
  {
    AssertIndexRange(beta, n_microsphere_directions);
    Assert(factor >= 0., dealii::ExcMessage("Negative mass scaling factor."));
    for (Generation &g : generations[beta])
      g.mass *= factor;
    rho[beta] *= factor;
  }



  void
  FibreFamilyHistory::deposit(const unsigned int beta,
                              const double       mass,
                              const double       IV,
                              const double       merge_tolerance)
  {
    AssertIndexRange(beta, n_microsphere_directions);
    Assert(IV > 0., dealii::ExcMessage("Deposition at a non-positive squared stretch."));
    if (!(mass > 0.))
      return;

    std::vector<Generation> &list = generations[beta];
    if (!list.empty() && std::abs(IV - list.back().IV) < merge_tolerance * list.back().IV)
      {
        // The mass-weighted harmonic mean keeps sum_g m_g / IV_g, hence the stress at first
        // order in the IV_g spread, unchanged.
        Generation  &g     = list.back();
        const double total = g.mass + mass;
        g.IV               = total / (g.mass / g.IV + mass / IV);
        g.mass             = total;
      }
    else
      list.push_back(Generation{mass, IV});
    rho[beta] += mass;
  }



  double
  FibreFamilyHistory::total_density(const SphereRule &rule) const
  {
    Assert(rule.size() == n_microsphere_directions, dealii::ExcInternalError());
    double r = 0.;
    for (unsigned int b = 0; b < n_microsphere_directions; ++b)
      r += rule.weights[b] * rho[b];
    return r;
  }



  HistoryMemory
  FibreFamilyHistory::memory() const
  {
    HistoryMemory m;
    m.bytes = sizeof(*this);
    for (const auto &list : generations)
      {
        m.n_generations += list.size();
        m.max_generations_per_direction = std::max(m.max_generations_per_direction, list.size());
        m.bytes += list.capacity() * sizeof(Generation);
      }
    return m;
  }



  FibreFamily::FibreFamily(const FibreFamilyParameters &parameters, const SphereRule &rule)
    : prm(parameters)
    , rule(&rule)
  {
    AssertThrow(rule.size() == n_microsphere_directions && rule.M.size() == rule.size() &&
                  rule.MM.size() == rule.size(),
                dealii::ExcMessage("A fibre family needs a sphere rule of 45 directions with "
                                   "structure tensors."));
    if (!(prm.k1 >= 0. && prm.k2 >= 0. && prm.lambda_p > 0. && prm.rho0 > 0. &&
          prm.merge_tolerance >= 0.))
      throw InputError("Fibre family parameters out of range (k1 = " + std::to_string(prm.k1) +
                       " MPa, k2 = " + std::to_string(prm.k2) + ", lambda_p = " +
                       std::to_string(prm.lambda_p) + ", rho0 = " + std::to_string(prm.rho0) +
                       " ug/mm^3, merge tolerance = " + std::to_string(prm.merge_tolerance) +
                       "): allowed are k1 >= 0, k2 >= 0, lambda_p > 0, rho0 > 0, "
                       "merge tolerance >= 0.");
  }
} // namespace thrombosim::materials
