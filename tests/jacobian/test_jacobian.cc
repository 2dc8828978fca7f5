// The assembled Jacobian is the exact derivative of the discrete residual: checked against
// central finite differences on distorted cells, 3D and axisymmetric, with deformation,
// pressure gradients, follower pressure and both permeability laws.

#include "../test_cases.h"
#include "../test_support.h"

#include <gtest/gtest.h>

using namespace thrombosim;
using namespace thrombosim::testing;

namespace
{
  /**
   * The Jacobian error of a case (jacobian_error(): the worst field block against the larger
   * of its analytic and finite-difference norms), printed under @p label; below 1e-6, the
   * per-block table in the message otherwise. The FD truncation and round-off at these step
   * sizes give 1.4e-8 to 1.0e-7 over the cases here; a 0.1 % error in one block gives 2.7e-6,
   * a block the assembly leaves out 1 (doc/verification.md).
   */
  void
  expect_consistent(const std::string              &label,
                    const std::string              &text,
                    const std::vector<std::string> &overrides = {},
                    const unsigned int              steps     = 2)
  {
    std::string  report;
    const double e = jacobian_error_text(text, overrides, steps, 0.05, &report);
    std::cout << label << ": max over blocks |K - K_FD| / max(|K|, |K_FD|) = " << e << std::endl;
    EXPECT_LT(e, 1e-6) << label << ", per block:\n" << report;
  }
} // namespace

namespace
{
  // One or two distorted cells, loaded by a follower pressure and a pressure drop, with
  // strain-dependent permeability; Q2/Q1.
  const std::string case_3d = cases::jacobian_box_3d();
} // namespace

// Requirement: 3D Jacobian equals central finite differences to 1e-6 relative (FD truncation
// and round-off are ~1e-9 at these step sizes), for the printed law J^-2 b.
TEST(Jacobian, ThreeDimensionalPrintedLaw)
{
  expect_consistent("3D, J^-2 b", case_3d);
}

// Requirement: the same with the isochoric permeability law.
TEST(Jacobian, ThreeDimensionalIsochoricLaw)
{
  expect_consistent("3D, isochoric", case_3d, {"Material/Permeability/Law=isochoric"});
}

// Requirement: axisymmetric Jacobian (hoop terms, 2 pi r weighting, follower pressure on a
// curved-out surface) equals central finite differences to 1e-6 relative.
TEST(Jacobian, Axisymmetric)
{
  expect_consistent("axisymmetric", cases::jacobian_annulus_axisymmetric());
}

// Requirement: a pure-displacement-degree-1 discretisation (Q1/Q1) is also consistent.
TEST(Jacobian, LinearElements)
{
  expect_consistent("3D Q1/Q1", case_3d, {"Finite element/Displacement degree=1"}, 1);
}

namespace
{
  // Two solutes with strain-dependent diffusivities, large concentrations (so that the osmotic
  // terms are of the size of the mechanical ones), a flow, prescribed concentrations and a
  // solute flux: every u-p-c coupling block is non-zero.
  const char *solutes = R"(
subsection Solutes
  set Names = a, b
  set Temperature = 3000
  subsection a
    set d0 = 2e-2
    set d1 = 3e-2
    set Initial concentration = 0.5
  end
  subsection b
    set d0 = 1e-2
    set d1 = 2e-2
    set Diffusivity law = isochoric
    set Free diffusivity = 0.05
    set Initial concentration = 0.2
  end
end
subsection Boundary conditions
  set Concentration = 5 a 1.0 ramp; 4 b 0.6
  set Solute flux = 1 a 0.01 ramp
end
)";
} // namespace

// Requirement: with two solutes (osmotic coupling, advection, strain-dependent diffusivity of
// both laws) the 3D Jacobian equals central finite differences in every field block to 1e-6.
// (With the first solute's dependence on u left out of the assembly, block a-u is zero in K
// and 7.1e-2 in K_FD: error 1.)
TEST(Jacobian, ThreeDimensionalWithSolutes)
{
  expect_consistent("3D, two solutes", case_3d + solutes);
}

namespace
{
  // The thrombus: fibrin and collagen on the microsphere with fast kinetics (fibres change by
  // O(1) within a step), low true densities (phi_s moves), gamma = 2 and 1, and active stress;
  // plasmin(ogen) and fibroblasts are the solutes a and b, so that every reaction derivative
  // (dS/dC incl. the masses, dS/dc, dphi_s/dC, dphi_s/dc) enters a block.
  const char *thrombus = R"(
subsection Thrombus
  set Fibres = true
  set Plasmin solute = a
  set Fibroblast solute = b
  set Active stress = 0.01
  set Active stress curve = ramp
  subsection Fibrin
    set k1 = 0.2
    set Rate constant = 2
    set Gamma = 2
    set True density = 20
  end
  subsection Collagen
    set k1 = 0.3
    set Rate constant = 0.05
    set True density = 30
  end
end
)";
} // namespace

// Requirement: the same in axisymmetry, without and with the thrombus and its reactions.
TEST(Jacobian, AxisymmetricWithSolutes)
{
  const std::string case_axi = cases::jacobian_annulus_axisymmetric();
  const std::string sol =
    std::string(solutes).replace(std::string(solutes).find("5 a 1.0 ramp; 4 b 0.6"),
                                 21,
                                 "3 a 1.0 ramp; 2 b 0.6");
  expect_consistent("axisymmetric, two solutes", case_axi + sol);
  expect_consistent("axisymmetric thrombus with reactions", case_axi + sol + thrombus);
}

// Requirement: the Jacobian is exact on the cells of a mixture/solid interface too (a solid-only
// region beside a mixture with solutes, axisymmetric, distorted cells).
TEST(Jacobian, RegionInterfaceWithSolutes)
{
  expect_consistent("region interface, one solute", cases::region_interface_with_solute());
}

// Requirement (issue 4, test 3 in the assembled system): with the reactive fibre matrix the 3D
// Jacobian equals central finite differences in every field block to 1e-6 relative. (Without
// the dS/dc coupling the error is 0.2, without dphi_s/dF 1e-2: both are exercised.)
TEST(Jacobian, ThreeDimensionalThrombusWithReactions)
{
  expect_consistent("3D thrombus with reactions", case_3d + solutes + thrombus);
}

namespace
{
  /** Holmes-Mow permeability with both of its strain dependences switched on. */
  const std::vector<std::string> holmes_mow = {"Material/Permeability/Law=Holmes-Mow",
                                               "Material/Permeability/Holmes-Mow/k0=0.05",
                                               "Material/Permeability/Holmes-Mow/kappa=2",
                                               "Material/Permeability/Holmes-Mow/M=1.5"};
} // namespace

// Requirement: with Holmes-Mow permeability k(J, phi_s) the 3D Jacobian equals central finite
// differences to 1e-6 relative (measured 7.2e-8, the FD error as for the paper's laws). (With
// exp(M (J^2 - 1)/2) evaluated at the value of J, so that the law's dk/dJ misses it, the error
// is 5.4e-3.)
TEST(Jacobian, ThreeDimensionalHolmesMow)
{
  expect_consistent("3D, Holmes-Mow", case_3d, holmes_mow);
}

// Requirement: the same with the reactions, where phi_s changes with the fibres, so that the
// law's dependence on phi_s is chained through dphi_s/dF and dphi_s/dc into every block
// (measured 4.0e-8; with phi_s taken at its value in the law, 7.4e-4 in block a-b, where the
// case without reactions still passes).
TEST(Jacobian, ThreeDimensionalThrombusWithHolmesMow)
{
  expect_consistent("3D thrombus, Holmes-Mow", case_3d + solutes + thrombus, holmes_mow);
}

// Requirement: with the dead-load traction (Boundary conditions/Traction) the Jacobian still
// equals central finite differences to 1e-6 relative: the load adds to the residual only, so
// an assembly that made it depend on the state without its derivative would fail here. 3D
// beside the follower pressure, and axisymmetric on faces of the mixture and of the solid
// region (z = 0.6 spans both, r = 0.7 is the solid's).
TEST(Jacobian, Traction)
{
  expect_consistent("3D, traction",
                    case_3d,
                    {"Boundary conditions/Traction=5 x 0.03 ramp; 5 z -0.02 ramp; 3 y 0.01"});
  const std::string regions = cases::region_interface_axisymmetric() + R"(
subsection Boundary conditions
  set Displacement = 2 z 0
  set Traction = 1 r 0.03 ramp; 1 z 0.02 ramp; 3 r 0.02 ramp; 3 z 0.04 ramp
  set Fluid pressure = 3 0
end
)";
  expect_consistent("axisymmetric regions, traction", regions);
}

// Requirement (issue 27): with BDF2 (the checked step is the third, omega = 1: the storage
// enters as S - (4/3 S_n - 1/3 S_{n-1}), the fluxes weigh dt_eff = 2 dt / 3) the Jacobian
// equals central finite differences too, with the thrombus's reactions and the solutes.
TEST(Jacobian, ThreeDimensionalThrombusWithBdf2)
{
  expect_consistent("3D thrombus with reactions, BDF2",
                    case_3d + solutes + thrombus,
                    {"Time/Integrator=BDF2", "Thrombus/Reaction integration=trapezoidal"});
}
