/**
 * @file
 * The Linear solver and Newton sections as the solvers' settings (io/solver_parameters.h).
 */

#include <thrombosim/base/text.h>
#include <thrombosim/io/solver_parameters.h>

#include <string>

namespace thrombosim
{
  namespace
  {
    /** The solid regions' K/G from which auto does not choose amg (linear_solver_settings). */
    constexpr double max_amg_bulk_ratio = 100.;
  } // namespace



  LinearSolver::Settings
  linear_solver_settings(const Parameters &par)
  {
    LinearSolver::Settings s;
    using Method     = LinearSolver::Settings::Method;
    s.method         = par.solver.type == "iterative" ? Method::iterative :
                       par.solver.type == "klu"       ? Method::klu :
                       par.solver.type == "mumps"     ? Method::mumps :
                       par.solver.type == "amg"       ? Method::amg :
                       par.solver.type == "direct"    ? Method::direct :
                                                        Method::automatic;
    s.tolerance      = par.solver.tolerance;
    s.max_iterations = par.solver.max_iterations;
    s.amg_threshold  = par.axisymmetric ? par.solver.amg_above_axisymmetric : par.solver.amg_above;
    s.amg_reuse      = par.solver.amg_reuse;
    s.p_multigrid    = par.solver.amg_p_multigrid;
    if (!par.mesh.solid_regions.empty())
      {
        // A nearly incompressible wall: on the default 3D thrombus mesh FGMRES with the
        // field-split AMG does not converge at K/G = 100 (nor at the paper's 1e4), with
        // either displacement preconditioner; at K/G = 10 it does (doc/performance.md). So
        // auto takes the direct solver at every size instead of finding out.
        const auto  &w         = par.solid_region;
        const bool   decoupled = w.law == Parameters::SolidRegion::Law::decoupled_neo_hookean;
        const double G         = decoupled ? w.decoupled.G : w.mu;
        const double K         = decoupled ? w.decoupled.K : w.lambda + 2. * w.mu / 3.;
        if (K >= max_amg_bulk_ratio * G)
          s.amg_unsuited = "the solid region is nearly incompressible (K/G = " + scientific(K / G) +
                           " >= " + scientific(max_amg_bulk_ratio) +
                           "), where the field-split AMG does not converge";
      }
    return s;
  }



  LinearSolverChoice
  linear_solver_choice(const Parameters   &par,
                       const unsigned long n_dofs,
                       const unsigned int  n_ranks)
  {
    LinearSolver::Settings solver = linear_solver_settings(par);
    const auto             method = LinearSolver::resolve(solver, n_dofs, n_ranks, true);
    LinearSolverChoice     choice;
    choice.name = LinearSolver::name(method);
    // Said only where what is known against amg kept auto from it.
    const std::string unsuited = solver.amg_unsuited;
    solver.amg_unsuited.clear();
    if (!unsuited.empty() && method != LinearSolver::Settings::Method::amg &&
        LinearSolver::resolve(solver, n_dofs, n_ranks, true) == LinearSolver::Settings::Method::amg)
      choice.amg_unsuited = unsuited;
    return choice;
  }



  NewtonSolver::Settings
  newton_settings(const Parameters &par)
  {
    NewtonSolver::Settings s;
    s.max_iterations     = par.newton.max_iterations;
    s.residual_tolerance = par.newton.residual_tolerance;
    s.update_tolerance   = par.newton.update_tolerance;
    s.absolute_residual  = par.newton.absolute_residual;
    s.line_search        = par.newton.line_search;
    s.jacobian_reuse     = par.newton.jacobian_reuse;
    return s;
  }
} // namespace thrombosim
