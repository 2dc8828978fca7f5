/**
 * @file
 * The composed material of a run (physics/mixture_material.h).
 */

#include <deal.II/differentiation/ad.h>

#include <thrombosim/base/exceptions.h>
#include <thrombosim/materials/active_stress.h>
#include <thrombosim/physics/mixture_material.h>

#include <cmath>
#include <cstring>
#include <iomanip>
#include <sstream>

namespace thrombosim::physics
{
  namespace
  {
    using ad::max_static_inputs;
    using ADStatic  = ad::Static;
    using ADDynamic = ad::Dynamic;

    /**
     * The outputs of the mixture point and D = d out / d (x, phi_s), row-major with nx + 1
     * columns: the last one is the sensitivity to the solid volume fraction, which the
     * reactions make a function of the state.
     */
    template <typename AD>
    void
    point_derivatives(const MixtureTransport    &transport,
                      const std::vector<double> &x,
                      const double               phi_s,
                      std::vector<double>       &out,
                      std::vector<double>       &D)
    {
      const unsigned int nx = x.size(), no = out.size(), nv = nx + 1;
      // Kept between calls: no allocation per quadrature point.
      static thread_local std::vector<AD> xa, oa;
      xa.resize(nx);
      oa.resize(no);
      for (unsigned int i = 0; i < nx; ++i)
        xa[i] = AD(nv, i, x[i]);
      const AD phi(nv, nx, phi_s);
      evaluate_mixture_point(transport, xa, phi, oa);
      D.resize(no * nv);
      for (unsigned int o = 0; o < no; ++o)
        {
          out[o] = oa[o].val();
          for (unsigned int i = 0; i < nv; ++i)
            D[o * nv + i] = oa[o].dx(i);
        }
    }

    std::string
    fmt(const double v)
    {
      std::ostringstream s;
      s << std::setprecision(3) << std::scientific << v;
      return s.str();
    }
  } // namespace



  MixtureMaterial::MixtureMaterial(const Settings &settings)
    : s(settings)
    , L(settings.transport.solutes.size())
    , ground(settings.ground_mu, settings.ground_lambda)
    , wall(settings.wall_mu, settings.wall_lambda)
  {
    if (s.wall_law == Settings::WallLaw::decoupled_neo_hookean)
      decoupled_wall_law.emplace(s.wall_decoupled,
                                 materials::DecoupledNeoHookean::unit_axis(s.wall_axis));
    if (s.fibres)
      fibre_matrix = std::make_unique<materials::ReactiveFibreMatrix>(*s.fibres);
  }



  void
  MixtureMaterial::initialize(PointHistory              &h,
                              const bool                 thrombus,
                              const std::vector<double> &c0) const
  {
    if (thrombus && fibre_matrix)
      {
        h.fibres         = std::make_unique<materials::ReactiveFibrePointState>();
        h.fibre_cache    = std::make_unique<FibreCache>();
        const auto c0_of = [&](const int index, const double constant) {
          return index < 0 ? constant : c0[index];
        };
        fibre_matrix->initialize(*h.fibres,
                                 c0_of(s.plasmin_index, s.plasmin_concentration),
                                 c0_of(s.fibroblast_index, s.fibroblast_concentration));
      }
    h.J_n     = 1.;
    h.phi_s   = s.phi_s0;
    h.phi_s_n = s.phi_s0;
    h.storage_n.assign(1 + L.n_solutes, 1. - s.phi_s0);
    for (unsigned int k = 0; k < L.n_solutes; ++k)
      h.storage_n[1 + k] *= c0[k];
    h.storage_nm1 = h.storage_n;
  }



  void
  MixtureMaterial::solid_response(const SymmetricTensor<2, 3>         &C,
                                  const double                         c_pl,
                                  const double                         c_fb,
                                  const double                         react_dt,
                                  const double                         T_a,
                                  materials::ReactiveFibrePointState  *state,
                                  FibreCache                          *fc,
                                  const bool                           write_trial,
                                  materials::StressResponse<double>   &r,
                                  materials::ReactionResponse<double> &reaction) const
  {
    ground.add(C, r);
    materials::add_active_stress(C, T_a, r);
    reaction = materials::ReactionResponse<double>();
    if (state == nullptr || !fibre_matrix)
      {
        reaction.phi_s = s.phi_s0;
        return;
      }
    std::array<double, 10> key{};
    if (fc != nullptr)
      {
        key = {{C[0][0], C[1][1], C[2][2], C[0][1], C[0][2], C[1][2], c_pl, c_fb, react_dt, T_a}};
        if (fc->valid && std::memcmp(key.data(), fc->key.data(), sizeof(key)) == 0 &&
            (fc->trial_matches || !write_trial))
          {
            r        = fc->r;
            reaction = fc->reaction;
            return;
          }
      }
    fibre_matrix->evaluate(
      C, c_pl, c_fb, react_dt, state->old, r, reaction, write_trial ? &state->trial : nullptr);
    if (fc != nullptr)
      {
        fc->valid         = true;
        fc->trial_matches = write_trial;
        fc->key           = key;
        fc->r             = r;
        fc->reaction      = reaction;
      }
  }



  void
  MixtureMaterial::evaluate(const PointRequest &request, PointEvaluation &e) const
  {
    PointHistory *const h           = request.history;
    const double        react_dt    = request.reaction_dt;
    const double        T_a         = request.T_a;
    const bool          write_trial = request.write_trial;
    const bool          derivatives = request.derivatives;
    const bool          solid       = request.solid;
    const unsigned int  N           = L.n_solutes;
    e.J                             = determinant(e.F);
    if (!std::isfinite(e.J) || !(e.J > 0.))
      throw PhysicsError("inadmissible state: J = " + fmt(e.J) + " (element inverted)");
    for (unsigned int k = 0; k < N; ++k)
      if (!std::isfinite(e.x[L.c(k)]))
        throw PhysicsError("concentration of '" + s.solute_names[k] + "' is not finite");

    const SymmetricTensor<2, 3>       C = symmetrize(transpose(e.F) * e.F);
    materials::StressResponse<double> r;
    const unsigned int                nx = L.n_inputs(), no = L.n_outputs();
    if (solid)
      {
        if (decoupled_wall_law)
          decoupled_wall_law->add(C, r);
        else
          wall.add(C, r);
        e.S  = r.S;
        e.CC = r.CC;
        // No fluid, no solutes: every mixture output is zero, and so are its derivatives.
        e.out.assign(no, 0.);
        e.D.assign(no * nx, 0.);
        return;
      }

    // The thrombus: active platelet stress, fibres and their reactions over the step.
    const bool   reacting = h != nullptr && h->fibres;
    const double c_pl = s.plasmin_index < 0 ? s.plasmin_concentration : e.x[L.c(s.plasmin_index)];
    const double c_fb =
      s.fibroblast_index < 0 ? s.fibroblast_concentration : e.x[L.c(s.fibroblast_index)];
    solid_response(C,
                   c_pl,
                   c_fb,
                   react_dt,
                   T_a,
                   reacting ? h->fibres.get() : nullptr,
                   reacting ? h->fibre_cache.get() : nullptr,
                   write_trial,
                   r,
                   e.reaction);
    if (reacting)
      e.phi_s = e.reaction.phi_s;
    else
      {
        e.reaction = materials::ReactionResponse<double>();
        e.phi_s    = h != nullptr ? h->phi_s : s.phi_s0;
      }
    e.S  = r.S;
    e.CC = r.CC;
    if (!(e.J > e.phi_s))
      throw PhysicsError("inadmissible state: J = " + fmt(e.J) + " <= phi_r^s = " + fmt(e.phi_s) +
                         " (pores closed)");

    e.out.resize(no);
    if (!derivatives)
      {
        evaluate_mixture_point(s.transport, e.x, e.phi_s, e.out);
        return;
      }
    // Forward AD over the point inputs and phi_s: exact derivatives of every output.
    if (nx + 1 <= max_static_inputs)
      point_derivatives<ADStatic>(s.transport, e.x, e.phi_s, e.out, e.D_phi);
    else
      point_derivatives<ADDynamic>(s.transport, e.x, e.phi_s, e.out, e.D_phi);

    // Chain rule: phi_s(C(F), c_pl, c_fb) and S(c_pl, c_fb) of the reactions, folded into
    // D = d out / d x. dphi = dphi/dC : dC = 2 (F dphi/dC) : dF.
    const unsigned int nv = nx + 1;
    e.D.resize(no * nx);
    Tensor<2, 3> dphi_dF;
    if (reacting)
      dphi_dF = 2. * (e.F * Tensor<2, 3>(e.reaction.dphi_s_dC));
    for (unsigned int o = 0; o < no; ++o)
      {
        const double *src  = &e.D_phi[o * nv];
        double       *dst  = &e.D[o * nx];
        const double  dphi = src[nx];
        for (unsigned int i = 0; i < nx; ++i)
          dst[i] = src[i];
        if (!reacting)
          continue;
        for (unsigned int a = 0; a < 3; ++a)
          for (unsigned int b = 0; b < 3; ++b)
            dst[L.F + 3 * a + b] += dphi * dphi_dF[a][b];
        if (s.plasmin_index >= 0)
          dst[L.c(s.plasmin_index)] += dphi * e.reaction.dphi_s_dc_pl;
        if (s.fibroblast_index >= 0)
          dst[L.c(s.fibroblast_index)] += dphi * e.reaction.dphi_s_dc_fb;
      }
    // The solid stress depends on the concentrations through the reactions: the u rows
    // (P_fluid outputs enter R_u exactly as F S does) get F dS/dc.
    if (reacting)
      for (const auto &[index, dS] : {std::make_pair(s.plasmin_index, &e.reaction.dS_dc_pl),
                                      std::make_pair(s.fibroblast_index, &e.reaction.dS_dc_fb)})
        if (index >= 0)
          {
            const Tensor<2, 3> FdS = e.F * Tensor<2, 3>(*dS);
            for (unsigned int a = 0; a < 3; ++a)
              for (unsigned int b = 0; b < 3; ++b)
                e.D[(L.P_fluid + 3 * a + b) * nx + L.c(index)] += FdS[a][b];
          }
  }



  void
  MixtureMaterial::commit(PointHistory &h, const PointEvaluation &e) const
  {
    h.J_n = e.J;
    if (h.fibres && h.fibres->trial.valid)
      {
        h.fibre_cache->valid = false;
        fibre_matrix->commit(*h.fibres);
        h.phi_s = h.fibres->old.phi_s;
      }
    h.phi_s_n = h.phi_s;
    h.storage_nm1.swap(h.storage_n); // same sizes: storage_n is overwritten below
    h.storage_n.resize(h.storage_nm1.size());
    h.storage_n[0] = e.out[L.fluid_storage];
    for (unsigned int k = 0; k < L.n_solutes; ++k)
      h.storage_n[1 + k] = e.out[L.solute_storage(k)];
  }
} // namespace thrombosim::physics
