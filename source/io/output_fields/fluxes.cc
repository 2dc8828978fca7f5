/**
 * @file
 * Output fields of the fluid and the solutes: the spatial fluid flux w = J^-1 F W and per
 * solute its spatial flux j = J^-1 F J_k and d_zz, the zz component of its spatial
 * diffusivity (cells); per solute c and d_zz (probes).
 */

#include <thrombosim/io/output_field.h>
#include <thrombosim/materials/transport_law.h>

namespace thrombosim::field_definitions
{
  namespace
  {
    /** The spatial vector J^-1 F V of the referential flux V at out[first], out[first + 2]. */
    dealii::Tensor<1, 3>
    spatial_flux(const physics::PointEvaluation &e, const unsigned int first)
    {
      dealii::Tensor<1, 3> V;
      for (unsigned int a = 0; a < 3; ++a)
        V[a] = e.out[first + a];
      return (1. / e.J) * (e.F * V);
    }

    /** d_zz of solute @p k, with b = F F^T. */
    double
    d_zz(const FieldPoint &p, const materials::Matrix3<double> &bb, const unsigned int k)
    {
      const materials::TransportLaw &dk = *p.material.transport().solutes[k].diffusivity;
      return dk.component(p.evaluation.J, p.evaluation.phi_s, bb, p.context.zz());
    }
  } // namespace

  OutputField
  fluid_flux()
  {
    OutputField f;
    f.name    = "fluid flux";
    f.targets = output_targets::cells;
    f.names   = [](const OutputContext &c) {
      std::vector<std::string> names;
      for (unsigned int d = 0; d < c.dim; ++d)
        names.push_back("w_" + c.axes()[d]);
      return names;
    };
    f.evaluate = [](const FieldPoint &p, std::vector<double> &values) {
      const dealii::Tensor<1, 3> w = spatial_flux(p.evaluation, p.material.layout().W);
      for (unsigned int d = 0; d < p.context.dim; ++d)
        values.push_back(w[d]);
    };
    return f;
  }



  OutputField
  solute_fluxes()
  {
    OutputField f;
    f.name    = "solute fluxes";
    f.targets = output_targets::cells;
    f.names   = [](const OutputContext &c) {
      std::vector<std::string> names;
      for (const std::string &s : c.solutes)
        {
          for (unsigned int d = 0; d < c.dim; ++d)
            names.push_back("j_" + s + "_" + c.axes()[d]);
          names.push_back("d_" + s + "_zz");
        }
      return names;
    };
    f.evaluate = [](const FieldPoint &p, std::vector<double> &values) {
      const physics::PointEvaluation &e  = p.evaluation;
      const auto                      bb = materials::matrix3(symmetrize(e.F * transpose(e.F)));
      for (unsigned int k = 0; k < p.context.solutes.size(); ++k)
        {
          const dealii::Tensor<1, 3> j = spatial_flux(e, p.material.layout().solute_flux(k));
          for (unsigned int d = 0; d < p.context.dim; ++d)
            values.push_back(j[d]);
          values.push_back(d_zz(p, bb, k));
        }
    };
    return f;
  }



  OutputField
  probe_solutes()
  {
    OutputField f;
    f.name    = "solutes at probes";
    f.targets = output_targets::probes;
    f.names   = [](const OutputContext &c) {
      std::vector<std::string> names;
      for (const std::string &s : c.solutes)
        {
          names.push_back(s);
          names.push_back(s + "_dzz");
        }
      return names;
    };
    f.evaluate = [](const FieldPoint &p, std::vector<double> &values) {
      const physics::PointEvaluation &e  = p.evaluation;
      const auto                      bb = materials::matrix3(symmetrize(e.F * transpose(e.F)));
      for (unsigned int k = 0; k < p.context.solutes.size(); ++k)
        {
          values.push_back(p.values[p.context.dim + 1 + k]);
          values.push_back(d_zz(p, bb, k));
        }
    };
    return f;
  }
} // namespace thrombosim::field_definitions
