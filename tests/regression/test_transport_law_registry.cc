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

#include "../test_cases.h"
#include "../test_support.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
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

  /** The pre-stretched slab (tests/test_cases.h) with its permeability law @p law. */
  std::string
  slab(const std::string &law)
  {
    return cases::PrestretchedSlab().text(law);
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
  const std::string slab_text = slab("Dummy J squared");
  // Through --set: named with its subsection.
  const std::string set = message(slab_text, {"Material/Permeability/Dummy J squared/k0=20"});
  std::cout << "k0 = 20 by --set: " << set << std::endl;
  for (const std::string part : {"Material/Permeability/Dummy J squared/k0", "20", "0...10"})
    EXPECT_NE(set.find(part), std::string::npos) << "'" << part << "' not in: " << set;
  // In the parameter text: named with its line, the fourth of those appended to the case.
  const std::string text =
    message(slab_text + "subsection Material\n  subsection Permeability\n    subsection Dummy "
                        "J squared\n      set k0 = 20\n    end\n  end\nend\n",
            {});
  std::cout << "k0 = 20 in the text: " << text << std::endl;
  const std::string line =
    "Line <" + std::to_string(std::count(slab_text.begin(), slab_text.end(), '\n') + 4) + ">";
  for (const std::string &part :
       {line, std::string("k0"), std::string("20"), std::string("0...10")})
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
  const cases::PrestretchedSlab slab_case;
  const double                  ls = slab_case.ls, dp = slab_case.dp, k0 = 2e-3;
  const double                  lz = slab_case.lambda_z();
  const double                  J  = ls * ls * lz;
  const RunSummary              s =
    run_text(slab("Dummy J squared"), {"Material/Permeability/Dummy J squared/k0=2e-3"});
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
  std::string  report;
  const double e = jacobian_error_text(cases::jacobian_box_3d(),
                                       {"Material/Permeability/Law=Dummy J squared",
                                        "Material/Permeability/Dummy J squared/k0=0.05"},
                                       2,
                                       0.05,
                                       &report);
  std::cout << "3D, Dummy J squared: max over blocks |K - K_FD| / max(|K|, |K_FD|) = " << e
            << std::endl;
  EXPECT_LT(e, 1e-6) << report;
}
