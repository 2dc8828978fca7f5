#include <thrombosim/base/exceptions.h>
#include <thrombosim/io/output_files.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <unistd.h>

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
  make_directory(const std::string &dir, const std::string &parameter)
  {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec || !std::filesystem::is_directory(dir))
      throw InputError(parameter + ": cannot create the directory '" + dir +
                       "': " + (ec ? ec.message() : std::string("a file of that name exists")));
    // Permissions alone do not tell (root, read-only mounts, /proc): try.
    const std::string probe = dir + "/.thrombosim-write-test";
    const int         fd    = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd < 0)
      throw InputError(parameter + ": cannot write in the directory '" + dir +
                       "': " + std::strerror(errno));
    ::close(fd);
    ::unlink(probe.c_str());
  }

  AppendedFile::AppendedFile(const std::string &path_in,
                             const std::string &head,
                             const std::string &parameter_in)
    : path(path_in)
    , parameter(parameter_in)
  {
    // The head whole under the final name (never an empty or half file there), then lines.
    try
      {
        write_atomically(path, head);
      }
    catch (const std::exception &e)
      {
        throw InputError(parameter + ": cannot write '" + path + "': " + e.what());
      }
    fd = ::open(path.c_str(), O_WRONLY | O_APPEND);
    if (fd < 0)
      throw InputError(parameter + ": cannot write '" + path + "': " + std::strerror(errno));
  }

  AppendedFile::~AppendedFile()
  {
    if (fd >= 0)
      ::close(fd);
  }

  void
  AppendedFile::append(const std::string &text)
  {
    std::size_t done = 0;
    while (done < text.size())
      {
        const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
        if (n < 0 && errno == EINTR)
          continue;
        if (n <= 0)
          throw std::runtime_error("cannot write '" + path + "' (" + parameter +
                                   "): " + std::strerror(errno));
        done += static_cast<std::size_t>(n);
      }
  }
} // namespace thrombosim
