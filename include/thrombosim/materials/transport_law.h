#pragma once

/**
 * @file
 * Strain-dependent transport tensors: the spatial permeability k (eq. 16, MODEL.md section 5)
 * and each solute's diffusivity d (eq. 17), as functions of J, b = F F^T and the referential
 * solid volume fraction phi_s. A law is a small class that writes its tensor-vector product
 * once, templated on the number type (TransportLawFor), and its parameters once
 * (parameters()); the laws a parameter file can name are in a registry
 * (permeability_laws(), diffusivity_laws(); source/materials/transport_laws.cc), each law in
 * its own file under source/materials/transport_laws/, and add_permeability_law() /
 * add_diffusivity_law() take one from outside. The mixture point applies the law
 * (and Sacado differentiates it); the outputs report its component along the axis.
 */

#include <thrombosim/materials/ad_numbers.h>

#include <array>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace thrombosim
{
  class ParameterVisitor;
}

namespace thrombosim::materials
{
  template <typename Number>
  using Vector3 = std::array<Number, 3>;
  template <typename Number>
  using Matrix3 = std::array<std::array<Number, 3>, 3>;

  /** @p t as a Matrix3 (any tensor with t[a][b], such as deal.II's). */
  template <typename Tensor>
  Matrix3<double>
  matrix3(const Tensor &t)
  {
    Matrix3<double> m;
    for (unsigned int a = 0; a < 3; ++a)
      for (unsigned int b = 0; b < 3; ++b)
        m[a][b] = t[a][b];
    return m;
  }

  /**
   * What a law describes, for its parameters' names, units and defaults: k with coefficients
   * p0, p1 in mm^4/(N s) for the permeability, d with d0, d1 in mm^2/s for a diffusivity.
   */
  struct TransportQuantity
  {
    std::string tensor;   ///< the tensor's letter: k or d
    std::string symbol;   ///< the coefficients' letter: p0, p1 or d0, d1
    std::string unit;     ///< of the coefficients
    std::string equation; ///< the paper's equation
    /** The reference value at J = 1 (Table 1), the default of the strain-dependent part. */
    double reference = 0.;
  };

  class TransportLaw
  {
  public:
    virtual ~TransportLaw() = default;

    /** The tensor times @p v at J, phi_s and b, for each number type of the assembly. */
    virtual Vector3<double>
    apply(const double          &J,
          const double          &phi_s,
          const Matrix3<double> &b,
          const Vector3<double> &v) const = 0;
    virtual Vector3<ad::Static>
    apply(const ad::Static          &J,
          const ad::Static          &phi_s,
          const Matrix3<ad::Static> &b,
          const Vector3<ad::Static> &v) const = 0;
    virtual Vector3<ad::Dynamic>
    apply(const ad::Dynamic          &J,
          const ad::Dynamic          &phi_s,
          const Matrix3<ad::Dynamic> &b,
          const Vector3<ad::Dynamic> &v) const = 0;

    /**
     * Declares (or reads) the law's parameters in the current subsection: each default is
     * the member's initial value.
     */
    virtual void
    parameters(ParameterVisitor &visitor) = 0;

    /** The law in the quantity's symbols, for the Law parameter's help. */
    virtual std::string
    formula() const = 0;

    /** The component (@p axis, @p axis) of the spatial tensor. */
    double
    component(const double           J,
              const double           phi_s,
              const Matrix3<double> &b,
              const unsigned int     axis) const
    {
      Vector3<double> e{{0., 0., 0.}};
      e[axis] = 1.;
      return apply(J, phi_s, b, e)[axis];
    }

    /** The tensor's value in the reference state (J = 1, b = I), along any axis. */
    double
    reference_value(const double phi_s) const
    {
      Matrix3<double> I{};
      for (unsigned int a = 0; a < 3; ++a)
        I[a][a] = 1.;
      return component(1., phi_s, I, 0);
    }
  };

  /**
   * The three overloads of TransportLaw::apply from one template, Law::evaluate<Number>: a
   * law writes its formula once, for every number type.
   */
  template <typename Law>
  class TransportLawFor : public TransportLaw
  {
  public:
    Vector3<double>
    apply(const double          &J,
          const double          &phi_s,
          const Matrix3<double> &b,
          const Vector3<double> &v) const final
    {
      return static_cast<const Law &>(*this).evaluate(J, phi_s, b, v);
    }
    Vector3<ad::Static>
    apply(const ad::Static          &J,
          const ad::Static          &phi_s,
          const Matrix3<ad::Static> &b,
          const Vector3<ad::Static> &v) const final
    {
      return static_cast<const Law &>(*this).evaluate(J, phi_s, b, v);
    }
    Vector3<ad::Dynamic>
    apply(const ad::Dynamic          &J,
          const ad::Dynamic          &phi_s,
          const Matrix3<ad::Dynamic> &b,
          const Vector3<ad::Dynamic> &v) const final
    {
      return static_cast<const Law &>(*this).evaluate(J, phi_s, b, v);
    }
  };

  /** A law a parameter file can name. */
  struct TransportLawType
  {
    std::string name; ///< its value of the Law parameter
    std::function<std::unique_ptr<TransportLaw>(const TransportQuantity &)> create;
  };

  /** The permeability laws (Material/Permeability/Law), the default first. */
  const std::vector<TransportLawType> &
  permeability_laws();

  /** The diffusivity laws (Solutes/<name>/Diffusivity law), the default first. */
  const std::vector<TransportLawType> &
  diffusivity_laws();

  /**
   * Adds @p type to permeability_laws(), after the built-in laws (a law registered from
   * outside this library, such as a test's; declare the parameters afterwards).
   * std::logic_error if the name is taken or @p type cannot create a law.
   */
  void
  add_permeability_law(const TransportLawType &type);

  /** The same for diffusivity_laws(). */
  void
  add_diffusivity_law(const TransportLawType &type);
} // namespace thrombosim::materials
