// The transport-law registry (issue 26): a permeability law registered from outside the
// library (a dummy, k = k0 J^2 I, here in the test only) is one of the Law selection's
// choices and of the reference listing with its parameter in a subsection of its own, its
// parameter is read and range checked like a built-in law's, and the assembly uses it: the
// steady flux through a pre-stretched slab is its closed form and the Jacobian its exact
// derivative, without a line anywhere else.

#include <thrombosim/base/exceptions.h>
#include <thrombosim/base/parameter_visitor.h>
#include <thrombosim/io/parameters.h>
#include <thrombosim/materials/transport_law.h>

#include "../test_support.h"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <stdexcept>

using namespace thrombosim;
using namespace thrombosim::testing;

namespace
{
  /** k = k0 J^2 I: isotropic, stiffening with the volume, k0 in [0, 10]. */
  class DummyJSquared final : public materials::TransportLawFor<DummyJSquared>
  {
  public:
    template <typename Number>
    materials::Vector3<Number>
    evaluate(const Number &J,
             const Number &,
             const materials::Matrix3<Number> &,
             const materials::Vector3<Number> &v) const
    {
      const Number               k = k0 * J * J;
      materials::Vector3<Number> r;
      for (unsigned int a = 0; a < 3; ++a)
        r[a] = k * v[a];
      return r;
    }

    void
    parameters(ParameterVisitor &v) override
    {
      v.enter("Dummy J squared");
      v.real("k0", k0, 0., 10., "k0 of the test's law [mm^4/(N s)], 0 to 10.");
      v.leave();
    }

    std::string
    formula() const override
    {
      return "k = k0 J^2 I (a test's)";
    }

  private:
    double k0 = 1e-3;
  };

  void
  register_dummy()
  {
    static const bool done = [] {
      materials::add_permeability_law({"Dummy J squared", [](const materials::TransportQuantity &) {
                                         return std::make_unique<DummyJSquared>();
                                       }});
      return true;
    }();
    (void)done;
  }

  const ParameterDescription *
  find(const std::vector<ParameterDescription> &all, const std::string &key)
  {
    for (const ParameterDescription &d : all)
      if (d.section + "/" + d.name == key)
        return &d;
    return nullptr;
  }

  /**
   * A unit block stretched laterally to @p ls (boundaries 1 and 3) and drained through z by a
   * pressure drop @p dp from boundary 4 to 5, steady at the end; its permeability law @p law.
   */
  std::string
  slab(const double ls, const double dp, const std::string &law)
  {
    std::ostringstream prm;
    prm << "subsection Mesh\n  set Type = box\n  set Box size = 1, 1, 1\n"
        << "  set Box subdivisions = 1, 1, 1\nend\n"
        << "subsection Material\n  subsection Ground substance\n    set mu = 0.5\n"
        << "    set lambda = 0.3\n  end\n  subsection Permeability\n    set Law = " << law
        << "\n  end\nend\n"
        << "subsection Time\n  set End time = 100000\n  set Initial step = 0.1\n"
        << "  set Maximum step = 10000\n  set Growth factor = 2\n  set Easy iterations = 10\nend\n"
        << "subsection Load curves\n  set Curves = ramp: 0 0, 1 1\nend\n"
        << "subsection Boundary conditions\n  set Displacement = 0 x 0; 2 y 0; 4 z 0; 1 x "
        << ls - 1 << " ramp; 3 y " << ls - 1 << " ramp\n  set Fluid pressure = 4 " << dp
        << " ramp; 5 0\nend\n"
        << "subsection Output\n  set Probes = c: 0.5 0.5 0.5\n  set Boundary reports = 5\nend\n";
    return prm.str();
  }
} // namespace

// Requirement: a registered law is a choice of Material/Permeability/Law, its formula in the
// Law's help, and its parameter is listed in a subsection of its own with the default and the
// range its parameters() gives.
TEST(TransportLawRegistry, RegisteredLawIsListed)
{
  register_dummy();
  const std::vector<ParameterDescription> all = parameter_descriptions();
  const ParameterDescription             *law = find(all, "Material/Permeability/Law");
  ASSERT_NE(law, nullptr);
  EXPECT_NE(law->allowed.find("Dummy J squared"), std::string::npos) << law->allowed;
  EXPECT_NE(law->help.find("Dummy J squared: k = k0 J^2 I (a test's)"), std::string::npos)
    << law->help;
  EXPECT_EQ(law->default_value, "J^-2 b"); // the registry's first stays the default
  const ParameterDescription *k0 = find(all, "Material/Permeability/Dummy J squared/k0");
  ASSERT_NE(k0, nullptr);
  EXPECT_EQ(k0->default_value, "0.001");
  EXPECT_NE(k0->allowed.find("10"), std::string::npos) << k0->allowed;
  EXPECT_TRUE(k0->by_owner);
  const std::string reference = parameter_reference(false);
  EXPECT_NE(reference.find("subsection Material/Permeability/Dummy J squared"), std::string::npos);
  // A second law of the same name is refused.
  EXPECT_THROW(materials::add_permeability_law({"Dummy J squared",
                                                [](const materials::TransportQuantity &) {
                                                  return std::make_unique<DummyJSquared>();
                                                }}),
               std::logic_error);
}

// Requirement: the registered law's parameter is read, and a value out of its range is refused
// with a message naming the parameter (with the law's subsection through --set, with its line
// in a file), the value and the range.
TEST(TransportLawRegistry, ParameterIsRangeChecked)
{
  register_dummy();
  const auto message = [](const std::string &text, const std::vector<std::string> &overrides) {
    RunOptions o = quiet_options(text, true, overrides);
    o.check_only = true;
    try
      {
        run(o);
      }
    catch (const InputError &e)
      {
        return std::string(e.what());
      }
    return std::string();
  };
  const std::string slab_text = slab(1.2, 1e-6, "Dummy J squared");
  // Through --set: named with its subsection.
  const std::string set = message(slab_text, {"Material/Permeability/Dummy J squared/k0=20"});
  std::cout << "k0 = 20 by --set: " << set << std::endl;
  for (const std::string part : {"Material/Permeability/Dummy J squared/k0", "20", "0...10"})
    EXPECT_NE(set.find(part), std::string::npos) << "'" << part << "' not in: " << set;
  // In the parameter text: named with its line.
  const std::string text =
    message(slab_text + "subsection Material\n  subsection Permeability\n    subsection Dummy "
                        "J squared\n      set k0 = 20\n    end\n  end\nend\n",
            {});
  std::cout << "k0 = 20 in the text: " << text << std::endl;
  for (const std::string part : {"Line <36>", "k0", "20", "0...10"})
    EXPECT_NE(text.find(part), std::string::npos) << "'" << part << "' not in: " << text;
  EXPECT_EQ(message(slab_text, {"Material/Permeability/Dummy J squared/k0=2e-3"}), "");
}

// Requirement: the assembly uses the registered law with the value read: the steady flux
// through a laterally pre-stretched slab is Q = K_zz dp with K = J C^-1 k0 J^2 (the spatial
// k I pulled back), K_zz = (ls^2 / lz) k0 J^2 at J = ls^2 lz, to 1e-4 (the pressure drop of
// 1e-6 MPa perturbs the homogeneous stretch by ~1e-6). The flux is twice the default k0's
// there: the parameter, not its default, is used.
TEST(TransportLawRegistry, AssemblyUsesTheLaw)
{
  register_dummy();
  const double ls = 1.2, dp = 1e-6, mu = 0.5, lambda = 0.3, k0 = 2e-3;
  // lambda_z from sigma_zz = 0: mu (1 - lz^-2) + lambda ln(ls^2 lz) lz^-2 = 0, by bisection.
  double lo = 0.5, hi = 1.5;
  for (int i = 0; i < 200; ++i)
    {
      const double lz   = 0.5 * (lo + hi);
      const double f    = mu * (1. - 1. / (lz * lz)) + lambda * std::log(ls * ls * lz) / (lz * lz);
      (f > 0 ? hi : lo) = lz;
    }
  const double     lz = 0.5 * (lo + hi);
  const double     J  = ls * ls * lz;
  const RunSummary s =
    run_text(slab(ls, dp, "Dummy J squared"), {"Material/Permeability/Dummy J squared/k0=2e-3"});
  const std::size_t last    = s.boundaries.rows.size() - 1;
  const double      Q       = s.boundaries.at(last, "b5_Q");
  const double      Q_exact = ls * ls / lz * k0 * J * J * dp;
  std::cout << "Dummy J squared: flux " << Q << " vs closed form " << Q_exact << " (rel "
            << (Q - Q_exact) / Q_exact << "), J " << s.probes.at(s.probes.rows.size() - 1, "c_J")
            << " vs " << J << std::endl;
  EXPECT_NEAR(s.probes.at(s.probes.rows.size() - 1, "c_J") / J, 1., 1e-5);
  EXPECT_NEAR(Q / Q_exact, 1., 1e-4);
}

// Requirement: with the registered law, the 3D Jacobian equals central finite differences
// (Sacado differentiates the law's evaluate): below 1e-6 relative, as for the built-in laws
// (tests/jacobian/test_jacobian.cc: FD truncation and round-off give 1.4e-8 to 1.0e-7 there,
// a 0.1 % error in one block 2.7e-6).
TEST(TransportLawRegistry, JacobianWithTheLaw)
{
  register_dummy();
  const std::string text = R"(
subsection Mesh
  set Type = box
  set Box size = 1, 0.8, 1.2
  set Box subdivisions = 1, 1, 2
  set Distortion = 0.25
end
subsection Material
  subsection Ground substance
    set mu = 0.3
    set lambda = 0.5
  end
  subsection Permeability
    set Law = Dummy J squared
    subsection Dummy J squared
      set k0 = 0.05
    end
  end
end
subsection Time
  set End time = 10
  set Initial step = 0.5
end
subsection Load curves
  set Curves = ramp: 0 0, 1 1
end
subsection Boundary conditions
  set Displacement = 0 x 0; 2 y 0; 4 z 0; 1 x 0.15 ramp
  set Pressure = 5 0.05 ramp; 3 0.02 ramp
  set Fluid pressure = 5 0; 0 0.04 ramp
end
)";
  std::string       report;
  const double      e = jacobian_error_text(text, {}, 2, 0.05, &report);
  std::cout << "3D, Dummy J squared: max over blocks |K - K_FD| / max(|K|, |K_FD|) = " << e
            << std::endl;
  EXPECT_LT(e, 1e-6) << report;
}
