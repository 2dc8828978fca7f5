/**
 * @file
 * Output field: the volume ratio J = det F (cells and probes).
 */

#include <thrombosim/io/output_field.h>

namespace thrombosim::field_definitions
{
  OutputField
  jacobian()
  {
    OutputField f;
    f.name     = "J";
    f.targets  = output_targets::both;
    f.names    = [](const OutputContext &) { return std::vector<std::string>{"J"}; };
    f.evaluate = [](const FieldPoint &p, std::vector<double> &values) {
      values.push_back(p.evaluation.J);
    };
    return f;
  }
} // namespace thrombosim::field_definitions
