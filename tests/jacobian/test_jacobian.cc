// The assembled Jacobian is the exact derivative of the discrete residual: checked against
// central finite differences on distorted cells, 3D and axisymmetric, with deformation,
// pressure gradients, follower pressure and both permeability laws.

#include "../test_support.h"

#include <gtest/gtest.h>

using namespace thrombosim;
using namespace thrombosim::testing;

namespace
{
  // One or two distorted cells, loaded by a follower pressure and a pressure drop, with
  // strain-dependent permeability; Q2/Q1.
  const char *case_3d = R"(
subsection Problem
  set Geometry = 3d
end
subsection Mesh
  set Type = box
  set Box size = 1, 0.8, 1.2
  set Box subdivisions = 1, 1, 2
  set Distortion = 0.25
end
subsection Material
  set Solid volume fraction = 0.2
  subsection Ground substance
    set mu = 0.3
    set lambda = 0.5
  end
  subsection Permeability
    set p0 = 0.02
    set p1 = 0.05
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
} // namespace

// Requirement: 3D Jacobian equals central finite differences to 1e-6 relative (FD truncation
// and round-off are ~1e-9 at these step sizes), for the printed law J^-2 b.
TEST(Jacobian, ThreeDimensionalPrintedLaw)
{
  const double e = jacobian_error_text(case_3d, {}, 2, 0.05);
  std::cout << "3D, J^-2 b: max over blocks |K - K_FD| / max |K| = " << e << std::endl;
  EXPECT_LT(e, 1e-6);
}

// Requirement: the same with the isochoric permeability law.
TEST(Jacobian, ThreeDimensionalIsochoricLaw)
{
  const double e = jacobian_error_text(case_3d, {"Material/Permeability/Law=isochoric"}, 2, 0.05);
  std::cout << "3D, isochoric: max over blocks |K - K_FD| / max |K| = " << e << std::endl;
  EXPECT_LT(e, 1e-6);
}

// Requirement: axisymmetric Jacobian (hoop terms, 2 pi r weighting, follower pressure on a
// curved-out surface) equals central finite differences to 1e-6 relative.
TEST(Jacobian, Axisymmetric)
{
  const char  *case_axi = R"(
subsection Problem
  set Geometry = axisymmetric
end
subsection Mesh
  set Type = annulus
  set Inner radius = 0.3
  set Outer radius = 1.0
  set Length = 1.0
  set Radial cells = 2
  set Axial cells = 2
  set Distortion = 0.25
end
subsection Material
  subsection Ground substance
    set mu = 0.3
    set lambda = 0.5
  end
  subsection Permeability
    set p0 = 0.02
    set p1 = 0.05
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
  set Displacement = 2 z 0; 3 z -0.1 ramp
  set Pressure = 0 0.05 ramp; 1 0.02 ramp
  set Fluid pressure = 1 0; 0 0.03 ramp
end
)";
  const double e        = jacobian_error_text(case_axi, {}, 2, 0.05);
  std::cout << "axisymmetric: max over blocks |K - K_FD| / max |K| = " << e << std::endl;
  EXPECT_LT(e, 1e-6);
}

// Requirement: a pure-displacement-degree-1 discretisation (Q1/Q1) is also consistent.
TEST(Jacobian, LinearElements)
{
  const double e = jacobian_error_text(case_3d, {"Finite element/Displacement degree=1"}, 1, 0.05);
  std::cout << "3D Q1/Q1: max over blocks |K - K_FD| / max |K| = " << e << std::endl;
  EXPECT_LT(e, 1e-6);
}
