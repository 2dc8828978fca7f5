/**
 * @file
 * CSV text of the result tables (thrombosim.h): one writer for every table a run or the
 * material-point driver produces, so that all files share one number format.
 */

#include <thrombosim/materials/microsphere.h>
#include <thrombosim/thrombosim.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace thrombosim
{
  std::string
  table_csv(const Table &table, const std::string &preamble)
  {
    std::ostringstream s;
    s << preamble << std::setprecision(15);
    for (std::size_t c = 0; c < table.columns.size(); ++c)
      s << (c ? "," : "") << table.columns[c];
    s << '\n';
    for (const auto &r : table.rows)
      {
        for (std::size_t c = 0; c < r.size(); ++c)
          {
            s << (c ? "," : "");
            // + 0.: no "-0"; a value that does not exist (NaN) is an empty field.
            if (!std::isnan(r[c]))
              s << r[c] + 0.;
          }
        s << '\n';
      }
    return s.str();
  }

  std::string
  direction_table_csv(const Table &table)
  {
    const materials::SphereRule &rule = materials::microsphere_rule();
    std::ostringstream           s;
    s << std::setprecision(12);
    for (unsigned int a = 0; a < 3; ++a)
      {
        s << "# n"
          << "xyz"[a];
        for (unsigned int b = 0; b < rule.size(); ++b)
          s << ',' << rule.directions[b][a] + 0.;
        s << '\n';
      }
    return table_csv(table, s.str());
  }

  std::size_t
  Table::column(const std::string &name) const
  {
    const auto it = std::find(columns.begin(), columns.end(), name);
    if (it == columns.end())
      throw std::out_of_range("no column '" + name + "'");
    return it - columns.begin();
  }
} // namespace thrombosim
