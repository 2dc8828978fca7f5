/**
 * @file
 * Output fields of the cells: the total pressure p = p-tilde + R theta Phi sum_k c_k
 * (MODEL.md section 2) and the total Cauchy stress sigma = P F^T / J, its six components
 * (rr, zz, tt, rz, zt, rt in r-z; xx, yy, zz, xy, yz, xz in 3D).
 */

#include <thrombosim/io/output_field.h>

namespace thrombosim::field_definitions
{
  OutputField
  total_pressure()
  {
    OutputField f;
    f.name     = "total pressure";
    f.targets  = output_targets::cells;
    f.names    = [](const OutputContext &) { return std::vector<std::string>{"p"}; };
    f.evaluate = [](const FieldPoint &p, std::vector<double> &values) {
      const unsigned int dim     = p.context.dim;
      double             p_total = p.values[dim];
      for (unsigned int k = 0; k < p.context.solutes.size(); ++k)
        p_total += p.material.transport().R_theta_Phi * p.values[dim + 1 + k];
      values.push_back(p_total);
    };
    return f;
  }



  OutputField
  cauchy_stress()
  {
    OutputField f;
    f.name    = "Cauchy stress";
    f.targets = output_targets::cells;
    f.names   = [](const OutputContext &c) {
      return c.axisymmetric ?
                 std::vector<std::string>{
                 "sigma_rr", "sigma_zz", "sigma_tt", "sigma_rz", "sigma_zt", "sigma_rt"} :
                 std::vector<std::string>{
                 "sigma_xx", "sigma_yy", "sigma_zz", "sigma_xy", "sigma_yz", "sigma_xz"};
    };
    f.evaluate = [](const FieldPoint &p, std::vector<double> &values) {
      static constexpr unsigned int i[6] = {0, 1, 2, 0, 1, 0}, j[6] = {0, 1, 2, 1, 2, 2};
      const dealii::Tensor<2, 3>    sigma = p.evaluation.cauchy(p.material.layout());
      for (unsigned int k = 0; k < 6; ++k)
        values.push_back(sigma[i[k]][j[k]]);
    };
    return f;
  }
} // namespace thrombosim::field_definitions
