// Newton's Jacobian reuse (Newton/Jacobian reuse, solvers/jacobian_reuse.h) on a finite-strain
// consolidation: the same answers as the exact Jacobian within Newton's tolerances, with
// fewer factorisations and Jacobian assemblies.

#include "../test_support.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

using namespace thrombosim;
using namespace thrombosim::testing;

namespace
{
  // An axisymmetric confined column (E = 1 MPa, nu = 0, k = 1e-3 mm^4/(N s), h = 1 mm),
  // compressed by 20 % from its drained top over 100 s and held to 300 s: finite strain, and
  // a Dirichlet increment in every step of the ramp (the inhomogeneous constraints of the
  // steps' first iterates). Ids: 1 mantle, 2 bottom, 3 top. Fixed steps of 5 s, so that the
  // runs compared take the same steps whatever their Newton iterations.
  const char *ramp_column = R"(
subsection Problem
  set Geometry = axisymmetric
end
subsection Mesh
  set Type = box
  set Box size = 0.25, 1
  set Box subdivisions = 1, 10
end
subsection Material
  set Solid volume fraction = 0.2
  subsection Ground substance
    set mu = 0.5
    set lambda = 0
  end
  subsection Permeability
    set p0 = 1e-3
    set p1 = 0
  end
end
subsection Time
  set End time = 300
  set Initial step = 5
  set Maximum step = 5
  set Growth factor = 1
end
subsection Load curves
  set Curves = ramp: 0 0, 100 1
end
subsection Boundary conditions
  set Displacement = 1 r 0; 2 z 0; 3 z -0.2 ramp
  set Fluid pressure = 3 0
end
subsection Output
  set Probes = bottom: 0 0; mid: 0 0.5
  set Boundary reports = 3
end
)";

  /** max over rows of |a - b| in @p column of @p table, over the largest |b|. */
  double
  relative_difference(const Table &a, const Table &b, const std::string &column)
  {
    double diff = 0., scale = 0.;
    EXPECT_EQ(a.rows.size(), b.rows.size()) << column;
    for (std::size_t r = 0; r < std::min(a.rows.size(), b.rows.size()); ++r)
      {
        EXPECT_EQ(a.at(r, "time"), b.at(r, "time"));
        diff  = std::max(diff, std::abs(a.at(r, column) - b.at(r, column)));
        scale = std::max(scale, std::abs(b.at(r, column)));
      }
    return diff / std::max(scale, 1e-300);
  }
} // namespace

// Requirement: with the Jacobian kept within a step and across steps, the finite-strain ramp
// gives the exact Jacobian's reaction force and pore pressures within Newton's tolerances, in
// the same steps, with fewer factorisations and fewer Jacobian assemblies; the exact Jacobian
// factorises once per Newton iteration.
TEST(JacobianReuse, FiniteStrainRampSameAnswerFewerFactorisations)
{
  const RunSummary exact = run_text(ramp_column);
  EXPECT_EQ(exact.factorisations, exact.newton_iterations);
  for (const std::string scope : {"within step", "across steps"})
    {
      const RunSummary reuse = run_text(ramp_column, {"Newton/Jacobian reuse=" + scope});
      const double     dF    = relative_difference(reuse.boundaries, exact.boundaries, "b3_Fz");
      const double     dp    = std::max(relative_difference(reuse.probes, exact.probes, "bottom_p"),
                                 relative_difference(reuse.probes, exact.probes, "mid_p"));
      std::cout << scope << ": " << reuse.factorisations << " factorisations, "
                << reuse.jacobian_assemblies << " Jacobian assemblies, " << reuse.newton_iterations
                << " Newton iterations (exact Jacobian: " << exact.factorisations << ", "
                << exact.jacobian_assemblies << ", " << exact.newton_iterations
                << "); reaction differs by " << dF << " of its peak, pressures by " << dp
                << std::endl;
      EXPECT_EQ(reuse.steps, exact.steps) << scope;
      EXPECT_EQ(reuse.failed_steps, 0u) << scope;
      // Both runs stop each step once the updates are below 1e-8 of each field's scale (and
      // the residuals below 1e-8 of the run's first): their answers differ by a few times
      // that; 1e-6 leaves two orders of magnitude, and a wrong Jacobian reuse (a stale
      // Dirichlet increment, an unconverged step) differs by far more.
      EXPECT_LT(dF, 1e-6) << scope;
      EXPECT_LT(dp, 1e-6) << scope;
      EXPECT_LT(reuse.factorisations, exact.factorisations) << scope;
      EXPECT_LT(reuse.jacobian_assemblies, exact.jacobian_assemblies) << scope;
    }
}
