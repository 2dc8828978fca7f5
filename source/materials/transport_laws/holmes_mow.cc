/**
 * @file
 * Holmes-Mow permeability (Holmes and Mow 1990, J Biomech 23:1145; FEBio's
 * perm-Holmes-Mow), isotropic and strain dependent through J and the pore fraction:
 *
 *   k = k0 ((J - phi_s) / (1 - phi_s))^kappa exp(M (J^2 - 1) / 2) I
 *
 * with phi_s the referential solid volume fraction (which the reactions change), so that
 * k = k0 in the reference state and k -> 0 as the pores close (J -> phi_s).
 */

#include <thrombosim/base/parameter_visitor.h>
#include <thrombosim/materials/transport_law.h>

#include <cmath>

namespace thrombosim::materials
{
  namespace
  {
    class HolmesMow final : public TransportLawFor<HolmesMow>
    {
    public:
      explicit HolmesMow(const TransportQuantity &q)
        : k0(q.reference)
        , unit(q.unit)
      {}

      template <typename Number>
      Vector3<Number>
      evaluate(const Number &J,
               const Number &phi_s,
               const Matrix3<Number> &,
               const Vector3<Number> &v) const
      {
        using std::exp;
        using std::pow;
        const Number k = k0 * pow((J - phi_s) / (1. - phi_s), kappa) * exp(0.5 * M * (J * J - 1.));
        Vector3<Number> r;
        for (unsigned int a = 0; a < 3; ++a)
          r[a] = k * v[a];
        return r;
      }

      void
      parameters(ParameterVisitor &v) override
      {
        v.enter("Holmes-Mow");
        v.real("k0",
               k0,
               0.,
               parameter_limits::max_coefficient,
               "k0, the reference permeability of Law = Holmes-Mow [" + unit + "], at most 1e12.");
        v.real("kappa",
               kappa,
               0.,
               100.,
               "kappa, the exponent of the pore fraction (J - phi_s)/(1 - phi_s) [-], 0 to 100.");
        v.real("M", M, 0., 100., "M, the exponential stiffening exp(M (J^2 - 1)/2) [-], 0 to 100.");
        v.leave();
      }

      std::string
      formula() const override
      {
        return "k = k0 ((J - phi_s)/(1 - phi_s))^kappa exp(M (J^2 - 1)/2) I";
      }

    private:
      double      k0;
      double      kappa = 0.;
      double      M     = 0.;
      std::string unit;
    };
  } // namespace

  namespace transport_laws
  {
    TransportLawType
    holmes_mow()
    {
      return {"Holmes-Mow",
              [](const TransportQuantity &q) { return std::make_unique<HolmesMow>(q); }};
    }
  } // namespace transport_laws
} // namespace thrombosim::materials
