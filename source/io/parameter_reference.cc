/**
 * @file
 * The reference of every parameter (thrombosim parameters [--markdown], doc/parameters.md).
 */

#include <thrombosim/io/parameters.h>
#include <thrombosim/thrombosim.h>

#include <sstream>

namespace thrombosim
{
  std::string
  parameter_owners()
  {
    std::ostringstream s;
    for (const ParameterDescription &d : parameter_descriptions())
      s << d.section << "/" << d.name << "\t" << (d.by_owner ? "owner" : "literal") << "\n";
    return s.str();
  }

  std::string
  parameter_reference(const bool markdown)
  {
    std::ostringstream s;
    std::string        section = "\n";
    for (const ParameterDescription &d : parameter_descriptions())
      {
        if (d.section != section)
          {
            section = d.section;
            if (markdown)
              s << "\n## " << section << "\n\n| Parameter | Default | Allowed | Meaning [unit] |\n"
                << "|---|---|---|---|\n";
            else
              s << "\nsubsection " << section << "\n";
          }
        if (markdown)
          s << "| " << d.name << " | `" << d.default_value << "` | " << d.allowed << " | " << d.help
            << " |\n";
        else
          s << "  " << d.name << " = " << d.default_value << "\n      allowed: " << d.allowed
            << "\n      " << d.help << "\n";
      }
    return s.str();
  }
} // namespace thrombosim
