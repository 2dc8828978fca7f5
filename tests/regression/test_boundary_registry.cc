// The boundary-condition registry (issue 26): a kind registered from outside the library (a
// dummy, here in the test only) gets its parameter, the framework's checks of its entries
// (boundary id on the mesh, load curve defined) with messages naming the kind and the entry,
// and its face term in the assembly, without a line anywhere else.

#include <thrombosim/assembly/boundary_condition.h>
#include <thrombosim/base/exceptions.h>

#include "../test_support.h"

#include <gtest/gtest.h>

using namespace thrombosim;
using namespace thrombosim::testing;

namespace
{
  /** A dummy face kind: an outward fluid flux q through the face, R_f += dt int df q dA. */
  template <int dim>
  class DummyOutflow final : public BoundaryCondition<dim>
  {
  public:
    bool
    has_face_term() const override
    {
      return true;
    }

    void
    face_term(const FaceLoad       &load,
              const FacePoint<dim> &p,
              const bool,
              dealii::FullMatrix<double> &,
              dealii::Vector<double> &rhs) const override
    {
      for (unsigned int i = 0; i < p.comp.size(); ++i)
        if (p.comp[i] == dim)
          rhs(i) -= p.dt * p.fv.shape_value(i, p.q) * load.begin()->second * p.w;
    }
  };

  void
  register_dummy()
  {
    static const bool done = [] {
      register_boundary_condition({"Dummy outflow",
                                   "A test's outward fluid flux 'id value [curve]; ...' [mm/s].",
                                   BoundaryComponent::none,
                                   false,
                                   &create_2d<DummyOutflow>,
                                   &create_3d<DummyOutflow>});
      return true;
    }();
    (void)done;
  }

  /** A drained unit block; @p dummy is the value of Boundary conditions/Dummy outflow. */
  std::string
  block(const std::string &dummy)
  {
    return R"(
subsection Mesh
  set Type = box
  set Box size = 1, 1, 1
  set Box subdivisions = 1, 1, 1
end
subsection Time
  set End time = 2
  set Initial step = 1
end
subsection Load curves
  set Curves = ramp: 0 0, 1 1
end
subsection Boundary conditions
  set Displacement = 0 x 0; 2 y 0; 4 z 0
  set Fluid pressure = 1 0
  set Dummy outflow = )" +
           dummy + R"(
end
subsection Output
  set Boundary reports = 5
end
)";
  }

  std::string
  input_error(const std::string &text)
  {
    try
      {
        run_text(text);
      }
    catch (const InputError &e)
      {
        return e.what();
      }
    return "";
  }

  void
  expect_contains(const std::string &message, const std::vector<std::string> &parts)
  {
    EXPECT_FALSE(message.empty());
    for (const std::string &p : parts)
      EXPECT_NE(message.find(p), std::string::npos) << "'" << p << "' not in: " << message;
  }
} // namespace

// Requirement: the framework checks a registered kind's entries as it checks the built-in
// ones: a boundary id the mesh does not have and a load curve that is not defined are input
// errors naming the kind and the entry, not a load that silently does nothing.
TEST(BoundaryRegistry, ChecksApplyToARegisteredKind)
{
  register_dummy();
  const std::string wrong_id = input_error(block("9 1e-3"));
  std::cout << wrong_id << std::endl;
  expect_contains(wrong_id,
                  {"Boundary conditions/Dummy outflow", "entry '9 1e-3'", "no boundary id 9"});
  const std::string wrong_curve = input_error(block("5 1e-3 nocurve"));
  std::cout << wrong_curve << std::endl;
  expect_contains(wrong_curve,
                  {"Boundary conditions/Dummy outflow", "entry '5 1e-3 nocurve'", "'nocurve'"});
  const std::string malformed = input_error(block("5"));
  expect_contains(malformed, {"Boundary conditions/Dummy outflow", "must read 'id value [curve]'"});
}

// Requirement: a registered kind's face term is assembled: the block is impermeable but for
// the dummy outflow q(t) through its top face (area 1), so the fluid volume int (J - phi_s) dV
// falls by the sum of dt q(t_n) over the steps (backward Euler; the Darcy terms cancel in the
// sum of the fluid rows, exact up to the Newton tolerance), as with the built-in Fluid flux.
TEST(BoundaryRegistry, FaceTermOfARegisteredKindIsAssembled)
{
  register_dummy();
  const double     q = 1e-3;
  const RunSummary s = run_text(block("5 1e-3 ramp"), {"Boundary conditions/Fluid pressure="});
  double           outflow = 0.;
  for (std::size_t k = 1; k < s.amounts.rows.size(); ++k)
    {
      const double t = s.amounts.at(k, "time");
      outflow += (t - s.amounts.at(k - 1, "time")) * q * std::min(t, 1.);
    }
  const std::size_t last = s.amounts.rows.size() - 1;
  const double      lost = s.amounts.at(0, "fluid_volume") - s.amounts.at(last, "fluid_volume");
  std::cout << "fluid volume lost " << lost << ", prescribed outflow " << outflow
            << " (t = " << s.amounts.at(0, "time") << " to " << s.amounts.at(last, "time") << ")"
            << std::endl;
  EXPECT_GT(outflow, 1e-3);
  EXPECT_NEAR(lost, outflow, 1e-12);
  const RunSummary builtin =
    run_text(block(""),
             {"Boundary conditions/Fluid pressure=", "Boundary conditions/Fluid flux=5 1e-3 ramp"});
  EXPECT_EQ(builtin.amounts.at(last, "fluid_volume"), s.amounts.at(last, "fluid_volume"));
}
