#pragma once

/**
 * @file
 * The material of a run, composed once: the thrombus (ground substance, eq. 8; active platelet
 * stress; fibrin and collagen on the microsphere with their reactions, eqs. 9-15) and the
 * fluid and solute transport of the mixture (eqs. 16-17, physics/mixture_point.h), or the
 * solid-only wall. The finite-element assembly and the material-point driver both call it, so
 * that they evaluate one and the same material (FEBio's biphasic material owning its solid and
 * its permeability; deal.II step-71's update/commit of the point state).
 *
 * At a point, with the inputs x of PointLayout (3D-embedded), evaluate() gives the solid's
 * S and CC = 2 dS/dC, the mixture outputs and, on request, their exact derivatives
 * D = d out / d x (forward AD of the mixture point, with the sensitivities of phi_s and of S
 * to the concentrations through the reactions chained in).
 */

#include <deal.II/base/symmetric_tensor.h>
#include <deal.II/base/tensor.h>

#include <thrombosim/materials/decoupled_neo_hookean.h>
#include <thrombosim/materials/fibre_family.h>
#include <thrombosim/materials/neo_hookean.h>
#include <thrombosim/materials/reactive_fibres.h>
#include <thrombosim/physics/mixture_point.h>
#include <thrombosim/physics/point_layout.h>
#include <thrombosim/physics/point_state.h>

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace thrombosim::physics
{
  using dealii::SymmetricTensor;
  using dealii::Tensor;

  /**
   * The point inputs, outputs and their derivatives D = d out / d x (row-major), the
   * solid's S and CC = 2 dS/dC, and the end-of-step reaction quantities. With reactions
   * the sensitivities of phi_s and of S to the concentrations are already folded into D.
   */
  struct PointEvaluation
  {
    Tensor<2, 3>                        F;
    double                              J     = 1.;
    double                              phi_s = 0.;
    SymmetricTensor<2, 3>               S;
    SymmetricTensor<4, 3>               CC;
    std::vector<double>                 x, out, D, D_phi;
    materials::ReactionResponse<double> reaction;

    /** The total first Piola stress P = F S + P_fluid (the solid's and the fluid's parts). */
    Tensor<2, 3>
    first_piola(const PointLayout &L) const
    {
      Tensor<2, 3> P = F * Tensor<2, 3>(S);
      for (unsigned int a = 0; a < 3; ++a)
        for (unsigned int b = 0; b < 3; ++b)
          P[a][b] += out[L.P_fluid + 3 * a + b];
      return P;
    }

    /** The total Cauchy stress sigma = P F^T / J. */
    Tensor<2, 3>
    cauchy(const PointLayout &L) const
    {
      return (1. / J) * (first_piola(L) * transpose(F));
    }
  };

  /** What MixtureMaterial::evaluate is asked to do at a point. */
  struct PointRequest
  {
    /** The point's history; null at probes: ground substance only. */
    PointHistory *history = nullptr;
    /** The fibres react over this time [s]. */
    double reaction_dt = 0.;
    /** The active tension now [MPa]. */
    double T_a = 0.;
    /** The fibres write their end-of-step values to the trial block. */
    bool write_trial = false;
    /** D = d out / d (x, phi_s) as well (forward AD). */
    bool derivatives = false;
    /**
     * The solid regions' law alone: for the decoupled wall the pointwise law (the
     * three-field element's condensed pressure is the assembler's, see MixtureAssembler).
     */
    bool solid = false;
  };

  class MixtureMaterial
  {
  public:
    /** What the material is made of; io/material_parameters.h builds it from a run's input. */
    struct Settings
    {
      double ground_mu = 0., ground_lambda = 0.;
      double wall_mu = 0., wall_lambda = 0.;
      /** The law of the solid-only regions (chosen once, from Material/Solid region/Law). */
      enum class WallLaw
      {
        /** Compressible neo-Hookean with wall_mu, wall_lambda (eq. 8). */
        neo_hookean,
        /** The venous wall: decoupled neo-Hookean with axial prestretch (wall_decoupled). */
        decoupled_neo_hookean
      } wall_law = WallLaw::neo_hookean;
      materials::DecoupledNeoHookeanParameters wall_decoupled;
      /** Index of the vessel axis N in the 3x3 embedding: 1 axisymmetric (r, z, theta), 2 3D. */
      unsigned int wall_axis = 2;
      /** Referential solid volume fraction phi_r0^s. */
      double phi_s0 = 0.;
      /** Active platelet tension T^a (MPa); scaled by its load curve at evaluation. */
      double active_stress = 0.;
      /** The reactive fibres of the thrombus (Thrombus/Fibres), or none. */
      std::optional<materials::ReactiveFibreParameters> fibres;
      /** The solutes that are plasmin(ogen) and fibroblasts, or -1: then the constants. */
      int                      plasmin_index = -1, fibroblast_index = -1;
      double                   plasmin_concentration = 0., fibroblast_concentration = 0.;
      MixtureTransport         transport;
      std::vector<std::string> solute_names;
    };

    explicit MixtureMaterial(const Settings &settings);

    const PointLayout &
    layout() const
    {
      return L;
    }
    const MixtureTransport &
    transport() const
    {
      return s.transport;
    }
    const Settings &
    settings() const
    {
      return s;
    }
    /** The reactive fibres, or null without Thrombus/Fibres. */
    const materials::ReactiveFibreMatrix *
    fibres() const
    {
      return fibre_matrix.get();
    }

    /** The decoupled neo-Hookean wall law, or null when the solid regions are neo-Hookean. */
    const materials::DecoupledNeoHookean *
    decoupled_wall() const
    {
      return decoupled_wall_law ? &*decoupled_wall_law : nullptr;
    }

    /** Creates the history of a point: thrombus points get the initial fibres. */
    void
    initialize(PointHistory &h, const bool thrombus, const std::vector<double> &c0) const;

    /**
     * The solid of the thrombus at C: ground substance, active stress T_a b and, with a
     * fibre state, the fibres reacting over @p react_dt (0: the stored history as it is) at
     * the concentrations c_pl, c_fb; the end-of-step values go to state->trial if
     * @p write_trial. @p cache, if given, is used and updated.
     */
    void
    solid_response(const SymmetricTensor<2, 3>         &C,
                   const double                         c_pl,
                   const double                         c_fb,
                   const double                         react_dt,
                   const double                         T_a,
                   materials::ReactiveFibrePointState  *state,
                   FibreCache                          *cache,
                   const bool                           write_trial,
                   materials::StressResponse<double>   &r,
                   materials::ReactionResponse<double> &reaction) const;

    /**
     * Everything at one point with inputs e.x (PointLayout; e.F must match), as @p request
     * says (PointRequest). Throws PhysicsError for an inadmissible state (J <= 0,
     * J <= phi_r^s, a concentration that is not finite).
     */
    void
    evaluate(const PointRequest &request, PointEvaluation &e) const;

    /** Commits the trial fibre state of a converged step. */
    void
    commit(PointHistory &h, const PointEvaluation &e) const;

  private:
    const Settings                                  s;
    const PointLayout                               L;
    const materials::NeoHookean                     ground, wall;
    std::optional<materials::DecoupledNeoHookean>   decoupled_wall_law;
    std::unique_ptr<materials::ReactiveFibreMatrix> fibre_matrix;
  };
} // namespace thrombosim::physics
