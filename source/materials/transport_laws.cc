/**
 * @file
 * The registry of transport laws (materials/transport_law.h). A law is one file under
 * transport_laws/ that defines its TransportLawType function, and one line below.
 */

#include <thrombosim/materials/transport_law.h>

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

  const std::vector<TransportLawType> &
  permeability_laws()
  {
    static const std::vector<TransportLawType> laws =
      transport_laws::laws_describing(transport_laws::permeability);
    return laws;
  }

  const std::vector<TransportLawType> &
  diffusivity_laws()
  {
    static const std::vector<TransportLawType> laws =
      transport_laws::laws_describing(transport_laws::diffusivity);
    return laws;
  }
} // namespace thrombosim::materials
