/**
 * @file
 * Output field: the FE fields u and p-tilde at a probe (columns u<axis> and p).
 */

#include <thrombosim/io/output_field.h>

namespace thrombosim::field_definitions
{
  OutputField
  nodal_values()
  {
    OutputField f;
    f.name    = "nodal values";
    f.targets = output_targets::probes;
    f.names   = [](const OutputContext &c) {
      std::vector<std::string> names;
      for (unsigned int d = 0; d < c.dim; ++d)
        names.push_back("u" + c.axes()[d]);
      names.push_back("p");
      return names;
    };
    f.evaluate = [](const FieldPoint &p, std::vector<double> &values) {
      for (unsigned int a = 0; a <= p.context.dim; ++a)
        values.push_back(p.values[a]);
    };
    return f;
  }
} // namespace thrombosim::field_definitions
