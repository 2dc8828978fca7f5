// Unit tests of the wall cell kernel (assembly/wall_cell.h): the tangent against central
// differences of the residual, the residual against differences of the condensed energy, the
// patch test, and two demonstrations that the three-field element does not lock at
// K/G = 1e4 while the plain displacement element does. One (distorted) cell, or a few cells
// with a dense solve, built with deal.II's FEValues: no part of the FE problem is used.

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q1.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/tria.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/lapack_full_matrix.h>
#include <deal.II/lac/vector.h>

#include <thrombosim/assembly/wall_cell.h>
#include <thrombosim/base/exceptions.h>
#include <thrombosim/materials/decoupled_neo_hookean.h>
#include <thrombosim/problems/analytic.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <iostream>
#include <numeric>
#include <random>
#include <type_traits>
#include <vector>

using namespace dealii;
using thrombosim::assembly::DilatationSpace;
using thrombosim::assembly::WallCell;
using thrombosim::assembly::WallCellData;
using thrombosim::assembly::WallCellResult;
using thrombosim::materials::DecoupledNeoHookean;
using thrombosim::materials::DecoupledNeoHookeanParameters;

namespace
{
  const char *
  name(const DilatationSpace s)
  {
    return s == DilatationSpace::pointwise ? "plain" : s == DilatationSpace::constant ? "P0" : "P1";
  }

  DecoupledNeoHookean
  wall_law(const double K, const double lambda_z, const unsigned int axis_index)
  {
    DecoupledNeoHookeanParameters p;
    p.K        = K;
    p.lambda_z = lambda_z;
    return DecoupledNeoHookean(p, DecoupledNeoHookean::unit_axis(axis_index));
  }

  /**
   * One distorted cell of size h = 0.1 mm with Q(degree) displacements: in axisymmetry the
   * wall's (r, z) box [0.6, 0.7] x [0, 0.1], in 3D [0, 0.1]^3. Every vertex moves by a fixed
   * pseudo-random offset of up to 0.15 h, so that no edge is parallel to an axis.
   */
  template <int dim>
  struct OneCell
  {
    static constexpr int dimension = dim;

    OneCell(const unsigned int degree, const bool axisymmetric)
      : fe(FE_Q<dim>(degree), dim)
      , quadrature(degree + 1)
      , axisymmetric(axisymmetric)
    {
      Point<dim> lo, hi;
      for (unsigned int d = 0; d < dim; ++d)
        hi[d] = 0.1;
      if (axisymmetric)
        {
          lo[0] = 0.6;
          hi[0] = 0.7;
        }
      GridGenerator::hyper_rectangle(tria, lo, hi);
      const auto cell = tria.begin_active();
      for (unsigned int v = 0; v < cell->n_vertices(); ++v)
        for (unsigned int d = 0; d < dim; ++d)
          cell->vertex(v)[d] += 0.015 * std::sin(1.7 * v + 2.3 * d + 0.5);
      dof_handler.reinit(tria);
      dof_handler.distribute_dofs(fe);
    }

    unsigned int
    n_dofs() const
    {
      return fe.n_dofs_per_cell();
    }

    /** The kernel's input for the cell-local displacement dof values @p u. */
    WallCellData<dim>
    data(const std::vector<double> &u) const
    {
      FEValues<dim> fv(fe,
                       quadrature,
                       update_values | update_gradients | update_quadrature_points |
                         update_JxW_values);
      fv.reinit(dof_handler.begin_active());
      std::vector<unsigned int> dofs(n_dofs());
      std::iota(dofs.begin(), dofs.end(), 0u);
      WallCellData<dim> d;
      thrombosim::assembly::fill_wall_cell_data(fv, dofs, u, axisymmetric, d);
      return d;
    }

    /** Cell-local dof values interpolating the vector function @p f at the support points. */
    std::vector<double>
    interpolate(const std::function<double(const Point<dim> &, unsigned int)> &f) const
    {
      const MappingQ1<dim> mapping;
      std::vector<double>  u(n_dofs());
      for (unsigned int i = 0; i < n_dofs(); ++i)
        {
          const Point<dim> x = mapping.transform_unit_to_real_cell(dof_handler.begin_active(),
                                                                   fe.unit_support_point(i));
          u[i]               = f(x, fe.system_to_component_index(i).first);
        }
      return u;
    }

    Triangulation<dim> tria;
    FESystem<dim>      fe;
    DoFHandler<dim>    dof_handler;
    QGauss<dim>        quadrature;
    bool               axisymmetric;
  };

  std::vector<double>
  random_displacement(const unsigned int n, const double amplitude, const unsigned int seed)
  {
    std::mt19937                           gen(seed);
    std::uniform_real_distribution<double> dist(-1., 1.);
    std::vector<double>                    u(n);
    for (double &v : u)
      v = amplitude * dist(gen);
    return u;
  }

  double
  max_abs(const FullMatrix<double> &A)
  {
    double m = 0.;
    for (unsigned int i = 0; i < A.m(); ++i)
      for (unsigned int j = 0; j < A.n(); ++j)
        m = std::max(m, std::abs(A(i, j)));
    return m;
  }

  /**
   * max |K - K_fd| / max |K| for the tangent against central differences of the residual,
   * and max |K - K^T| / max |K|, at the displacement @p u.
   */
  template <int dim>
  std::pair<double, double>
  tangent_error(const OneCell<dim>        &cell,
                const WallCell<dim>       &kernel,
                const std::vector<double> &u,
                const double               eps)
  {
    const unsigned int n = cell.n_dofs();
    WallCellResult     r0, rp, rm;
    kernel.evaluate(cell.data(u), r0, true);
    FullMatrix<double> K_fd(n, n);
    for (unsigned int j = 0; j < n; ++j)
      {
        std::vector<double> up = u, um = u;
        up[j] += eps;
        um[j] -= eps;
        kernel.evaluate(cell.data(up), rp, false);
        kernel.evaluate(cell.data(um), rm, false);
        for (unsigned int i = 0; i < n; ++i)
          K_fd(i, j) = (rp.residual(i) - rm.residual(i)) / (2. * eps);
      }
    FullMatrix<double> D(r0.tangent), S(r0.tangent);
    D.add(-1., K_fd);
    S.Tadd(-1., r0.tangent);
    const double scale = max_abs(r0.tangent);
    return {max_abs(D) / scale, max_abs(S) / scale};
  }

  /** The symmetric matrix's eigenvalues, ascending. */
  std::vector<double>
  eigenvalues(const FullMatrix<double> &A)
  {
    LAPACKFullMatrix<double> L(A.m(), A.n());
    L = A;
    L.compute_eigenvalues();
    std::vector<double> e(A.m());
    for (unsigned int i = 0; i < A.m(); ++i)
      e[i] = L.eigenvalue(i).real();
    std::sort(e.begin(), e.end());
    return e;
  }
} // namespace

// Requirement: the kernel's tangent is the exact derivative of its residual (consistent
// linearisation), for Q1 and Q2, 3D and axisymmetric, three-field and plain, with the
// prestretch lambda_z = 1.7, on a distorted cell at a general deformed state (|Grad u| ~ 0.03),
// at K/G = 1e4 (volumetric part dominant) and K/G = 3 (isochoric part visible). Central
// differences with eps = 1e-7 mm on a 0.1 mm cell: truncation ~(eps/h)^2 = 1e-12, cancellation
// ~1e-16 |r| / eps ~ 1e-10 of max |K|; tolerance 1e-7. The tangent is symmetric to round-off.
template <int dim>
void
check_tangent(const bool axisymmetric)
{
  for (const unsigned int degree : {1u, 2u})
    {
      const OneCell<dim>        cell(degree, axisymmetric);
      const std::vector<double> u = random_displacement(cell.n_dofs(), 0.003, 7 + degree);
      for (const DilatationSpace space :
           {thrombosim::assembly::default_dilatation_space(degree), DilatationSpace::pointwise})
        for (const double K : {1000., 0.3})
          {
            const WallCell<dim> kernel(wall_law(K, 1.7, axisymmetric ? 1 : dim - 1), space);
            const auto [err, asym] = tangent_error(cell, kernel, u, 1e-7);
            std::cout << "  tangent vs FD, " << (axisymmetric ? "axisymmetric" : "3D") << " Q"
                      << degree << " " << name(space) << " K = " << K << ": " << err
                      << " (asymmetry " << asym << ")" << std::endl;
            EXPECT_LT(err, 1e-7);
            EXPECT_LT(asym, 1e-12);
          }
    }
}

TEST(WallCell, TangentAgainstFiniteDifferencesAxisymmetric)
{
  check_tangent<2>(true);
}

TEST(WallCell, TangentAgainstFiniteDifferences3D)
{
  check_tangent<3>(false);
}

// Requirement: the residual is the gradient of the condensed energy
// Pi(u) = int W_iso + int U(P_h J) (so that the element is variationally consistent), by
// central differences of Pi with eps = 1e-6 mm: truncation ~(eps/h)^2 = 1e-10, cancellation
// ~1e-16 Pi / eps; tolerance 1e-7 of max |r|. energy() and evaluate() agree to round-off.
TEST(WallCell, ResidualIsGradientOfEnergy)
{
  const auto check = [](const auto &cell, const unsigned int axis, const unsigned int degree) {
    const std::vector<double> u = random_displacement(cell.n_dofs(), 0.003, 3);
    for (const DilatationSpace space :
         {thrombosim::assembly::default_dilatation_space(degree), DilatationSpace::pointwise})
      {
        using Kernel = std::remove_cv_t<std::remove_reference_t<decltype(cell)>>;
        const WallCell<Kernel::dimension> kernel(wall_law(1000., 1.7, axis), space);
        WallCellResult                    r;
        kernel.evaluate(cell.data(u), r, false);
        EXPECT_NEAR(kernel.energy(cell.data(u)), r.energy, 1e-13 * std::abs(r.energy));
        double err = 0., scale = 0.;
        for (unsigned int i = 0; i < cell.n_dofs(); ++i)
          {
            std::vector<double> up = u, um = u;
            up[i] += 1e-6;
            um[i] -= 1e-6;
            const double g = (kernel.energy(cell.data(up)) - kernel.energy(cell.data(um))) / 2e-6;
            err            = std::max(err, std::abs(g - r.residual(i)));
            scale          = std::max(scale, std::abs(r.residual(i)));
          }
        std::cout << "  residual vs FD of the energy, dim " << Kernel::dimension << " Q" << degree
                  << " " << name(space) << ": " << err / scale << std::endl;
        EXPECT_LT(err / scale, 1e-7);
      }
  };
  for (const unsigned int degree : {1u, 2u})
    {
      check(OneCell<2>(degree, true), 1, degree);
      check(OneCell<3>(degree, false), 2, degree);
    }
}

// Requirement (patch test): under a homogeneous deformation J is uniform, so the projection
// reproduces it (Jbar = J, pbar = U'(J)) and the kernel's stress at every point is the plain
// law's, for every space, Q1 and Q2, 3D and axisymmetric (u_r = a r, u_z = c r + b z is the
// homogeneous axisymmetric field), with the prestretch. Round-off only: 1e-10 relative (the
// projection solves with M, condition ~1e2).
template <int dim>
void
check_patch(const bool axisymmetric)
{
  Tensor<2, dim> H;
  if (axisymmetric)
    {
      H[0][0] = 0.02;
      H[1][0] = 0.04;
      H[1][1] = -0.03;
    }
  else
    for (unsigned int i = 0; i < dim; ++i)
      for (unsigned int j = 0; j < dim; ++j)
        H[i][j] = 0.03 * std::sin(1. + 3. * i + 1.3 * j);
  Tensor<2, 3> F = unit_symmetric_tensor<3>();
  for (unsigned int i = 0; i < dim; ++i)
    for (unsigned int j = 0; j < dim; ++j)
      F[i][j] += H[i][j];
  if (axisymmetric)
    F[2][2] += H[0][0];
  const DecoupledNeoHookean law   = wall_law(1000., 1.7, axisymmetric ? 1 : 2);
  const auto                sigma = law.cauchy_stress(F);
  const double              J     = determinant(F);

  for (const unsigned int degree : {1u, 2u})
    {
      const OneCell<dim>        cell(degree, axisymmetric);
      const std::vector<double> u =
        cell.interpolate([&](const Point<dim> &x, const unsigned int c) { return (H * x)[c]; });
      for (const DilatationSpace space :
           {DilatationSpace::constant, DilatationSpace::linear, DilatationSpace::pointwise})
        {
          WallCellResult r;
          WallCell<dim>(law, space).evaluate(cell.data(u), r, false);
          double err_J = 0., err_p = 0., err_sigma = 0.;
          for (unsigned int q = 0; q < r.cauchy.size(); ++q)
            {
              err_J     = std::max(err_J, std::abs(r.J_bar[q] - J));
              err_p     = std::max(err_p,
                               std::abs(r.p_bar[q] - law.volumetric(J).dU) /
                                 std::abs(law.volumetric(J).dU));
              err_sigma = std::max(err_sigma, (r.cauchy[q] - sigma).norm() / sigma.norm());
            }
          EXPECT_LT(err_J, 1e-12) << name(space) << " Q" << degree;
          EXPECT_LT(err_p, 1e-10) << name(space) << " Q" << degree;
          EXPECT_LT(err_sigma, 1e-10) << name(space) << " Q" << degree;
        }
    }
}

TEST(WallCell, PatchTestAxisymmetric)
{
  check_patch<2>(true);
}

TEST(WallCell, PatchTest3D)
{
  check_patch<3>(false);
}

// Requirement (locking, one element): at K/G = 1e4 the three-field element has exactly
// dim Pi_h (P0: 1, P1: dim + 1) stiff modes, i.e. eigenvalues of the element tangent at the
// reference state that scale with K, and all others below the O(G) scale E_G (the largest
// eigenvalue of the plain element at K = G); the plain element stiffens about one mode per
// quadrature point (measured: axisymmetric Q1 3, Q2 8; 3D Q1 7, Q2 20), more than twice as
// many, which is what locks it. "Stiff" means above 100 E_G: the three-field element's stiff
// modes are > 1500 E_G and its soft ones < 0.8 E_G, so the threshold is not delicate there.
template <int dim>
void
check_stiff_modes(const bool axisymmetric)
{
  for (const unsigned int degree : {1u, 2u})
    {
      const OneCell<dim>        cell(degree, axisymmetric);
      const unsigned int        axis = axisymmetric ? 1 : 2;
      const std::vector<double> u(cell.n_dofs(), 0.);
      WallCellResult            r;
      WallCell<dim>(wall_law(0.1, 1., axis), DilatationSpace::pointwise)
        .evaluate(cell.data(u), r, true);
      const double E_G = eigenvalues(r.tangent).back();
      for (const DilatationSpace space :
           {thrombosim::assembly::default_dilatation_space(degree), DilatationSpace::pointwise})
        {
          WallCell<dim>(wall_law(1000., 1., axis), space).evaluate(cell.data(u), r, true);
          const std::vector<double> e        = eigenvalues(r.tangent);
          unsigned int              n_stiff  = 0;
          double                    soft_max = 0., stiff_min = e.back();
          for (const double v : e)
            if (v > 100. * E_G)
              {
                ++n_stiff;
                stiff_min = std::min(stiff_min, v);
              }
            else
              soft_max = std::max(soft_max, v);
          std::cout << "  " << (axisymmetric ? "axisymmetric" : "3D") << " Q" << degree << " "
                    << name(space) << ": " << n_stiff << " of " << e.size()
                    << " modes stiff; largest soft / E_G = " << soft_max / E_G
                    << ", smallest stiff / E_G = " << stiff_min / E_G << std::endl;
          const unsigned int m = thrombosim::assembly::n_dilatation_functions(
            thrombosim::assembly::default_dilatation_space(degree), dim);
          if (space == DilatationSpace::pointwise)
            EXPECT_GT(n_stiff, 2 * m);
          else
            {
              EXPECT_EQ(n_stiff, m);
              EXPECT_LT(soft_max, E_G);
            }
        }
    }
}

TEST(WallCell, StiffModesAxisymmetric)
{
  check_stiff_modes<2>(true);
}

TEST(WallCell, StiffModes3D)
{
  check_stiff_modes<3>(false);
}

namespace
{
  /**
   * A thick-walled tube A = 0.6 < r < B = 0.7 mm, 0 < z < L = 0.05 mm, axisymmetric, u_z = 0 on
   * both ends (plane strain), internal pressure p = 1e-6 MPa (linear regime): one Newton step
   * from u = 0 (the linearised problem, exact to O(p^2)), assembled densely from the kernel
   * with the pressure load int p N_i 2 pi A ds on r = A. Returns u_r at r = A.
   */
  double
  tube_inner_displacement(const unsigned int    degree,
                          const DilatationSpace space,
                          const double          K,
                          const unsigned int    n_r,
                          const unsigned int    n_z)
  {
    const double     A = 0.6, B = 0.7, L = 0.05, p = 1e-6;
    Triangulation<2> tria;
    GridGenerator::subdivided_hyper_rectangle(
      tria, {n_r, n_z}, Point<2>(A, 0.), Point<2>(B, L), true);
    const FESystem<2> fe(FE_Q<2>(degree), 2);
    DoFHandler<2>     dh(tria);
    dh.distribute_dofs(fe);
    const unsigned int        N = dh.n_dofs(), n = fe.n_dofs_per_cell();
    FullMatrix<double>        K_global(N, N);
    Vector<double>            f(N), u(N);
    FEValues<2>               fv(fe,
                   QGauss<2>(degree + 1),
                   update_values | update_gradients | update_quadrature_points | update_JxW_values);
    FEFaceValues<2>           ffv(fe, QGauss<1>(degree + 1), update_values | update_JxW_values);
    const WallCell<2>         kernel(wall_law(K, 1., 1), space);
    std::vector<unsigned int> local(n);
    std::iota(local.begin(), local.end(), 0u);
    std::vector<types::global_dof_index> dofs(n), face_dofs(fe.n_dofs_per_face());
    std::vector<bool>                    fixed(N, false);
    WallCellData<2>                      data;
    WallCellResult                       r;
    for (const auto &cell : dh.active_cell_iterators())
      {
        fv.reinit(cell);
        thrombosim::assembly::fill_wall_cell_data(
          fv, local, std::vector<double>(n, 0.), true, data);
        kernel.evaluate(data, r, true);
        cell->get_dof_indices(dofs);
        for (unsigned int i = 0; i < n; ++i)
          for (unsigned int j = 0; j < n; ++j)
            K_global(dofs[i], dofs[j]) += r.tangent(i, j);
        for (const unsigned int face : cell->face_indices())
          if (cell->face(face)->at_boundary())
            {
              const auto id = cell->face(face)->boundary_id();
              if (id == 0)
                {
                  ffv.reinit(cell, face);
                  for (unsigned int q = 0; q < ffv.n_quadrature_points; ++q)
                    for (unsigned int i = 0; i < n; ++i)
                      if (fe.system_to_component_index(i).first == 0)
                        f(dofs[i]) += p * ffv.shape_value(i, q) * 2. * numbers::PI * A * ffv.JxW(q);
                }
              if (id == 2 || id == 3)
                {
                  cell->face(face)->get_dof_indices(face_dofs);
                  for (unsigned int k = 0; k < face_dofs.size(); ++k)
                    if (fe.face_system_to_component_index(k).first == 1)
                      fixed[face_dofs[k]] = true;
                }
            }
      }
    for (unsigned int d = 0; d < N; ++d)
      if (fixed[d])
        {
          for (unsigned int k = 0; k < N; ++k)
            K_global(d, k) = K_global(k, d) = 0.;
          K_global(d, d) = 1.;
          f(d)           = 0.;
        }
    K_global.gauss_jordan();
    K_global.vmult(u, f);

    // u_r at the inner surface: the r-dofs of the vertex (A, 0)
    for (const auto &cell : dh.active_cell_iterators())
      for (const unsigned int v : cell->vertex_indices())
        if (cell->vertex(v).distance(Point<2>(A, 0.)) < 1e-12)
          return u(cell->vertex_dof_index(v, 0));
    return 0.;
  }
} // namespace

// Requirement (locking, a boundary value problem): a nearly incompressible tube under internal
// pressure (plane strain, linear regime) matches the compressible Lame solution
// u_r(A) = p A^2 / (B^2 - A^2) [A / (2 (lambda + G)) + B^2 / (2 G A)], lambda = K - 2G/3, with
// the three-field element at K/G = 1e2 and 1e4 alike (error < 1e-3 on 4 Q1 or 2 Q2 cells
// through the wall, changing by < 1 % of itself from 1e2 to 1e4), while the plain element's
// error grows in proportion to K/G (by > 50x from 1e2 to 1e4, or to > 50 %; measured: Q1
// 1.2 % -> 56 %, Q2 4.5e-5 -> 4.5e-3): it locks.
TEST(WallCell, TubeDoesNotLock)
{
  const double A = 0.6, B = 0.7, G = 0.1, p = 1e-6;
  for (const unsigned int degree : {1u, 2u})
    {
      const unsigned int n_r = degree == 1 ? 4 : 2;
      double             e3[2], e1[2];
      for (const unsigned int k : {0u, 1u})
        {
          const double ratio  = k == 0 ? 1e2 : 1e4;
          const double K      = ratio * G;
          const double lambda = K - 2. * G / 3.;
          const double exact =
            p * A * A / (B * B - A * A) * (A / (2. * (lambda + G)) + B * B / (2. * G * A));
          e3[k] =
            std::abs(tube_inner_displacement(
                       degree, thrombosim::assembly::default_dilatation_space(degree), K, n_r, 1) /
                       exact -
                     1.);
          e1[k] = std::abs(
            tube_inner_displacement(degree, DilatationSpace::pointwise, K, n_r, 1) / exact - 1.);
          std::cout << "  tube, K/G = " << ratio << ", Q" << degree << " (" << n_r
                    << " cells through the wall): three-field error " << e3[k] << ", plain error "
                    << e1[k] << std::endl;
          EXPECT_LT(e3[k], 1e-3);
        }
      EXPECT_LT(std::abs(e3[1] - e3[0]), 1e-2 * e3[0]);
      // in proportion to K/G until it saturates (the error of a locked element is < 100 %)
      EXPECT_GT(e1[1], std::min(50. * e1[0], 0.5));
    }
}

namespace
{
  /** u_r at the inner surface and the axial reaction on the end z = L of the tube below. */
  struct TubeResult
  {
    double       u_inner;
    double       axial_reaction;
    unsigned int newton_iterations;
  };

  /**
   * The finite-strain version of the tube above: prestretch lambda_z, K/G = 1e4, the pressure
   * p on the deformed inner surface (a follower load: int p N_i 2 pi (A + u_r) dZ, u_z = 0 on
   * both ends and, by symmetry, everywhere), Newton with the kernel's tangent in 4 load steps.
   */
  TubeResult
  nonlinear_tube(const unsigned int degree,
                 const unsigned int n_r,
                 const double       lambda_z,
                 const double       p_final)
  {
    const double     A = 0.6, B = 0.7, L = 0.05;
    Triangulation<2> tria;
    GridGenerator::subdivided_hyper_rectangle(
      tria, {n_r, 1}, Point<2>(A, 0.), Point<2>(B, L), true);
    const FESystem<2> fe(FE_Q<2>(degree), 2);
    DoFHandler<2>     dh(tria);
    dh.distribute_dofs(fe);
    const unsigned int        N = dh.n_dofs(), n = fe.n_dofs_per_cell();
    const WallCell<2>         kernel(wall_law(1000., lambda_z, 1),
                             thrombosim::assembly::default_dilatation_space(degree));
    FEValues<2>               fv(fe,
                   QGauss<2>(degree + 1),
                   update_values | update_gradients | update_quadrature_points | update_JxW_values);
    FEFaceValues<2>           ffv(fe, QGauss<1>(degree + 1), update_values | update_JxW_values);
    std::vector<unsigned int> local(n);
    std::iota(local.begin(), local.end(), 0u);
    std::vector<types::global_dof_index> dofs(n), face_dofs(fe.n_dofs_per_face());
    std::vector<bool>                    fixed(N, false), top_z(N, false);
    for (const auto &cell : dh.active_cell_iterators())
      for (const unsigned int face : cell->face_indices())
        if (cell->face(face)->at_boundary() && cell->face(face)->boundary_id() >= 2)
          {
            cell->face(face)->get_dof_indices(face_dofs);
            for (unsigned int k = 0; k < face_dofs.size(); ++k)
              if (fe.face_system_to_component_index(k).first == 1)
                {
                  fixed[face_dofs[k]] = true;
                  if (cell->face(face)->boundary_id() == 3)
                    top_z[face_dofs[k]] = true;
                }
          }

    Vector<double>  u(N), residual(N), du(N);
    TubeResult      out{0., 0., 0};
    WallCellData<2> data;
    WallCellResult  r;
    for (unsigned int step = 1; step <= 4; ++step)
      {
        const double p = p_final * step / 4.;
        for (unsigned int it = 0; it < 30; ++it)
          {
            FullMatrix<double> K(N, N);
            residual        = 0.;
            double reaction = 0.;
            for (const auto &cell : dh.active_cell_iterators())
              {
                fv.reinit(cell);
                cell->get_dof_indices(dofs);
                std::vector<double> ul(n);
                for (unsigned int i = 0; i < n; ++i)
                  ul[i] = u(dofs[i]);
                thrombosim::assembly::fill_wall_cell_data(fv, local, ul, true, data);
                kernel.evaluate(data, r, true);
                for (unsigned int i = 0; i < n; ++i)
                  {
                    residual(dofs[i]) += r.residual(i);
                    if (top_z[dofs[i]])
                      reaction += r.residual(i);
                    for (unsigned int j = 0; j < n; ++j)
                      K(dofs[i], dofs[j]) += r.tangent(i, j);
                  }
                for (const unsigned int face : cell->face_indices())
                  if (cell->face(face)->at_boundary() && cell->face(face)->boundary_id() == 0)
                    {
                      // -p (2 pi r) on the deformed surface: r = A + u_r, dz = dZ
                      ffv.reinit(cell, face);
                      for (unsigned int q = 0; q < ffv.n_quadrature_points; ++q)
                        {
                          double u_r = 0.;
                          for (unsigned int j = 0; j < n; ++j)
                            if (fe.system_to_component_index(j).first == 0)
                              u_r += ul[j] * ffv.shape_value(j, q);
                          for (unsigned int i = 0; i < n; ++i)
                            if (fe.system_to_component_index(i).first == 0)
                              {
                                const double Ni = ffv.shape_value(i, q);
                                residual(dofs[i]) -=
                                  p * Ni * 2. * numbers::PI * (A + u_r) * ffv.JxW(q);
                                for (unsigned int j = 0; j < n; ++j)
                                  if (fe.system_to_component_index(j).first == 0)
                                    K(dofs[i], dofs[j]) -= p * Ni * ffv.shape_value(j, q) * 2. *
                                                           numbers::PI * ffv.JxW(q);
                              }
                        }
                    }
              }
            out.axial_reaction = reaction;
            for (unsigned int d = 0; d < N; ++d)
              if (fixed[d])
                {
                  for (unsigned int k = 0; k < N; ++k)
                    K(d, k) = K(k, d) = 0.;
                  K(d, d)     = 1.;
                  residual(d) = 0.;
                }
            K.gauss_jordan();
            K.vmult(du, residual);
            u.add(-1., du);
            ++out.newton_iterations;
            if (du.linfty_norm() < 1e-13)
              break;
          }
      }
    for (const auto &cell : dh.active_cell_iterators())
      for (const unsigned int v : cell->vertex_indices())
        if (cell->vertex(v).distance(Point<2>(A, 0.)) < 1e-12)
          out.u_inner = u(cell->vertex_dof_index(v, 0));
    return out;
  }
} // namespace

// Requirement (law + kernel + closed form together): the prestretched (lambda_z = 1.7) nearly
// incompressible (K/G = 1e4) tube under the venous pressure p_b = 1.333e-3 MPa and under
// 5e-3 MPa (finite deformations: u_r(A)/A = 4.7 % and 25 %; the limit pressure is 9.07e-3)
// matches the incompressible closed form (problems::PrestretchedNeoHookeanTube) on 2 Q2/P1
// cells through the wall: u_r(A) and the axial reaction on the fixed end within 0.5 % (the
// compressibility error is O(G/K) = 1e-4, the discretisation error of the 1/r field on 2 cells
// below that). Without pressure the compressible tube is not exactly at rest in its reference
// configuration (there sigma_rr = G (1/lambda_z - I1/3) != 0 at J = 1) and moves by O(G/K):
// |u_r(A)| < 1e-4 A. Newton with the kernel's tangent converges quadratically: <= 8
// iterations per load step.
TEST(WallCell, PrestretchedTubeMatchesClosedForm)
{
  thrombosim::problems::PrestretchedNeoHookeanTube::Parameters prm;
  const thrombosim::problems::PrestretchedNeoHookeanTube       tube(prm);
  for (const double p : {0., 1.333e-3, 5e-3})
    {
      const TubeResult fe = nonlinear_tube(2, 2, 1.7, p);
      const double     u  = tube.radial_displacement(0.6, p);
      const double     F  = tube.axial_force(p);
      std::cout << "  prestretched tube, p = " << p << ": u_r(A) FE " << fe.u_inner
                << " closed form " << u << "; axial force FE " << fe.axial_reaction
                << " closed form " << F << "; " << fe.newton_iterations
                << " Newton iterations in 4 load steps" << std::endl;
      if (p > 0.)
        EXPECT_NEAR(fe.u_inner / u, 1., 5e-3);
      else
        EXPECT_NEAR(fe.u_inner, 0., 1e-4 * 0.6);
      EXPECT_NEAR(fe.axial_reaction / F, 1., 5e-3);
      EXPECT_LE(fe.newton_iterations, 4u * 8u);
    }
}
