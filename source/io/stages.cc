/**
 * @file
 * The Stages section (io/stages.h).
 */

#include <thrombosim/base/exceptions.h>
#include <thrombosim/base/text.h>
#include <thrombosim/io/stages.h>

#include <cmath>
#include <set>
#include <sstream>

namespace thrombosim
{
  namespace
  {
    double
    positive_number(const std::string &word, const std::string &where)
    {
      const std::vector<double> v = parse_numbers(word, where);
      if (v.size() != 1 || !std::isfinite(v[0]) || !(v[0] > 0.))
        throw InputError(where + ": '" + word + "' must be a positive number of seconds");
      return v[0];
    }
  } // namespace



  std::vector<Parameters::Stage>
  parse_stages(const std::string &text)
  {
    std::vector<Parameters::Stage> stages;
    std::set<std::string>          names;
    for (const std::string &raw : split(text, ';'))
      {
        const std::string entry = trim(raw);
        if (entry.empty())
          continue;
        const std::string where = "Stages/List: stage '" + entry + "'";
        const auto        colon = entry.find(':');
        if (colon == std::string::npos)
          throw InputError(where + " must read 'name: duration[, option ...]'");
        Parameters::Stage stage;
        stage.name = trim(entry.substr(0, colon));
        if (stage.name.empty() || words(stage.name).size() != 1)
          throw InputError(where + ": the name must be one word");
        if (!names.insert(stage.name).second)
          throw InputError(where + ": two stages are called '" + stage.name + "'");
        const std::vector<std::string> parts = split(entry.substr(colon + 1), ',');
        stage.duration                       = positive_number(trim(parts[0]), where + " duration");
        for (std::size_t i = 1; i < parts.size(); ++i)
          {
            const std::vector<std::string> w = words(parts[i]);
            if (w.empty())
              throw InputError(where + ": an empty option");
            if (w[0] == "step" && w.size() == 3)
              {
                stage.initial_step = positive_number(w[1], where + " step");
                stage.max_step     = positive_number(w[2], where + " step");
                if (stage.initial_step > stage.max_step)
                  throw InputError(where + ": the initial step exceeds the maximum step");
              }
            else if (w[0] == "ramp" && w.size() == 3)
              {
                const double T = positive_number(w[2], where + " ramp time");
                if (T > stage.duration)
                  throw InputError(where + ": the ramp of '" + w[1] + "' is longer than the stage");
                stage.ramps.emplace_back(w[1], T);
              }
            else if (w[0] == "on" && w.size() == 2)
              stage.switch_on.push_back(w[1]);
            else if (w[0] == "set" && w.size() == 2)
              stage.set_solutes.push_back(w[1]);
            else if (w[0] == "reactions" && w.size() == 1)
              stage.reactions = true;
            else
              throw InputError(where + ": option '" + trim(parts[i]) +
                               "' is not one of: step INITIAL MAX, ramp CURVE TIME, on CURVE, "
                               "set SOLUTE, reactions");
          }
        stages.push_back(stage);
      }
    return stages;
  }
} // namespace thrombosim
