#include <thrombosim/base/exceptions.h>
#include <thrombosim/io/output_files.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

namespace thrombosim
{
  void
  write_atomically(const std::string &path, const std::string &content)
  {
    const std::string tmp = path + ".tmp";
    {
      std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
      out << content;
      out.flush();
      if (!out)
        throw std::runtime_error("cannot write '" + tmp + "'");
    }
    if (std::rename(tmp.c_str(), path.c_str()) != 0)
      throw std::runtime_error("cannot rename '" + tmp + "' to '" + path + "'");
  }

  void
  make_directory(const std::string &dir)
  {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec || !std::filesystem::is_directory(dir))
      throw InputError("cannot create output directory '" + dir + "': " + ec.message());
  }
} // namespace thrombosim
