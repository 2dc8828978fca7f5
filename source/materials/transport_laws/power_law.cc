/**
 * @file
 * The paper's transport laws, eqs. 16 and 17 (MODEL.md section 5):
 *
 *   k = p0 I + p1 J^-2 b        (as printed; law "J^-2 b")
 *   k = p0 I + p1 J^-2/3 b      (isochoric alternative; law "isochoric")
 *
 * and the same form for the solute diffusivities d = d0 I + d1 J^-2 b. Written as
 * c0 I + c1 J^(m-1) b with m = -1 (printed) or 1/3 (isochoric), so that the referential
 * tensor is J F^-1 k F^-T = c0 J C^-1 + c1 J^m I.
 */

#include <thrombosim/base/parameter_visitor.h>
#include <thrombosim/materials/transport_law.h>

#include <cmath>

namespace thrombosim::materials
{
  namespace
  {
    class PowerLaw final : public TransportLawFor<PowerLaw>
    {
    public:
      PowerLaw(const TransportQuantity &q, const double m)
        : q(q)
        , c1(q.reference)
        , m(m)
      {}

      template <typename Number>
      Vector3<Number>
      evaluate(const Number &J,
               const Number &,
               const Matrix3<Number> &b,
               const Vector3<Number> &v) const
      {
        using std::pow;
        Vector3<Number> r;
        for (unsigned int a = 0; a < 3; ++a)
          r[a] = c0 * v[a];
        if (c1 != 0.)
          {
            const Number f = c1 * pow(J, m - 1.);
            for (unsigned int a = 0; a < 3; ++a)
              r[a] += f * (b[a][0] * v[0] + b[a][1] * v[1] + b[a][2] * v[2]);
          }
        return r;
      }

      void
      parameters(ParameterVisitor &v) override
      {
        const std::string &s = q.symbol;
        v.real(s + "0",
               c0,
               0.,
               parameter_limits::max_coefficient,
               s + "0 of " + q.tensor + " = " + s + "0 I + " + s +
                 "1 J^-2 b (or J^-2/3 b, Law isochoric) [" + q.unit + "], at most 1e12 (" +
                 q.equation + ").");
        v.real(s + "1",
               c1,
               0.,
               parameter_limits::max_coefficient,
               s + "1 [" + q.unit + "], at most 1e12 (" + q.equation + ").");
      }

      std::string
      formula() const override
      {
        const std::string &s = q.symbol;
        return q.tensor + " = " + s + "0 I + " + s + "1 " + (m < 0. ? "J^-2 b" : "J^-2/3 b");
      }

    private:
      TransportQuantity q;
      double            c0 = 0.;
      double            c1;
      double            m;
    };
  } // namespace

  namespace transport_laws
  {
    TransportLawType
    printed_power_law()
    {
      return {"J^-2 b",
              [](const TransportQuantity &q) { return std::make_unique<PowerLaw>(q, -1.); }};
    }

    TransportLawType
    isochoric_power_law()
    {
      return {"isochoric",
              [](const TransportQuantity &q) { return std::make_unique<PowerLaw>(q, 1. / 3.); }};
    }
  } // namespace transport_laws
} // namespace thrombosim::materials
