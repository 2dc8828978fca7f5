#pragma once

// The cases more than one test runs, each written once: the Jacobian tests' distorted 3D box
// and axisymmetric annulus, the axisymmetric mixture beside a solid region, and the laterally
// pre-stretched slab of the permeation closed forms. A test adds the sections it needs after
// the case's text (a later `set` of a parameter wins, a section may be entered again).

#include <cmath>
#include <sstream>
#include <string>

namespace thrombosim::testing::cases
{
  /**
   * Two distorted cells of a 1 x 0.8 x 1.2 box (Q2/Q1, the 3D Jacobian tests), loaded by a
   * follower pressure and a pressure drop, with strain-dependent permeability: u_x = 0.15 on
   * boundary 1, pressure 0.05 on 5 and 0.02 on 3, p = 0.04 on 0, all ramped over 1 s.
   */
  inline std::string
  jacobian_box_3d()
  {
    return R"(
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
  }

  /**
   * The axisymmetric Jacobian tests' annulus 0.3 < r < 1, 0 < z < 1 on 2 x 2 distorted cells,
   * compressed axially (u_z = -0.1 on 3), a follower pressure on both surfaces (0.05 on 0,
   * 0.02 on 1) and a pressure drop (p = 0.03 on 0), all ramped over 1 s.
   */
  inline std::string
  jacobian_annulus_axisymmetric()
  {
    return R"(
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
  }

  /**
   * An axisymmetric mixture core, 0 < r < 0.45, beside a solid-only region 1 (the wall), 0.45
   * < r < 0.7, 0 < z < 0.6, on 3 x 2 distorted cells, with the ramp load curve; no boundary
   * conditions (each test gives its own: ids 0 r = 0, 1 r = 0.7, 2 z = 0, 3 z = 0.6, 100 the
   * mixture/solid interface).
   */
  inline std::string
  region_interface_axisymmetric()
  {
    return R"(
subsection Problem
  set Geometry = axisymmetric
end
subsection Mesh
  set Type = box
  set Box size = 0.7, 0.6
  set Box subdivisions = 3, 2
  set Distortion = 0.2
  set Region boxes = 1: 0.45 0.7 0 0.6
  set Solid regions = 1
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
)";
  }

  /**
   * region_interface_axisymmetric() with a solute a (large concentrations, so that the osmotic
   * terms are of the size of the mechanical ones), u_r = 0 on r = 0.7 and u_z = 0 on z = 0, a
   * follower pressure and the drained top z = 0.6, c_a prescribed there and on the interface.
   */
  inline std::string
  region_interface_with_solute()
  {
    return region_interface_axisymmetric() + R"(
subsection Solutes
  set Names = a
  set Temperature = 3000
  subsection a
    set d0 = 2e-2
    set d1 = 3e-2
    set Initial concentration = 0.5
  end
end
subsection Boundary conditions
  set Displacement = 1 r 0; 2 z 0
  set Pressure = 3 0.05 ramp
  set Fluid pressure = 3 0
  set Concentration = 3 a 1.0 ramp; 100 a 0.8 ramp
end
)";
  }

  /**
   * Steady permeation through a laterally pre-stretched slab: a unit block stretched to ls in
   * x and y (boundaries 1 and 3, ramped over 1 s), free in z, drained through z by a pressure
   * drop dp from boundary 4 to 5, run to steady state; the probe c at its centre, the
   * boundary report of 5 (its outflow b5_Q).
   */
  struct PrestretchedSlab
  {
    double ls = 1.2, dp = 1e-6;    // lateral stretch (-), pressure drop (MPa)
    double mu = 0.5, lambda = 0.3; // ground substance (MPa)
    double p0 = 0.5e-3, p1 = 1e-3; // Material/Permeability p0, p1 (mm^4/(N s))

    /**
     * The axial stretch of the homogeneous state, from sigma_zz = 0:
     * mu (1 - lz^-2) + lambda ln(ls^2 lz) lz^-2 = 0, by bisection on [0.5, 1.5].
     */
    double
    lambda_z() const
    {
      double lo = 0.5, hi = 1.5;
      for (int i = 0; i < 200; ++i)
        {
          const double lz = 0.5 * (lo + hi);
          const double f = mu * (1. - 1. / (lz * lz)) + lambda * std::log(ls * ls * lz) / (lz * lz);
          (f > 0 ? hi : lo) = lz;
        }
      return 0.5 * (lo + hi);
    }

    /** The case with Material/Permeability/Law = @p law. */
    std::string
    text(const std::string &law) const
    {
      std::ostringstream prm;
      prm << R"(
subsection Mesh
  set Type = box
  set Box size = 1, 1, 1
  set Box subdivisions = 1, 1, 1
end
subsection Material
  subsection Ground substance
    set mu = )"
          << mu << R"(
    set lambda = )"
          << lambda << R"(
  end
  subsection Permeability
    set Law = )"
          << law << R"(
    set p0 = )"
          << p0 << R"(
    set p1 = )"
          << p1 << R"(
  end
end
subsection Time
  set End time = 100000
  set Initial step = 0.1
  set Maximum step = 10000
  set Growth factor = 2
  set Easy iterations = 10
end
subsection Load curves
  set Curves = ramp: 0 0, 1 1
end
subsection Boundary conditions
  set Displacement = 0 x 0; 2 y 0; 4 z 0; 1 x )"
          << ls - 1 << R"( ramp; 3 y )" << ls - 1 << R"( ramp
  set Fluid pressure = 4 )"
          << dp << R"( ramp; 5 0
end
subsection Output
  set Probes = c: 0.5 0.5 0.5
  set Boundary reports = 5
end
)";
      return prm.str();
    }
  };
} // namespace thrombosim::testing::cases
