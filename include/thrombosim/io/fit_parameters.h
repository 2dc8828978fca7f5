#pragma once

/**
 * @file
 * The parameter file of `thrombosim fit` (problems/fit.h, doc/fitting.md): the samples, their
 * measured load-stretch curves, the material parameters to estimate with start values and
 * bounds, the FE model of a sample and the optimiser's settings. The file has one section,
 * Fit, with a subsection per sample (named by Fit/Samples, declared in a pre-pass as the
 * solutes are) and one per material parameter. Light header (no deal.II).
 */

#include <array>
#include <string>
#include <vector>

namespace thrombosim
{
  class ParameterVisitor;
}

namespace thrombosim::fit
{
  /** A measured uniaxial curve: stretch and force [N] (or nominal stress [MPa]). */
  struct Curve
  {
    std::vector<double> stretch;
    std::vector<double> value;
  };

  /** A cylindrical sample: geometry, constituent fractions and its curve. */
  struct Sample
  {
    std::string           name;
    double                length   = 4.;           // mm
    double                diameter = 1.2;          // mm
    std::array<double, 3> fractions{{1., 7., 2.}}; // ground substance : fibrin : collagen
    std::string           data_file;               // CSV: stretch, force (or nominal_stress)
    bool                  nominal_stress = false;  // the curve is P = F / A0 [MPa]
    double                weight         = 1.;
    /** The stretches thrombosim fit --synthesise writes the curve at. */
    std::vector<double> synthetic_stretches;
    Curve               curve; // read from data_file (empty when synthesising)

    /** Mass fraction of ground substance (0), fibrin (1), collagen (2), normalised. */
    double
    fraction(const unsigned int i) const
    {
      return fractions[i] / (fractions[0] + fractions[1] + fractions[2]);
    }

    /**
     * Declares (or reads) subsection <name> of the current section (Fit), each default the
     * member's initial value; Fractions (written from fractions) and Synthetic stretches are
     * lists that read_settings() parses, Data the file name it resolves.
     */
    void
    parameters(ParameterVisitor &v);
  };

  /** The material parameters a fit can estimate, in this order. */
  enum MaterialParameter : unsigned int
  {
    mu,
    lambda,
    k1_f,
    k2_f,
    k1_c,
    k2_c,
    n_material_parameters
  };

  /** The names used in the Fit section and the outputs: mu, lambda, k1_f, k2_f, k1_c, k2_c. */
  const std::array<std::string, n_material_parameters> &
  parameter_names();

  /** One material parameter: its value when fixed (and for --synthesise), start and bounds. */
  struct FitParameter
  {
    std::string name;
    bool        estimate = false;
    double      value    = 0.; // fixed value; the truth of synthetic data
    double      start    = 0.; // start of the estimate
    double      lower    = 0.;
    double      upper    = 0.;
    std::string unit; // of value, for its help text

    /**
     * Declares (or reads) subsection <name> of the current section (Fit), each default the
     * member's initial value; Start is text that read_settings() parses (empty: Value).
     */
    void
    parameters(ParameterVisitor &v);
  };

  /**
   * The material parameters with their defaults: the model's own values (Table 1: Material's
   * mu and lambda, Thrombus's Fibrin and Collagen), the bounds of a fit, which are estimated.
   */
  std::array<FitParameter, n_material_parameters>
  default_parameters();

  struct Settings
  {
    /** The parameter file (names data files and messages), empty for text input. */
    std::string         file;
    std::vector<Sample> samples;
    /** The material parameters, in MaterialParameter order. */
    std::array<FitParameter, n_material_parameters> material = default_parameters();
    /** Grips of the FE sample: u_z only (frictionless) or u_r = 0 too (clamped). */
    bool clamped = false;
    /**
     * How the fractions scale the energies: energy (W = phi_g W^g + phi_f W^f + phi_c W^c)
     * or fibres (W^g unscaled, each fibre family by its share of the fibre mass).
     */
    enum class FractionModel
    {
      energy,
      fibres
    } fraction_model = FractionModel::energy;
    /** 0: quasi-static drained; > 0: the biphasic model loaded at this stretch rate [1/s]. */
    double                   stretch_rate = 0.;
    unsigned int             radial_cells = 2, axial_cells = 2;
    std::vector<std::string> overrides; // Section/Name=value for every FE run
    /** Optimiser (Ceres): levenberg-marquardt or dogleg, and its stopping rules. */
    bool         dogleg              = false;
    unsigned int max_iterations      = 50;
    double       function_tolerance  = 1e-12;
    double       parameter_tolerance = 1e-10;
    double       gradient_tolerance  = 1e-14;
    /** Finite-difference step, relative to the parameter's start value; central or forward. */
    double      fd_step          = 1e-5;
    bool        central          = true;
    std::string output_directory = "output-fit";

    /** Indices of the estimated parameters, in MaterialParameter order. */
    std::vector<unsigned int>
    estimated() const;

    /**
     * Declares (or reads) the section Fit, with a subsection for each of samples (by name) and
     * each material parameter; each default the member's initial value. Samples and Overrides
     * are lists that read_settings() parses.
     */
    void
    parameters(ParameterVisitor &v);
  };

  /**
   * Reads @p file_or_text (a file name, or the text itself if @p is_text), applies the
   * overrides "Fit/..=value", and (unless @p synthesise) reads and checks every sample's data.
   * Throws InputError naming the file and the line or the parameter.
   */
  Settings
  read_settings(const std::string              &file_or_text,
                const bool                      is_text,
                const std::vector<std::string> &overrides,
                const bool                      synthesise = false);

  /**
   * A measured curve from a CSV file: '#' comments, a header naming the columns 'stretch' and
   * 'force' (or 'nominal_stress' if @p nominal_stress), at least 3 rows, finite values,
   * stretches strictly increasing and > 0. Throws InputError naming the file and line.
   */
  Curve
  read_curve(const std::string &path, const bool nominal_stress);

  /** The reference of the Fit section (thrombosim fit --parameters), markdown or text. */
  std::string
  reference(const bool markdown);
} // namespace thrombosim::fit
