/**
 * @file
 * The registry of output fields (io/output_field.h). A field is one file under
 * output_fields/ that defines its OutputField function, and one line below; the order of the
 * lines is that of the VTU's cell arrays and of each probe's columns.
 */

#include <thrombosim/io/output_field.h>

#include <set>
#include <stdexcept>

namespace thrombosim
{
  namespace field_definitions
  {
// The registration lines: the field's function (output_fields/<file>.cc).
#define THROMBOSIM_OUTPUT_FIELDS(FIELD) \
  FIELD(nodal_values)                   \
  FIELD(jacobian)                       \
  FIELD(total_pressure)                 \
  FIELD(cauchy_stress)                  \
  FIELD(fluid_flux)                     \
  FIELD(solute_fluxes)                  \
  FIELD(probe_solutes)                  \
  FIELD(fibre_cell_state)               \
  FIELD(fibre_probe_densities)

#define THROMBOSIM_DECLARE_FIELD(function) OutputField function();
    THROMBOSIM_OUTPUT_FIELDS(THROMBOSIM_DECLARE_FIELD)
#undef THROMBOSIM_DECLARE_FIELD

    std::vector<OutputField> &
    registry()
    {
      static std::vector<OutputField> fields = {
#define THROMBOSIM_ADD_FIELD(function) function(),
        THROMBOSIM_OUTPUT_FIELDS(THROMBOSIM_ADD_FIELD)
#undef THROMBOSIM_ADD_FIELD
      };
      return fields;
    }
  } // namespace field_definitions

  const std::vector<OutputField> &
  output_fields()
  {
    return field_definitions::registry();
  }

  void
  register_output_field(const OutputField &field)
  {
    for (const OutputField &other : field_definitions::registry())
      if (other.name == field.name)
        throw std::logic_error("output field '" + field.name + "' is registered twice");
    if (!field.names || !field.evaluate)
      throw std::logic_error("output field '" + field.name + "' has no names or no evaluate");
    if ((field.targets & output_targets::both) == 0 || (field.targets & ~output_targets::both))
      throw std::logic_error("output field '" + field.name +
                             "' appears nowhere (targets: output_targets::cells, probes or "
                             "both)");
    field_definitions::registry().push_back(field);
  }



  OutputFieldSet::OutputFieldSet(const OutputContext &context, const unsigned int target)
  {
    std::set<std::string> taken;
    for (const OutputField &field : output_fields())
      if (field.targets & target)
        {
          const std::vector<std::string> names = field.names(context);
          if (names.empty())
            continue;
          for (const std::string &name : names)
            if (!taken.insert(name).second)
              throw std::logic_error("output field '" + field.name + "': component '" + name +
                                     "' is already written by another field");
          fields.push_back(&field);
          n_components.push_back(names.size());
          all_names.insert(all_names.end(), names.begin(), names.end());
        }
  }



  void
  OutputFieldSet::evaluate(const FieldPoint &point, double *out) const
  {
    for (unsigned int f = 0; f < fields.size(); ++f)
      {
        values.clear();
        fields[f]->evaluate(point, values);
        if (values.size() != n_components[f])
          throw std::logic_error("output field '" + fields[f]->name + "' wrote " +
                                 std::to_string(values.size()) + " values for its " +
                                 std::to_string(n_components[f]) + " components");
        for (const double x : values)
          *out++ = x;
      }
  }
} // namespace thrombosim
