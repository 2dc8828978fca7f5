/**
 * @file
 * The registry of transport laws (materials/transport_law.h). A law is one file under
 * transport_laws/ that defines its TransportLawType function, and one line below; a law from
 * outside the library (a test's) is added by add_permeability_law() or add_diffusivity_law().
 */

#include <thrombosim/materials/transport_law.h>

#include <stdexcept>

namespace thrombosim::materials
{
  namespace transport_laws
  {
    enum Describes
    {
      permeability = 1,
      diffusivity  = 2
    };

// The registration lines: the law's function (transport_laws/<file>.cc) and the quantities it
// may describe. The first of each quantity is its default.
#define THROMBOSIM_TRANSPORT_LAWS(LAW)                 \
  LAW(printed_power_law, permeability | diffusivity)   \
  LAW(isochoric_power_law, permeability | diffusivity) \
  LAW(holmes_mow, permeability)

#define THROMBOSIM_DECLARE_LAW(function, describes) TransportLawType function();
    THROMBOSIM_TRANSPORT_LAWS(THROMBOSIM_DECLARE_LAW)
#undef THROMBOSIM_DECLARE_LAW

    std::vector<TransportLawType>
    laws_describing(const int quantity)
    {
      std::vector<TransportLawType> laws;
#define THROMBOSIM_ADD_LAW(function, describes) \
  if ((describes)&quantity)                     \
    laws.push_back(function());
      THROMBOSIM_TRANSPORT_LAWS(THROMBOSIM_ADD_LAW)
#undef THROMBOSIM_ADD_LAW
      return laws;
    }
  } // namespace transport_laws

  namespace transport_laws
  {
    std::vector<TransportLawType> &
    permeability_registry()
    {
      static std::vector<TransportLawType> laws = laws_describing(permeability);
      return laws;
    }

    std::vector<TransportLawType> &
    diffusivity_registry()
    {
      static std::vector<TransportLawType> laws = laws_describing(diffusivity);
      return laws;
    }

    void
    add(std::vector<TransportLawType> &registry, const TransportLawType &type)
    {
      for (const TransportLawType &other : registry)
        if (other.name == type.name)
          throw std::logic_error("transport law '" + type.name + "' is registered twice");
      if (!type.create)
        throw std::logic_error("transport law '" + type.name + "' has no creator");
      registry.push_back(type);
    }
  } // namespace transport_laws

  const std::vector<TransportLawType> &
  permeability_laws()
  {
    return transport_laws::permeability_registry();
  }

  const std::vector<TransportLawType> &
  diffusivity_laws()
  {
    return transport_laws::diffusivity_registry();
  }

  void
  add_permeability_law(const TransportLawType &type)
  {
    transport_laws::add(transport_laws::permeability_registry(), type);
  }

  void
  add_diffusivity_law(const TransportLawType &type)
  {
    transport_laws::add(transport_laws::diffusivity_registry(), type);
  }
} // namespace thrombosim::materials
