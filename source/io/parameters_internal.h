#pragma once

/**
 * @file
 * Private to source/io: what the declarations (parameter_declarations.cc), the parsing
 * (parameter_parsing.cc) and the reading (parameters.cc) of the parameters share. Not
 * installed, not under include/.
 */

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/types.h>

#include <thrombosim/base/parameter_visitor.h>
#include <thrombosim/io/parameters.h>
#include <thrombosim/materials/transport_law.h>
#include <thrombosim/mesh/mesh_type.h>

#include <memory>
#include <set>
#include <string>
#include <vector>

namespace thrombosim::parameters_internal
{
  const double inf = dealii::Patterns::Double::max_double_value;

  /** parameter_limits::max_coefficient (base/parameter_visitor.h). */
  const double max_coefficient = parameter_limits::max_coefficient;
  /** parameter_limits::min_shear_modulus (base/parameter_visitor.h). */
  const double min_shear_modulus = parameter_limits::min_shear_modulus;

  /** The largest boundary id: numbers::internal_face_boundary_id is reserved by deal.II. */
  const unsigned long max_boundary_id = dealii::numbers::internal_face_boundary_id - 1ul;
  /** The largest material id: numbers::invalid_material_id is reserved by deal.II. */
  const unsigned long max_material_id = dealii::numbers::invalid_material_id - 1ul;

  /**
   * The shortest text that reads back as @p v (0.91, not 0.91000000000000003), whole numbers
   * written out (1000, not 1e+03): how a default is written.
   */
  std::string
  shortest(const double v);

  /**
   * One id: decimal digits only (no sign, point or exponent), at most @p max. InputError
   * naming @p where otherwise.
   */
  unsigned int
  parse_id(const std::string &word, const std::string &where, const unsigned long max);

  /** Ids separated by commas or blanks, each as parse_id(), none twice. */
  std::vector<unsigned int>
  parse_id_list(const std::string &text, const std::string &where, const unsigned long max);

  /** "id component value [curve]" entries separated by ';'. */
  std::vector<BoundaryEntry>
  parse_entries(const std::string &text, const std::string &name, const bool with_component);

  /** What declare_parameters() declared, in order, for the reference listing. */
  std::vector<ParameterDescription> &
  catalog();

  /** The subsections entered by enter() and not yet left, outermost first. */
  std::vector<std::string> &
  section_path();

  /** prm.enter_subsection(@p name), remembered for the catalog. */
  void
  enter(dealii::ParameterHandler &prm, const std::string &name);

  /** prm.leave_subsection(), likewise. */
  void
  leave(dealii::ParameterHandler &prm);

  /**
   * prm.declare_entry(), and the entry's description appended to catalog(); @p by_owner: from
   * a Declarer (ParameterDescription::by_owner).
   */
  void
  declare(dealii::ParameterHandler            &prm,
          const std::string                   &name,
          const std::string                   &default_value,
          const dealii::Patterns::PatternBase &pattern,
          const std::string                   &help,
          const bool                           by_owner = false);

  /** The sections that drive a run, one function each (parameter_declarations_run.cc). */
  void
  declare_point(dealii::ParameterHandler &prm);
  void
  declare_time(dealii::ParameterHandler &prm);
  void
  declare_stages(dealii::ParameterHandler &prm);
  void
  declare_newton(dealii::ParameterHandler &prm);
  void
  declare_linear_solver(dealii::ParameterHandler &prm);
  void
  declare_load_curves(dealii::ParameterHandler &prm);
  void
  declare_boundary_conditions(dealii::ParameterHandler &prm);
  void
  declare_output(dealii::ParameterHandler &prm);
  void
  declare_checkpoint(dealii::ParameterHandler &prm);

  /**
   * Declares what a component's parameters() visits, each default the member's value; a
   * parameter visited twice (two laws sharing p0) is declared once.
   */
  class Declarer final : public ParameterVisitor
  {
  public:
    explicit Declarer(dealii::ParameterHandler &prm)
      : prm(prm)
    {}
    void
    enter(const std::string &name) override;
    void
    leave() override;
    void
    real(const std::string &name,
         double            &value,
         const double       min,
         const double       max,
         const std::string &help) override;
    void
    positive_or_infinity(const std::string &name, double &value, const std::string &help) override;
    void
    integer(const std::string &name,
            unsigned int      &value,
            const unsigned int min,
            const unsigned int max,
            const std::string &help) override;
    void
    boolean(const std::string &name, bool &value, const std::string &help) override;
    void
    text(const std::string &name, std::string &value, const std::string &help) override;
    void
    selection(const std::string              &name,
              std::string                    &value,
              const std::vector<std::string> &options,
              const std::string              &help) override;

  private:
    /** True the first time @p name is visited in the current subsection. */
    bool
    first_visit(const std::string &name);

    dealii::ParameterHandler &prm;
    std::set<std::string>     declared;
  };

  /** Reads back what a component's parameters() visits, into its members. */
  class Reader final : public ParameterVisitor
  {
  public:
    explicit Reader(dealii::ParameterHandler &prm)
      : prm(prm)
    {}
    void
    enter(const std::string &name) override;
    void
    leave() override;
    void
    real(const std::string &name, double &value, const double, const double, const std::string &)
      override;
    void
    positive_or_infinity(const std::string &name, double &value, const std::string &) override;
    void
    integer(const std::string &name,
            unsigned int      &value,
            const unsigned int,
            const unsigned int,
            const std::string &) override;
    void
    boolean(const std::string &name, bool &value, const std::string &) override;
    void
    text(const std::string &name, std::string &value, const std::string &) override;
    void
    selection(const std::string &name,
              std::string       &value,
              const std::vector<std::string> &,
              const std::string &) override;

  private:
    dealii::ParameterHandler &prm;
    std::vector<std::string>  path;
  };

  /**
   * Visits the selection @p name of one of @p laws (the registry's first the default; @p help,
   * then each law's formula) and every law's parameters, in the current subsection; @p law is
   * the selected one with its parameters.
   */
  void
  transport_law(ParameterVisitor                               &v,
                const std::string                              &name,
                const materials::TransportQuantity             &quantity,
                const std::vector<materials::TransportLawType> &laws,
                const std::string                              &help,
                std::shared_ptr<const materials::TransportLaw> &law);

  /**
   * Declares Mesh/Type, the selection of one of mesh::mesh_types() (the first the default;
   * its help each type's), in the current subsection (Mesh).
   */
  void
  declare_mesh_type(dealii::ParameterHandler &prm);

  /** Declares every mesh type's parameters, in the current subsection (Mesh). */
  void
  declare_mesh_type_parameters(dealii::ParameterHandler &prm);

  /**
   * The selected type's generator with its parameters, from the current subsection (Mesh).
   * Every type's parameters are read (and their lists checked), the selected one's kept.
   */
  std::shared_ptr<const mesh::Generator>
  read_mesh_type(dealii::ParameterHandler &prm);

  /** The permeability (Material/Permeability) and a solute's diffusivity (Solutes/<name>). */
  materials::TransportQuantity
  permeability_quantity();
  materials::TransportQuantity
  diffusivity_quantity();
} // namespace thrombosim::parameters_internal
