/**
 * @file
 * Output fields of the reactive fibres (MODEL.md sections 3-5), with Thrombus/Fibres only.
 * Cells: the stored (old) state's densities rho_f = sum_b w_b rho_f,b and rho_c, phi_s, and
 * the mass-weighted mean stretch of each family's fibres relative to their natural state,
 * sum m sqrt(IV / IV_g) / sum m (collagen: lambda_p^2 IV). Probes: rho_f, rho_c and phi_s of
 * the nearest quadrature point's step-end state (the trial block if valid, else the old).
 * The probes' 45 + 45 densities per direction are their own tables (io/reports.h).
 */

#include <thrombosim/io/output_field.h>
#include <thrombosim/materials/microsphere.h>

#include <cmath>

namespace thrombosim::field_definitions
{
  OutputField
  fibre_cell_state()
  {
    OutputField f;
    f.name    = "fibre state (cells)";
    f.targets = output_targets::cells;
    f.names   = [](const OutputContext &c) {
      return c.fibres ?
                 std::vector<std::string>{
                 "rho_f", "rho_c", "phi_s", "fibrin_stretch", "collagen_stretch"} :
                 std::vector<std::string>{};
    };
    f.evaluate = [](const FieldPoint &p, std::vector<double> &values) {
      if (p.history == nullptr || !p.history->fibres)
        {
          values.assign(5, 0.); // a solid cell's points: no fibres
          return;
        }
      const auto                         &old  = p.history->fibres->old;
      const auto                         &rule = materials::microsphere_rule();
      const physics::PointEvaluation     &e    = p.evaluation;
      const dealii::SymmetricTensor<2, 3> C    = symmetrize(transpose(e.F) * e.F);
      const double lp2 = p.material.fibres()->parameters().collagen.lambda_p *
                         p.material.fibres()->parameters().collagen.lambda_p;
      double m[2] = {0., 0.}, ml[2] = {0., 0.};
      for (unsigned int b = 0; b < rule.size(); ++b)
        {
          const double IV = C * rule.M[b];
          const double wb = rule.weights[b];
          for (const auto &g : old.fibrin.generations[b])
            {
              m[0] += wb * g.mass;
              ml[0] += wb * g.mass * std::sqrt(IV / g.IV);
            }
          for (const auto &g : old.collagen.generations[b])
            {
              m[1] += wb * g.mass;
              ml[1] += wb * g.mass * std::sqrt(lp2 * IV / g.IV);
            }
        }
      values.push_back(old.fibrin.total_density(rule));
      values.push_back(old.collagen.total_density(rule));
      values.push_back(old.phi_s);
      values.push_back(m[0] > 0. ? ml[0] / m[0] : 1.);
      values.push_back(m[1] > 0. ? ml[1] / m[1] : lp2 > 0. ? std::sqrt(lp2) : 1.);
    };
    return f;
  }



  OutputField
  fibre_probe_densities()
  {
    OutputField f;
    f.name    = "fibre densities (probes)";
    f.targets = output_targets::probes;
    f.names   = [](const OutputContext &c) {
      return c.fibres ? std::vector<std::string>{"rho_f", "rho_c", "phi_s"} :
                          std::vector<std::string>{};
    };
    f.evaluate = [](const FieldPoint &p, std::vector<double> &values) {
      if (p.history == nullptr || !p.history->fibres)
        {
          values.assign(3, 0.); // a probe in a solid cell
          return;
        }
      const auto &st    = *p.history->fibres;
      const bool  tr    = st.trial.valid; // the step's end state
      const auto &w     = materials::microsphere_rule().weights;
      double      rho_f = 0., rho_c = 0.;
      for (unsigned int b = 0; b < materials::n_microsphere_directions; ++b)
        {
          rho_f += w[b] * (tr ? st.trial.rho_f[b] : st.old.fibrin.rho[b]);
          rho_c += w[b] * (tr ? st.trial.rho_c[b] : st.old.collagen.rho[b]);
        }
      values.push_back(rho_f);
      values.push_back(rho_c);
      values.push_back(tr ? st.trial.phi_s : st.old.phi_s);
    };
    return f;
  }
} // namespace thrombosim::field_definitions
