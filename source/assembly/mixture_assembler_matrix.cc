/**
 * @file
 * The cell matrix of one quadrature point of the mixture problem
 * (MixtureAssembler::add_point_matrix, assembly/mixture_assembler.h): the linearised first
 * Piola stress and the storage and flux rows from the point's derivatives.
 */

#include <deal.II/lac/full_matrix.h>

#include <thrombosim/assembly/mixture_assembler.h>

namespace thrombosim
{
  using namespace dealii;

  namespace
  {
    /**
     * row[j] += sum_k a[k] d[k][j], j < n, for K = 1..4 terms: the row updates of the cell
     * matrix. Out of line with restrict-qualified pointers and split at an even count, so that
     * the compiler vectorises the main loop (the same operations per entry as a plain loop).
     */
    template <unsigned int K>
    __attribute__((noinline)) void
    add_rows(double *__restrict row,
             const double *const (&d)[K],
             const double (&a)[K],
             const unsigned int n)
    {
      const double *__restrict d0 = d[0];
      const double *__restrict d1 = d[K > 1 ? 1 : 0];
      const double *__restrict d2 = d[K > 2 ? 2 : 0];
      const double *__restrict d3 = d[K > 3 ? 3 : 0];
      const double a0 = a[0], a1 = a[K > 1 ? 1 : 0], a2 = a[K > 2 ? 2 : 0], a3 = a[K > 3 ? 3 : 0];
      const unsigned int n2 = n & ~1u;
      for (unsigned int j = 0; j < n2; ++j)
        {
          double v = a0 * d0[j];
          if constexpr (K > 1)
            v += a1 * d1[j];
          if constexpr (K > 2)
            v += a2 * d2[j];
          if constexpr (K > 3)
            v += a3 * d3[j];
          row[j] += v;
        }
      for (unsigned int j = n2; j < n; ++j)
        {
          double v = a0 * d0[j];
          if constexpr (K > 1)
            v += a1 * d1[j];
          if constexpr (K > 2)
            v += a2 * d2[j];
          if constexpr (K > 3)
            v += a3 * d3[j];
          row[j] += v;
        }
    }
  } // namespace



  template <int dim>
  void
  MixtureAssembler<dim>::add_point_matrix(const unsigned int  n,
                                          const unsigned int  nx,
                                          const unsigned int  no,
                                          const double        R,
                                          const double        w,
                                          const double        dt,
                                          Scratch            &sc,
                                          FullMatrix<double> &cell_matrix) const
  {
    const physics::PointLayout      &L     = material.layout();
    const std::vector<unsigned int> &comp  = sc.comp;
    const std::vector<double>       &N_val = sc.N_val;
    const std::vector<Tensor<1, 3>> &gradN = sc.gradN;
    std::vector<double>             &Dj    = sc.Dj;
    const physics::PointEvaluation  &e     = sc.e;


    // The linearised first Piola stress for a displacement gradient G is
    //   dP(G) = D_P : G + G S + F (CC : sym(F^T G)),
    // and the u rows take G_i : dP(G_j) (because sym(F^T G_i) : A = G_i : F A for
    // a symmetric A). dP is linear in G: Q[3a+b] = dP(e_a (x) e_b), so that a
    // u dof, whose G_j has one row (plus the hoop entry), needs 3 (4) terms.
    const double      *D = e.D.data();
    double             Q[9][9];
    const Tensor<2, 3> FT = transpose(e.F);
    for (unsigned int a = 0; a < 3; ++a)
      for (unsigned int b = 0; b < 3; ++b)
        {
          double *q_ab = Q[3 * a + b];
          // sym(F^T (e_a (x) e_b)) = sym(F[a][.] (x) e_b)
          SymmetricTensor<2, 3> dE;
          for (unsigned int r = 0; r < 3; ++r)
            dE[r][b] += (r == b ? 1. : 0.5) * FT[r][a];
          const Tensor<2, 3> T = e.F * Tensor<2, 3>(e.CC * dE);
          for (unsigned int r = 0; r < 3; ++r)
            for (unsigned int s = 0; s < 3; ++s)
              q_ab[3 * r + s] = D[(L.P_fluid + 3 * r + s) * nx + L.F + 3 * a + b] + T[r][s] +
                                (r == a ? e.S[b][s] : 0.);
        }

    // Everything that depends on j alone.
    for (unsigned int j = 0; j < n; ++j)
      {
        const unsigned int c = comp[j];
        if (c < dim)
          {
            // the non-zero entries of G_j: (c, b) and the hoop entry (2, 2)
            unsigned int idx[4];
            double       v[4];
            unsigned int m = 0;
            for (unsigned int b = 0; b < dim; ++b, ++m)
              {
                idx[m] = L.F + 3 * c + b;
                v[m]   = gradN[j][b];
              }
            if (disc.axisymmetric && c == 0)
              {
                idx[m] = L.F + 8;
                v[m]   = N_val[j] / R;
                ++m;
              }
            for (unsigned int o = L.P_fluid; o < L.P_fluid + 9; ++o)
              {
                double s = 0.;
                for (unsigned int k = 0; k < m; ++k)
                  s += v[k] * Q[idx[k]][o];
                Dj[o * n + j] = s;
              }
            for (unsigned int o = L.P_fluid + 9; o < no; ++o)
              {
                const double *row = &D[o * nx];
                double        s   = 0.;
                for (unsigned int k = 0; k < m; ++k)
                  s += v[k] * row[idx[k]];
                Dj[o * n + j] = s;
              }
          }
        else
          {
            const unsigned int f  = c - dim;
            const unsigned int iv = L.storage(f);
            const unsigned int ig = L.flux(f);
            const double       nj = N_val[j];
            const double       g0 = gradN[j][0], g1 = gradN[j][1], g2 = gradN[j][2];
            for (unsigned int o = 0; o < no; ++o)
              {
                const double *row = &D[o * nx];
                Dj[o * n + j] = row[iv] * nj + row[ig] * g0 + row[ig + 1] * g1 + row[ig + 2] * g2;
              }
          }
      }
    for (unsigned int i = 0; i < n; ++i)
      {
        const unsigned int ci  = comp[i];
        double *const      row = &cell_matrix(i, 0);
        if (ci < dim)
          {
            // G_i : dP_j over the non-zero entries of G_i
            const double *d0 = &Dj[(L.P_fluid + 3 * ci) * n];
            const double *d1 = &Dj[(L.P_fluid + 3 * ci + 1) * n];
            const double  a0 = gradN[i][0] * w, a1 = gradN[i][1] * w;
            if (dim == 3)
              add_rows<3>(row,
                          {d0, d1, &Dj[(L.P_fluid + 3 * ci + 2) * n]},
                          {a0, a1, gradN[i][2] * w},
                          n);
            else
              add_rows<2>(row, {d0, d1}, {a0, a1}, n);
            if (disc.axisymmetric && ci == 0)
              add_rows<1>(row, {&Dj[(L.P_fluid + 8) * n]}, {N_val[i] / R * w}, n);
          }
        else
          {
            const unsigned int f  = ci - dim;
            const unsigned int os = L.storage(f);
            const unsigned int of = L.flux(f);
            add_rows<4>(
              row,
              {&Dj[os * n], &Dj[of * n], &Dj[(of + 1) * n], &Dj[(of + 2) * n]},
              {N_val[i] * w, -dt * w * gradN[i][0], -dt * w * gradN[i][1], -dt * w * gradN[i][2]},
              n);
          }
      }
  }

  template class MixtureAssembler<2>;
  template class MixtureAssembler<3>;
} // namespace thrombosim
