#include <thrombosim/base/exceptions.h>
#include <thrombosim/base/text.h>

#include <cmath>
#include <iomanip>
#include <sstream>

namespace thrombosim
{
  std::string
  trim(const std::string &s)
  {
    const auto b = s.find_first_not_of(" \t\r\n");
    if (b == std::string::npos)
      return "";
    const auto e = s.find_last_not_of(" \t\r\n");
    return s.substr(b, e - b + 1);
  }

  std::vector<std::string>
  split(const std::string &s, const char sep)
  {
    std::vector<std::string> out;
    std::string              piece;
    std::istringstream       in(s);
    while (std::getline(in, piece, sep))
      {
        piece = trim(piece);
        if (!piece.empty())
          out.push_back(piece);
      }
    return out;
  }

  std::vector<std::string>
  words(const std::string &s)
  {
    std::vector<std::string> out;
    std::istringstream       in(s);
    std::string              w;
    while (in >> w)
      out.push_back(w);
    return out;
  }

  std::string
  exception_summary(const std::string &what)
  {
    const auto  pos = what.find("Additional information:");
    std::string s   = pos == std::string::npos ? what : what.substr(pos + 23);
    for (const char *cut : {"Stacktrace", "\n------"})
      {
        const auto end = s.find(cut);
        if (end != std::string::npos)
          s = s.substr(0, end);
      }
    std::string out;
    bool        space = false;
    for (const char c : s)
      {
        if (c == '\n' || c == ' ' || c == '\t')
          space = !out.empty();
        else
          {
            if (space)
              out += ' ';
            out += c;
            space = false;
          }
      }
    return out;
  }

  std::vector<double>
  parse_numbers(const std::string &s, const std::string &where)
  {
    std::string t = s;
    for (char &c : t)
      if (c == ',')
        c = ' ';
    std::vector<double> out;
    for (const std::string &w : words(t))
      {
        std::size_t used = 0;
        double      v    = 0;
        try
          {
            v = std::stod(w, &used);
          }
        catch (...)
          {
            used = 0;
          }
        if (used != w.size() || !std::isfinite(v))
          throw InputError(where + ": '" + w + "' is not a number");
        out.push_back(v);
      }
    return out;
  }

  std::string
  scientific(const double v, const int precision)
  {
    std::ostringstream s;
    s << std::setprecision(precision) << std::scientific << v;
    return s.str();
  }
} // namespace thrombosim
