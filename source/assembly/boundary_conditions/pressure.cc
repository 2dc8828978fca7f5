/**
 * @file
 * Boundary conditions/Pressure: a normal pressure p_n that follows the deformed surface,
 * traction -p_n n da = -p_n J F^-T N dA, with its exact tangent (the follower-load
 * stiffness): R_u += int p_n J F^-T N . du dA.
 */

#include <thrombosim/assembly/boundary_conditions.h>

namespace thrombosim
{
  namespace
  {
    using dealii::Tensor;

    template <int dim>
    class Pressure final : public BoundaryCondition<dim>
    {
    public:
      bool
      has_face_term() const override
      {
        return true;
      }

      void
      face_term(const FaceLoad             &load,
                const FacePoint<dim>       &p,
                const bool                  with_matrix,
                dealii::FullMatrix<double> &cell_matrix,
                dealii::Vector<double>     &cell_rhs) const override
      {
        const auto               &ff   = p.fv;
        const unsigned int        q    = p.q;
        const auto               &comp = p.comp;
        const unsigned int        n    = comp.size();
        const double              w    = p.w;
        const dealii::Point<dim> &x    = ff.quadrature_point(q);
        const double              pn   = load.begin()->second;
        Tensor<2, dim>            gu;
        Tensor<1, dim>            uv;
        for (unsigned int a = 0; a < dim; ++a)
          {
            uv[a] = p.values[a];
            gu[a] = p.gradients[a];
          }
        const Tensor<2, 3> F =
          dealii::unit_symmetric_tensor<3>() + embed_gradient<dim>(gu, uv, x[0], p.axisymmetric);
        const double       J      = determinant(F);
        const Tensor<2, 3> F_inv  = invert(F);
        const Tensor<1, 3> N0     = embed_vector<dim>(ff.normal_vector(q));
        const Tensor<1, 3> FinvTN = transpose(F_inv) * N0;
        const Tensor<1, 3> t      = (pn * J) * FinvTN; // = -traction * da/dA
        for (unsigned int i = 0; i < n; ++i)
          if (comp[i] < dim)
            cell_rhs(i) -= ff.shape_value(i, q) * t[comp[i]] * w;
        if (!with_matrix)
          return;
        std::vector<double> &N_val = p.N_val;
        for (unsigned int i = 0; i < n; ++i)
          N_val[i] = ff.shape_value(i, q);
        for (unsigned int j = 0; j < n; ++j)
          {
            const unsigned int cj = comp[j];
            if (cj >= dim)
              continue;
            Tensor<2, 3>         Gj;
            const Tensor<1, dim> gN = ff.shape_grad(j, q);
            for (unsigned int b = 0; b < dim; ++b)
              Gj[cj][b] = gN[b];
            if (p.axisymmetric && cj == 0)
              Gj[2][2] = N_val[j] / x[0];
            const Tensor<2, 3> Lj     = Gj * F_inv;
            const Tensor<1, 3> dt_vec = (pn * J) * (trace(Lj) * FinvTN - transpose(Lj) * FinvTN);
            for (unsigned int i = 0; i < n; ++i)
              if (comp[i] < dim)
                cell_matrix(i, j) += N_val[i] * dt_vec[comp[i]] * w;
          }
      }
    };
  } // namespace

  namespace boundary_conditions
  {
    BoundaryConditionType
    pressure()
    {
      return {"Pressure",
              "Normal pressure (follower load, traction -p n) 'id value [curve]; ...' [MPa].",
              BoundaryComponent::none,
              false,
              &create_2d<Pressure>,
              &create_3d<Pressure>};
    }
  } // namespace boundary_conditions
} // namespace thrombosim
