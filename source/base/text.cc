#include <thrombosim/base/exceptions.h>
#include <thrombosim/base/text.h>

#include <cmath>
#include <iomanip>
#include <sstream>
#include <string>
#include <vector>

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

  namespace
  {
    /** The length of the valid UTF-8 sequence at @p s[i] (1 to 4), or 0 if there is none. */
    std::size_t
    utf8_sequence(const std::string &s, const std::size_t i)
    {
      // RFC 3629, section 4: the lead byte fixes the length and the range of the second byte
      // (no overlong forms, no surrogates, nothing above U+10FFFF); the others are 80-BF.
      const auto        b = static_cast<unsigned char>(s[i]);
      const std::size_t n = b < 0x80               ? 1 :
                            b >= 0xc2 && b <= 0xdf ? 2 :
                            b >= 0xe0 && b <= 0xef ? 3 :
                            b >= 0xf0 && b <= 0xf4 ? 4 :
                                                     0;
      if (n == 0 || i + n > s.size())
        return 0;
      const unsigned char lo = b == 0xe0 ? 0xa0 : b == 0xf0 ? 0x90 : 0x80;
      const unsigned char hi = b == 0xed ? 0x9f : b == 0xf4 ? 0x8f : 0xbf;
      for (std::size_t k = 1; k < n; ++k)
        {
          const auto c = static_cast<unsigned char>(s[i + k]);
          if (c < (k == 1 ? lo : 0x80) || c > (k == 1 ? hi : 0xbf))
            return 0;
        }
      return n;
    }
  } // namespace

  std::string
  printable_line(const std::string &message, const std::size_t max_word, const std::size_t max_line)
  {
    // First the characters, each printable: a UTF-8 sequence or an ASCII character as it is,
    // any other byte as \xNN; white space as a separator.
    std::vector<std::vector<std::string>> words(1);
    for (std::size_t i = 0; i < message.size();)
      {
        const auto b = static_cast<unsigned char>(message[i]);
        if (b == ' ' || b == '\t' || b == '\n' || b == '\r')
          {
            if (!words.back().empty())
              words.emplace_back();
            ++i;
            continue;
          }
        const std::size_t n = utf8_sequence(message, i);
        if (n == 0 || b < 0x20 || b == 0x7f)
          {
            static const char hex[] = "0123456789abcdef";
            words.back().push_back(std::string("\\x") + hex[b >> 4] + hex[b & 0xf]);
            ++i;
          }
        else
          {
            words.back().push_back(message.substr(i, n));
            i += n;
          }
      }
    // Then the line: words joined by one space, a long word cut, the line cut.
    std::string line;
    std::size_t length = 0;
    for (const auto &w : words)
      {
        if (w.empty())
          continue;
        std::vector<std::string> kept(w.begin(), w.begin() + std::min(w.size(), max_word));
        if (w.size() > max_word)
          kept.push_back("...[" + std::to_string(w.size() - max_word) + " more characters]");
        if (!line.empty())
          {
            line += ' ';
            ++length;
          }
        for (const auto &c : kept)
          {
            if (length >= max_line)
              return line + "...[cut]";
            line += c;
            ++length;
          }
      }
    return line;
  }
} // namespace thrombosim
