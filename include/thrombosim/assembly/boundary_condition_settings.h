#pragma once

/**
 * @file
 * The settings of section "Boundary conditions" and the registry of the kinds of condition
 * it can hold. Each kind (Displacement, Pressure, Traction, ...) is one file under
 * source/assembly/boundary_conditions/ that defines its BoundaryConditionType, plus one
 * registration line in source/assembly/boundary_condition_registry.cc. The parameter
 * declarations, the parsing of the entries and the checks every entry gets (its boundary id
 * is on the mesh, its load curve is defined, its component is a direction or a solute) are
 * done by the framework from the type's fields, so a kind cannot skip them.
 *
 * This header is deliberately light (no deal.II): io/parameters.h includes it.
 */

#include <map>
#include <memory>
#include <string>
#include <vector>

namespace thrombosim
{
  template <int dim>
  class BoundaryCondition;

  /** One boundary condition entry: boundary id, (component,) value and load curve. */
  struct BoundaryEntry
  {
    unsigned int boundary_id = 0;
    std::string  component; // a direction (x, y, z; axisymmetric r, z) or a solute name
    double       value = 0.;
    std::string  curve;
    std::string  text; // the entry as written, for messages
  };

  /** What the component of an entry names. */
  enum class BoundaryComponent
  {
    none,      ///< 'id value [curve]'
    direction, ///< 'id component value [curve]', component x|y|z (axisymmetric r|z)
    solute     ///< 'id solute value [curve]', a name of Solutes/Names
  };

  /** A kind of boundary condition a parameter file can name. */
  struct BoundaryConditionType
  {
    std::string       name; ///< its parameter in section "Boundary conditions"
    std::string       help; ///< the parameter's help text: format and unit
    BoundaryComponent component = BoundaryComponent::none;
    /** True if the mixture/solid interface (Mesh/Interface id) is a valid boundary id. */
    bool on_interface                                    = false;
    std::unique_ptr<BoundaryCondition<2>> (*create_2d)() = nullptr;
    std::unique_ptr<BoundaryCondition<3>> (*create_3d)() = nullptr;
  };

  /** The registered kinds, in the order of their declaration (and application). */
  const std::vector<BoundaryConditionType> &
  boundary_condition_types();

  /** Adds @p type to the registry (the built-in kinds are there from the start). */
  void
  register_boundary_condition(const BoundaryConditionType &type);

  /** The entries of section "Boundary conditions", by kind. */
  struct BoundaryConditionSettings
  {
    std::map<std::string, std::vector<BoundaryEntry>> entries; // kind name -> its entries

    /** The entries of kind @p name (none if it has none). */
    const std::vector<BoundaryEntry> &
    of(const std::string &name) const
    {
      static const std::vector<BoundaryEntry> none;
      const auto                              it = entries.find(name);
      return it == entries.end() ? none : it->second;
    }
  };
} // namespace thrombosim
