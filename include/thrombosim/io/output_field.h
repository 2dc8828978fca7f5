#pragma once

/**
 * @file
 * The fields a run writes at points, shaped like deal.II's DataPostprocessor: each field
 * names its components for a run (OutputContext: dim, r-z or not, the solutes, fibres on or
 * off), says where it appears (the VTU's cell averages, the probes' columns of probes.csv, or
 * both) and evaluates its components from one point's inputs (FieldPoint: the nodal values,
 * the point evaluation, the point's history, the material). The VTU writer (io/vtu_output.h)
 * averages every cell field over each cell, sum_q value JxW_q / sum_q JxW_q; the probes
 * (io/reports.h) write every probe field at each probe. A field is one file under
 * source/io/output_fields/ that defines its OutputField function, and one line in
 * source/io/output_fields.cc; the order of that list is the order of the arrays and columns.
 */

#include <deal.II/lac/vector.h>

#include <thrombosim/physics/mixture_material.h>
#include <thrombosim/physics/point_layout.h>
#include <thrombosim/physics/point_state.h>

#include <functional>
#include <string>
#include <vector>

namespace thrombosim
{
  /** Where a field appears (a set of these). */
  namespace output_targets
  {
    /** The VTU's cell averages. */
    constexpr unsigned int cells = 1;
    /** The probes' columns (probes.csv: the probe's name, '_', the component's name). */
    constexpr unsigned int probes = 2;
    constexpr unsigned int both   = cells | probes;
  } // namespace output_targets

  /** What the components of a field depend on: the run. */
  struct OutputContext
  {
    unsigned int             dim          = 3;
    bool                     axisymmetric = false;
    std::vector<std::string> solutes; // their names, in the order of the fields
    bool                     fibres = false;
    /** The component axes: r, z (axisymmetric) or x, y, z. */
    std::vector<std::string>
    axes() const
    {
      return axisymmetric ? std::vector<std::string>{"r", "z"} :
                            std::vector<std::string>{"x", "y", "z"};
    }
    /** The index of the z axis in the 3x3 embedding (1 in r-z, 2 in 3D). */
    unsigned int
    zz() const
    {
      return axisymmetric ? 1 : 2;
    }
  };

  /** The context of a run of @p material in @p dim dimensions (r-z if @p axisymmetric). */
  inline OutputContext
  output_context(const unsigned int              dim,
                 const bool                      axisymmetric,
                 const physics::MixtureMaterial &material)
  {
    OutputContext c;
    c.dim          = dim;
    c.axisymmetric = axisymmetric;
    c.solutes      = material.settings().solute_names;
    c.fibres       = material.fibres() != nullptr;
    return c;
  }

  /** Everything a field reads at one point. */
  struct FieldPoint
  {
    const OutputContext            &context;
    const physics::MixtureMaterial &material;
    /** The FE values of the fields there: u (dim), p-tilde, each solute. */
    const dealii::Vector<double> &values;
    /**
     * The point evaluation: at a cell's quadrature point with its history (the output's
     * reaction step: none); at a probe without history (the ground substance's response).
     */
    const physics::PointEvaluation &evaluation;
    /**
     * The point's history: the quadrature point's own (cells), the nearest quadrature
     * point's (probes in a mixture cell); null at a probe in a solid cell.
     */
    const physics::PointHistory *history;
  };

  /** One output field. */
  struct OutputField
  {
    /** Its name in the registry (unique; not written anywhere). */
    std::string name;
    /** Where it appears: output_targets::cells, probes or both. */
    unsigned int targets = output_targets::both;
    /** Its components' names in a run (none: the field is off in that run). */
    std::function<std::vector<std::string>(const OutputContext &)> names;
    /** Appends exactly one value per component to @p values (empty on entry). */
    std::function<void(const FieldPoint &, std::vector<double> &values)> evaluate;
  };

  /** The output fields, in the order of the VTU's arrays and of the probes' columns. */
  const std::vector<OutputField> &
  output_fields();

  /**
   * Adds @p field at the end of output_fields() (a test's dummy field). Throws
   * std::logic_error if its name is taken or it lacks names, evaluate or targets.
   */
  void
  register_output_field(const OutputField &field);

  /**
   * The fields of one run that appear at @p target, with their component names: the one
   * loop over them that the VTU writer and the probes share.
   */
  class OutputFieldSet
  {
  public:
    /**
     * The registered fields of @p target (output_targets::cells or probes) with components
     * in @p context. Throws std::logic_error if two of them name a component alike.
     */
    OutputFieldSet(const OutputContext &context, const unsigned int target);

    /** Every component's name, field after field. */
    const std::vector<std::string> &
    names() const
    {
      return all_names;
    }

    /** The number of components (of every field). */
    unsigned int
    size() const
    {
      return all_names.size();
    }

    /**
     * Evaluates every field at @p point into @p out (size() values). Throws
     * std::logic_error naming the field if one writes another number of values than it has
     * components.
     */
    void
    evaluate(const FieldPoint &point, double *out) const;

  private:
    std::vector<const OutputField *> fields;
    std::vector<unsigned int>        n_components;
    std::vector<std::string>         all_names;
    mutable std::vector<double>      values;
  };
} // namespace thrombosim
