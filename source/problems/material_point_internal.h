#pragma once

/**
 * @file
 * Private to source/problems/material_point*.cc: the material-point driver (its method:
 * material_point.cc; its tables and files: material_point_output.cc).
 */

#include <deal.II/base/symmetric_tensor.h>
#include <deal.II/base/tensor.h>

#include <thrombosim/base/load_curve.h>
#include <thrombosim/io/output_files.h>
#include <thrombosim/io/parameters.h>
#include <thrombosim/materials/microsphere.h>
#include <thrombosim/materials/reactive_fibres.h>
#include <thrombosim/physics/mixture_material.h>
#include <thrombosim/problems/material_point.h>

#include <array>
#include <memory>
#include <string>
#include <vector>

namespace thrombosim::point_internal
{
  using dealii::SymmetricTensor;
  using dealii::Tensor;
  namespace mat = materials;

  constexpr unsigned int n_dir = mat::n_microsphere_directions;

  /** Everything one evaluation of the point gives at a deformation gradient F. */
  struct PointResponse
  {
    Tensor<2, 3>                  F;
    SymmetricTensor<2, 3>         C;
    double                        J = 1.;
    mat::StressResponse<double>   r;
    mat::ReactionResponse<double> reaction;
    Tensor<2, 3>                  sigma;
  };

  /** The loads of one instant: concentrations, active tension, reaction step. */
  struct Loads
  {
    double c_pl     = 0.;
    double c_fb     = 0.;
    double T_a      = 0.;
    double dt_react = 0.;
  };

  /**
   * The driver. Owns the parameters, the load curves, the material (the same composition
   * as the finite-element problem's) and the one point state.
   */
  class MaterialPointDriver final
  {
  public:
    MaterialPointDriver(const Parameters &par, const std::string &where, const bool quiet);

    PointSummary
    run(const std::string &parameter_text);

  private:
    const Parameters               par;
    const std::string              where; // the input's name, for messages
    const bool                     quiet;
    LoadCurveRegistry              curves;
    const physics::MixtureMaterial material;
    mat::ReactiveFibreParameters   fibre_parameters;
    /** The reactive fibres of the material, or null. */
    const mat::ReactiveFibreMatrix *matrix = nullptr;
    mat::ReactiveFibrePointState    state;
    double                          c_pl_base = 0., c_fb_base = 0.;
    double                          tau_f = 0., tau_c = 0.;
    bool                            full_F = false;
    Tensor<2, 3>                    F_given;
    std::vector<unsigned int>       stress_axes;
    std::array<bool, 3>             stress_controlled{{false, false, false}};
    /** The current stretches (diagonal F); the stress-controlled ones are the guess. */
    std::array<double, 3> lambda{{1., 1., 1.}};
    PointSummary          summary;

    Loads
    loads(const double t, const double dt_react) const;

    /** Stretches of the stretch-controlled axes (diagonal F) at @p t. */
    void
    prescribe_stretches(const double t);

    PointResponse
    evaluate(const Tensor<2, 3> &F, const Loads &l, const bool store_trial);

    /** The equilibrium of the step ending at @p t: F and the stress, trial state stored. */
    PointResponse
    solve(const double t, const Loads &l);

    void
    set_up_tables();

    void
    record(const double t, const PointResponse &p, const Loads &l);

    /**
     * Writes parameters.prm and the heads of the CSV files (rank 0, unless the output
     * directory is empty); record() then appends each row as it is computed.
     */
    void
    open_files(const std::string &parameter_text);

    /** The CSV files in the order point, fibrin, collagen, fibrin_rate, collagen_rate. */
    std::vector<std::unique_ptr<AppendedFile>> files;
  };
} // namespace thrombosim::point_internal
