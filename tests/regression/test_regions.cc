// Regions: a mixture core inside a solid-only tube (the thrombus in its vein). No fluid or
// solute crosses their interface unless a concentration is prescribed on it, and one switched
// on at t1 enters only after t1.

#include "../test_support.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

using namespace thrombosim;
using namespace thrombosim::testing;

namespace
{
  // Axisymmetric: core r < 0.6 (mixture), tube 0.6 < r < 0.7 (material id 1, solid only),
  // z in [0, 1]. Ids: 1 outer wall surface, 2 bottom (symmetry), 3 top (blood: pressure,
  // free draining, plasmin), 100 the interface (fibroblasts from t1 = 5 s).
  std::string
  vessel(const std::string &extra = "")
  {
    return R"(
subsection Problem
  set Geometry = axisymmetric
end
subsection Mesh
  set Type = box
  set Box size = 0.7, 1
  set Box subdivisions = 7, 8
  set Region boxes = 1: 0.6 0.7 0 1
  set Solid regions = 1
  set Interface id = 100
end
subsection Material
  subsection Ground substance
    set mu = 0.05
    set lambda = 0.1
  end
  subsection Permeability
    set p0 = 5e-3
    set p1 = 0
  end
  subsection Solid region
    set mu = 0.1
    set lambda = 0.4
  end
end
subsection Solutes
  set Names = pl, fb
  subsection pl
    set d0 = 2.5e-3
    set d1 = 0.5e-4
    set Initial concentration = 1.875e-4
  end
  subsection fb
    set d0 = 1e-3
    set d1 = 0
  end
end
subsection Newton
  set Residual tolerance = 1e-9
  set Absolute residual = 1e-17
end
subsection Time
  set End time = 40
  set Initial step = 0.5
  set Maximum step = 4
  set Must points = 5
end
subsection Load curves
  set Curves = ramp: 0 0, 2 1; day7: 0 0, 5 0, 5 1
end
subsection Boundary conditions
  set Displacement = 1 r 0; 1 z 0; 2 z 0
  set Pressure = 3 0.002 ramp
  set Fluid pressure = 3 0
  set Concentration = 3 pl 2.5e-3; 100 fb 1e-8 day7
end
subsection Output
  set Probes = axis: 0 0.5; near_wall: 0.58 0.5; wall: 0.65 0.5
  set Boundary reports = 3
end
)" + extra;
  }
} // namespace

// Requirement: the fluid volume and the plasmin amount of the core change exactly by what
// flows through the blood surface (z = 1): nothing crosses the core/tube interface (1e-9
// relative: the discrete balance at Newton tolerance).
TEST(Regions, InterfaceIsImpermeable)
{
  const RunSummary s         = run_text(vessel());
  double           fluid_out = 0., pl_out = 0.;
  for (std::size_t r = 1; r < s.boundaries.rows.size(); ++r)
    {
      const double dt = s.boundaries.at(r, "time") - s.boundaries.at(r - 1, "time");
      fluid_out += dt * s.boundaries.at(r, "b3_Q");
      pl_out += dt * s.boundaries.at(r, "b3_pl_Q");
    }
  const std::size_t last = s.amounts.rows.size() - 1;
  const double      dV   = s.amounts.at(last, "fluid_volume") - s.amounts.at(0, "fluid_volume");
  const double      dpl  = s.amounts.at(last, "pl") - s.amounts.at(0, "pl");
  std::cout << "core fluid volume change " << dV << " vs -outflow " << -fluid_out
            << "; plasmin change " << dpl << " vs -outflow " << -pl_out << "; wall displacement "
            << s.probes.at(last, "wall_ur") << std::endl;
  EXPECT_GT(std::abs(dV), 1e-5);  // the core did consolidate
  EXPECT_GT(std::abs(dpl), 1e-6); // plasmin did enter
  EXPECT_LT(std::abs(dV + fluid_out), 1e-9 * std::abs(dV));
  EXPECT_LT(std::abs(dpl + pl_out), 1e-9 * std::abs(dpl));
  // The tube moves with the core (shared nodes): its displacement is not zero.
  EXPECT_GT(std::abs(s.probes.at(last, "wall_uz")), 1e-6);
}

// Requirement: fibroblasts prescribed on the interface from t1 = 5 s enter the core only
// after t1 (exactly zero before), and then reach the core near the wall first.
TEST(Regions, InterfaceConcentrationSwitchesOnAtT1)
{
  const RunSummary s          = run_text(vessel());
  bool             seen_after = false;
  for (std::size_t r = 0; r < s.amounts.rows.size(); ++r)
    {
      const double t = s.amounts.at(r, "time");
      if (t <= 5.)
        {
          EXPECT_EQ(s.amounts.at(r, "fb"), 0.) << "t = " << t;
        }
      else
        {
          EXPECT_GT(s.amounts.at(r, "fb"), 0.) << "t = " << t;
          seen_after = true;
        }
    }
  EXPECT_TRUE(seen_after);
  const std::size_t last = s.probes.rows.size() - 1;
  std::cout << "fibroblasts at t = " << s.probes.at(last, "time") << ": near wall "
            << s.probes.at(last, "near_wall_fb") << ", axis " << s.probes.at(last, "axis_fb")
            << std::endl;
  EXPECT_GT(s.probes.at(last, "near_wall_fb"), s.probes.at(last, "axis_fb"));
  EXPECT_GT(s.probes.at(last, "near_wall_fb"), 1e-9);
}

// Requirement: initial concentrations can be given per region; the amounts at t = 0 are those
// of each region's volume: (1 - phi0) c V per region, exact for these box-aligned regions.
TEST(Regions, InitialConcentrationPerRegion)
{
  RunOptions o;
  o.is_text          = true;
  o.quiet            = true;
  o.input            = R"(
subsection Mesh
  set Type = box
  set Box size = 1, 1, 1
  set Box subdivisions = 2, 1, 1
  set Region boxes = 2: 0.5 1 0 1 0 1
end
subsection Solutes
  set Names = s
  subsection s
    set d0 = 1e-3
    set Initial concentration = 1e-3
    set Initial concentration by region = 2 4e-3
  end
end
subsection Boundary conditions
  set Displacement = 0 x 0; 2 y 0; 4 z 0
  set Fluid pressure = 5 0
end
subsection Time
  set End time = 1e-9
  set Initial step = 1e-9
  set Minimum step = 1e-9
end
)";
  o.overrides        = {"Output/Directory="};
  const RunSummary s = run(o);
  // The nodes at x = 0.5 belong to the region's cell and take its value, so with Q1 the first
  // cell ramps from 1e-3 (x = 0) to 4e-3 (x = 0.5) and the second holds 4e-3.
  const double first = 0.8 * 0.5 * (1e-3 + 4e-3) / 2., second = 0.8 * 0.5 * 4e-3;
  EXPECT_NEAR(s.amounts.at(0, "s"), first + second, 1e-15);
  // Two mixture regions: the amounts are also reported per region.
  EXPECT_NEAR(s.amounts.at(0, "s@0"), first, 1e-15);
  EXPECT_NEAR(s.amounts.at(0, "s@2"), second, 1e-15);
  EXPECT_NEAR(s.amounts.at(0, "fluid_volume@2"), 0.8 * 0.5, 1e-14);
}

// Requirement (summary.csv's detachment indicators): a mixture block (x < 1) bonded to a
// solid block (x > 1), pressed by a follower pressure p on x = 2, every other face on rollers
// (confined: uniaxial strain, so that each block is homogeneous whatever its material) and
// the fluid draining at x = 0. At equilibrium both blocks carry sigma_xx = -p (the balance of
// forces): the interface carries the normal traction -p (compression) and no shear.
TEST(Regions, InterfaceTractionOfAUniaxialStack)
{
  const RunSummary  s      = run_text(R"(
subsection Problem
  set Geometry = 3d
end
subsection Mesh
  set Type = box
  set Box size = 2, 1, 1
  set Box subdivisions = 4, 1, 1
  set Region boxes = 1: 1 2 0 1 0 1
  set Solid regions = 1
  set Interface id = 100
end
subsection Material
  subsection Ground substance
    set mu = 0.05
    set lambda = 0.1
  end
  subsection Permeability
    set p0 = 1
    set p1 = 0
  end
  subsection Solid region
    set mu = 0.2
    set lambda = 0.3
  end
end
subsection Newton
  set Residual tolerance = 1e-10
  set Absolute residual = 1e-18
end
subsection Time
  set End time = 200
  set Initial step = 1
  set Maximum step = 20
end
subsection Load curves
  set Curves = ramp: 0 0, 5 1
end
subsection Boundary conditions
  set Displacement = 0 x 0; 2 y 0; 3 y 0; 4 z 0; 5 z 0
  set Pressure = 1 0.01 ramp
  set Fluid pressure = 0 0
end
)");
  const std::size_t last   = s.amounts.rows.size() - 1;
  const double      normal = s.amounts.at(last, "interface_max_normal");
  const double      shear  = s.amounts.at(last, "interface_max_shear");
  std::cout << "interface normal traction " << normal << " (closed form -0.01), shear " << shear
            << "; at t = " << s.amounts.at(1, "time") << " "
            << s.amounts.at(1, "interface_max_normal") << std::endl;
  EXPECT_NEAR(normal, -0.01, 1e-8);
  EXPECT_LT(shear, 1e-10);
  // During the ramp the load is smaller: the column follows the state, it is not a constant.
  EXPECT_GT(s.amounts.at(1, "interface_max_normal"), -0.005);
  EXPECT_LT(s.amounts.at(1, "interface_max_normal"), -0.0005);
}

// Requirement (summary.csv's stiffness index): on the undeformed vessel the mid-plane axial
// modulus is the ground substance's c_zzzz at F = I, lambda + 2 mu.
TEST(Regions, MidplaneModulusOfTheUndeformedVessel)
{
  for (const char *geometry : {"axisymmetric", "3d"})
    {
      const RunSummary s       = run_text(std::string(R"(
subsection Problem
  set Geometry = )") + geometry + R"(
end
subsection Mesh
  set Type = vessel
  set Solid regions = 1
  set Interface id = 100
  subsection Vessel
    set Thrombus radial cells = 2
    set Wall radial cells     = 1
    set Thrombus axial cells  = 2
    set Wall axial cells      = 1
  end
end
subsection Material
  subsection Ground substance
    set mu = 0.03
    set lambda = 0.07
  end
end
subsection Time
  set End time = 1
  set Initial step = 1
end
subsection Boundary conditions
  set Displacement = )" +
                                    std::string(std::string(geometry) == "3d" ?
                                                  "0 z 0; 5 x 0; 5 y 0; 5 z 0; 6 x 0; 7 y 0" :
                                                  "0 z 0; 5 r 0; 5 z 0") +
                                    R"(
  set Fluid pressure = 2 0
end
)");
      const double     modulus = s.amounts.at(0, "axial_modulus_midplane");
      std::cout << geometry << ": mid-plane axial modulus " << modulus << " (lambda + 2 mu = 0.13)"
                << std::endl;
      EXPECT_NEAR(modulus, 0.13, 1e-12) << geometry;
      EXPECT_NEAR(s.amounts.at(0, "interface_max_normal"), 0., 1e-14) << geometry;
    }
}
