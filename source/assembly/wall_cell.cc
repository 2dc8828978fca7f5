// The three-field wall element (see include/thrombosim/assembly/wall_cell.h for the
// formulation and the conventions).

#include <deal.II/base/numbers.h>

#include <thrombosim/assembly/wall_cell.h>
#include <thrombosim/base/exceptions.h>

#include <cmath>
#include <sstream>

namespace thrombosim::assembly
{
  using dealii::FullMatrix;
  using dealii::Point;
  using dealii::SymmetricTensor;
  using dealii::Tensor;

  DilatationSpace
  default_dilatation_space(const unsigned int displacement_degree)
  {
    return displacement_degree <= 1 ? DilatationSpace::constant : DilatationSpace::linear;
  }

  unsigned int
  n_dilatation_functions(const DilatationSpace space, const unsigned int dim)
  {
    switch (space)
      {
        case DilatationSpace::pointwise:
          return 0;
        case DilatationSpace::constant:
          return 1;
        case DilatationSpace::linear:
          return dim + 1;
      }
    return 0;
  }

  template <int dim>
  void
  WallCellData<dim>::reinit(const unsigned int n_dofs, const unsigned int n_q_points)
  {
    F.resize(n_q_points);
    weight.resize(n_q_points);
    x.resize(n_q_points);
    grad_N.reinit(n_dofs, n_q_points);
  }

  namespace
  {
    /** A : B for 3x3 tensors. */
    inline double
    contract(const Tensor<2, 3> &A, const Tensor<2, 3> &B)
    {
      double s = 0.;
      for (unsigned int a = 0; a < 3; ++a)
        for (unsigned int b = 0; b < 3; ++b)
          s += A[a][b] * B[a][b];
      return s;
    }

    /**
     * The basis of Pi_h at the points: psi(a, q). P1 uses 1 and the coordinates centred at
     * the cell's weighted centroid and scaled by its extent, so that M is well conditioned
     * whatever the size and position of the cell (R ~ 0.6 mm, h ~ 0.01 mm in the wall).
     */
    template <int dim>
    dealii::Table<2, double>
    dilatation_basis(const DilatationSpace          space,
                     const std::vector<Point<dim>> &x,
                     const std::vector<double>     &w)
    {
      const unsigned int       m  = n_dilatation_functions(space, dim);
      const unsigned int       nq = x.size();
      dealii::Table<2, double> psi(m, nq);
      if (m == 0)
        return psi;
      for (unsigned int q = 0; q < nq; ++q)
        psi(0, q) = 1.;
      if (space != DilatationSpace::linear)
        return psi;

      Point<dim> centroid;
      double     volume = 0.;
      Point<dim> lo = x[0], hi = x[0];
      for (unsigned int q = 0; q < nq; ++q)
        {
          centroid += w[q] * x[q];
          volume += w[q];
          for (unsigned int d = 0; d < dim; ++d)
            {
              lo[d] = std::min(lo[d], x[q][d]);
              hi[d] = std::max(hi[d], x[q][d]);
            }
        }
      centroid /= volume;
      for (unsigned int d = 0; d < dim; ++d)
        {
          const double h = hi[d] - lo[d];
          Assert(h > 0., dealii::ExcMessage("the quadrature points span no extent"));
          for (unsigned int q = 0; q < nq; ++q)
            psi(1 + d, q) = (x[q][d] - centroid[d]) / h;
        }
      return psi;
    }

    /** M^{-1} for M_ab = sum_q w_q psi_a psi_b. */
    FullMatrix<double>
    inverse_mass(const dealii::Table<2, double> &psi, const std::vector<double> &w)
    {
      const unsigned int m = psi.size(0), nq = psi.size(1);
      FullMatrix<double> M(m, m);
      for (unsigned int a = 0; a < m; ++a)
        for (unsigned int b = 0; b < m; ++b)
          for (unsigned int q = 0; q < nq; ++q)
            M(a, b) += w[q] * psi(a, q) * psi(b, q);
      FullMatrix<double> M_inv(m, m);
      if (m > 0)
        M_inv.invert(M);
      return M_inv;
    }

    [[noreturn]] void
    throw_inadmissible(const char *what, const double value, const unsigned int q)
    {
      std::ostringstream s;
      s << "wall element: " << what << " = " << value << " <= 0 at quadrature point " << q
        << " (an inverted or collapsed cell in the trial state)";
      throw PhysicsError(s.str());
    }

    /**
     * The kinematic part shared by evaluate() and energy(): J, Jbar, pbar, U per point.
     * Returns the condensed volumetric energy int U(Jbar).
     */
    template <int dim>
    double
    volumetric_fields(const materials::DecoupledNeoHookean &law,
                      const DilatationSpace                 space,
                      const WallCellData<dim>              &data,
                      const dealii::Table<2, double>       &psi,
                      const FullMatrix<double>             &M_inv,
                      std::vector<double>                  &J,
                      std::vector<double>                  &J_bar,
                      std::vector<double>                  &p_bar,
                      std::vector<double>                  &d2U)
    {
      const unsigned int nq = data.n_q_points();
      const unsigned int m  = psi.size(0);
      J.resize(nq);
      J_bar.resize(nq);
      p_bar.resize(nq);
      d2U.resize(nq);
      for (unsigned int q = 0; q < nq; ++q)
        {
          J[q] = dealii::determinant(data.F[q]);
          if (!(J[q] > 0.))
            throw_inadmissible("J", J[q], q);
        }

      // Jbar = P_h J: theta = M^{-1} int psi J.
      if (space == DilatationSpace::pointwise)
        J_bar = J;
      else
        {
          dealii::Vector<double> b(m), theta(m);
          for (unsigned int a = 0; a < m; ++a)
            for (unsigned int q = 0; q < nq; ++q)
              b(a) += data.weight[q] * psi(a, q) * J[q];
          M_inv.vmult(theta, b);
          for (unsigned int q = 0; q < nq; ++q)
            {
              J_bar[q] = 0.;
              for (unsigned int a = 0; a < m; ++a)
                J_bar[q] += psi(a, q) * theta(a);
              if (!(J_bar[q] > 0.))
                throw_inadmissible("Jbar", J_bar[q], q);
            }
        }

      double              energy = 0.;
      std::vector<double> dU(nq);
      for (unsigned int q = 0; q < nq; ++q)
        {
          const auto v = law.volumetric(J_bar[q]);
          energy += data.weight[q] * v.U;
          dU[q]  = v.dU;
          d2U[q] = v.d2U;
        }

      // pbar = P_h U'(Jbar).
      if (space == DilatationSpace::pointwise)
        p_bar = dU;
      else
        {
          dealii::Vector<double> b(m), theta(m);
          for (unsigned int a = 0; a < m; ++a)
            for (unsigned int q = 0; q < nq; ++q)
              b(a) += data.weight[q] * psi(a, q) * dU[q];
          M_inv.vmult(theta, b);
          for (unsigned int q = 0; q < nq; ++q)
            {
              p_bar[q] = 0.;
              for (unsigned int a = 0; a < m; ++a)
                p_bar[q] += psi(a, q) * theta(a);
            }
        }
      return energy;
    }
  } // namespace

  template <int dim>
  WallCell<dim>::WallCell(const materials::DecoupledNeoHookean &law, const DilatationSpace space)
    : law(law)
    , dilatation_space(space)
  {}

  template <int dim>
  double
  WallCell<dim>::energy(const WallCellData<dim> &data) const
  {
    const auto          psi   = dilatation_basis<dim>(dilatation_space, data.x, data.weight);
    const auto          M_inv = inverse_mass(psi, data.weight);
    std::vector<double> J, J_bar, p_bar, d2U;
    double Pi = volumetric_fields(law, dilatation_space, data, psi, M_inv, J, J_bar, p_bar, d2U);
    for (unsigned int q = 0; q < data.n_q_points(); ++q)
      {
        materials::StressResponse<double> iso;
        law.add_isochoric(SymmetricTensor<2, 3>(dealii::transpose(data.F[q]) * data.F[q]), iso);
        Pi += data.weight[q] * iso.W;
      }
    return Pi;
  }

  template <int dim>
  void
  WallCell<dim>::evaluate(const WallCellData<dim> &data,
                          WallCellResult          &result,
                          const bool               with_tangent) const
  {
    const unsigned int n     = data.n_dofs();
    const unsigned int nq    = data.n_q_points();
    const auto         psi   = dilatation_basis<dim>(dilatation_space, data.x, data.weight);
    const auto         M_inv = inverse_mass(psi, data.weight);
    const unsigned int m     = psi.size(0);

    std::vector<double> J, d2U;
    result.energy = volumetric_fields(
      law, dilatation_space, data, psi, M_inv, J, result.J_bar, result.p_bar, d2U);
    result.residual.reinit(n);
    result.cauchy.resize(nq);
    if (with_tangent)
      result.tangent.reinit(n, n);
    else
      result.tangent.reinit(0, 0);

    // B(i, a) = int psi_a delta J_i (projected spaces), dJ(i) = delta J_i at the point.
    FullMatrix<double>  B(n, m);
    std::vector<double> dJ(n);
    // H = int U''(Jbar) psi psi^T (projected), the volumetric Hessian in Pi_h.
    FullMatrix<double> H(m, m);
    // Q[3a+b][3r+s]: the linearised first Piola stress (without the U'' part) for
    // G = e_a (x) e_b; dP_j = Q(G_j).
    double                    Q[9][9];
    std::vector<Tensor<2, 3>> dP(n);

    for (unsigned int q = 0; q < nq; ++q)
      {
        const Tensor<2, 3>               &F  = data.F[q];
        const double                      w  = data.weight[q];
        const Tensor<2, 3>                A  = dealii::invert(F); // F^{-1}
        const Tensor<2, 3>                AT = dealii::transpose(A);
        const SymmetricTensor<2, 3>       C(dealii::transpose(F) * F);
        materials::StressResponse<double> iso;
        law.add_isochoric(C, iso);
        result.energy += w * iso.W;

        const double       pJ = result.p_bar[q] * J[q];
        const Tensor<2, 3> P  = F * Tensor<2, 3>(iso.S) + pJ * AT;
        result.cauchy[q] =
          SymmetricTensor<2, 3>(dealii::symmetrize(P * dealii::transpose(F))) / J[q];

        for (unsigned int i = 0; i < n; ++i)
          {
            const Tensor<2, 3> &G = data.grad_N(i, q);
            result.residual(i) += w * contract(P, G);
            dJ[i] = J[q] * contract(AT, G);
          }
        if (!with_tangent)
          continue;

        if (dilatation_space == DilatationSpace::pointwise)
          {
            // The plain element: U''(J) delta J_i delta J_j at every point.
            for (unsigned int i = 0; i < n; ++i)
              for (unsigned int j = 0; j < n; ++j)
                result.tangent(i, j) += w * d2U[q] * dJ[i] * dJ[j];
          }
        else
          {
            for (unsigned int i = 0; i < n; ++i)
              for (unsigned int a = 0; a < m; ++a)
                B(i, a) += w * psi(a, q) * dJ[i];
            for (unsigned int a = 0; a < m; ++a)
              for (unsigned int b = 0; b < m; ++b)
                H(a, b) += w * d2U[q] * psi(a, q) * psi(b, q);
          }

        // dP(G) = G S_iso + F (CC_iso : sym(F^T G))
        //         + pbar J (tr(F^{-1} G) F^{-T} - (F^{-1} G F^{-1})^T)
        for (unsigned int a = 0; a < 3; ++a)
          for (unsigned int b = 0; b < 3; ++b)
            {
              // sym(F^T (e_a (x) e_b))_{rs} = (F_ar delta_bs + F_as delta_br) / 2
              SymmetricTensor<2, 3> dE;
              for (unsigned int r = 0; r < 3; ++r)
                dE[r][b] += (r == b ? 1. : 0.5) * F[a][r];
              const Tensor<2, 3> T = F * Tensor<2, 3>(iso.CC * dE);
              for (unsigned int r = 0; r < 3; ++r)
                for (unsigned int s = 0; s < 3; ++s)
                  // tr(A e_a (x) e_b) = A_ba; (A e_a (x) e_b A)^T_rs = A_sa A_br
                  Q[3 * a + b][3 * r + s] = T[r][s] + (r == a ? iso.S[b][s] : 0.) +
                                            pJ * (A[b][a] * AT[r][s] - A[s][a] * A[b][r]);
            }
        for (unsigned int j = 0; j < n; ++j)
          {
            const Tensor<2, 3> &G = data.grad_N(j, q);
            Tensor<2, 3>        d;
            for (unsigned int a = 0; a < 3; ++a)
              for (unsigned int b = 0; b < 3; ++b)
                if (G[a][b] != 0.)
                  for (unsigned int o = 0; o < 9; ++o)
                    d[o / 3][o % 3] += G[a][b] * Q[3 * a + b][o];
            dP[j] = d;
          }
        for (unsigned int i = 0; i < n; ++i)
          {
            const Tensor<2, 3> &G = data.grad_N(i, q);
            for (unsigned int j = 0; j < n; ++j)
              result.tangent(i, j) += w * contract(G, dP[j]);
          }
      }

    if (with_tangent && m > 0)
      {
        // B M^{-1} H M^{-1} B^T: the condensed volumetric stiffness, rank <= m.
        FullMatrix<double> MHM(m, m), tmp(m, m), BT(m, n), BMHM(n, m);
        M_inv.mmult(tmp, H);
        tmp.mmult(MHM, M_inv);
        B.mmult(BMHM, MHM);
        BMHM.mTmult(result.tangent, B, true);
      }
  }

  template <int dim>
  void
  fill_wall_cell_data(const dealii::FEValues<dim>     &fe_values,
                      const std::vector<unsigned int> &u_dofs,
                      const std::vector<double>       &u_values,
                      const bool                       axisymmetric,
                      WallCellData<dim>               &data,
                      const unsigned int               first_u_component)
  {
    Assert(u_dofs.size() == u_values.size(),
           dealii::ExcDimensionMismatch(u_dofs.size(), u_values.size()));
    const unsigned int n  = u_dofs.size();
    const unsigned int nq = fe_values.n_quadrature_points;
    const auto        &fe = fe_values.get_fe();
    data.reinit(n, nq);
    for (unsigned int q = 0; q < nq; ++q)
      {
        const Point<dim> &x = fe_values.quadrature_point(q);
        data.x[q]           = x;
        data.weight[q] = fe_values.JxW(q) * (axisymmetric ? 2. * dealii::numbers::PI * x[0] : 1.);
        Assert(!axisymmetric || x[0] > 0.,
               dealii::ExcMessage("axisymmetric quadrature point on or left of the axis"));
        Tensor<2, 3> F = dealii::unit_symmetric_tensor<3>();
        for (unsigned int j = 0; j < n; ++j)
          {
            const unsigned int c =
              fe.system_to_component_index(u_dofs[j]).first - first_u_component;
            Assert(c < dim, dealii::ExcIndexRange(c, 0, dim));
            Tensor<2, 3>         G;
            const Tensor<1, dim> g = fe_values.shape_grad(u_dofs[j], q);
            for (unsigned int b = 0; b < dim; ++b)
              G[c][b] = g[b];
            if (axisymmetric && c == 0)
              G[2][2] = fe_values.shape_value(u_dofs[j], q) / x[0];
            data.grad_N(j, q) = G;
            F += u_values[j] * G;
          }
        data.F[q] = F;
      }
  }

  template struct WallCellData<2>;
  template struct WallCellData<3>;
  template class WallCell<2>;
  template class WallCell<3>;
  template void
  fill_wall_cell_data<2>(const dealii::FEValues<2> &,
                         const std::vector<unsigned int> &,
                         const std::vector<double> &,
                         const bool,
                         WallCellData<2> &,
                         const unsigned int);
  template void
  fill_wall_cell_data<3>(const dealii::FEValues<3> &,
                         const std::vector<unsigned int> &,
                         const std::vector<double> &,
                         const bool,
                         WallCellData<3> &,
                         const unsigned int);
} // namespace thrombosim::assembly
