#include "io/results/atomic_file.hpp"

#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "core/common/error.hpp"

namespace mvfit::io {

namespace fs = std::filesystem;

void check_parent_writable(const std::string& path) {
  fs::path p(path);
  fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    fail(Errc::io, path + ": folder " + dir.string() + " does not exist");
  if (::access(dir.c_str(), W_OK) != 0)
    fail(Errc::io, path + ": folder " + dir.string() + " is not writable (" +
                       std::strerror(errno) + ")");
}

std::FILE* spool_beside(const std::string& path) {
  fs::path p(path);
  std::string tmpl = (p.has_parent_path() ? p.parent_path().string() + "/" : std::string()) + "." +
                     p.filename().string() + ".spoolXXXXXX";
  const int fd = ::mkstemp(tmpl.data());
  if (fd < 0) fail(Errc::io, path + ": cannot create a spool file beside it (" + std::strerror(errno) + ")");
  ::unlink(tmpl.c_str());
  std::FILE* f = ::fdopen(fd, "w+b");
  if (!f) {
    const int e = errno;
    ::close(fd);
    fail(Errc::io, path + ": cannot open the spool file (" + std::strerror(e) + ")");
  }
  return f;
}

void write_atomically(const std::string& path,
                      const std::function<void(const std::string&)>& write) {
  if (path.empty()) fail(Errc::inval, "output path is empty");
  check_parent_writable(path);
  static std::atomic<unsigned> counter{0};
  // Unique per process and call; the leading dot hides it from globbing users.
  fs::path p(path);
  std::string tmp = (p.has_parent_path() ? p.parent_path().string() + "/" : std::string()) + "." +
                    p.filename().string() + ".tmp" + std::to_string(::getpid()) + "_" +
                    std::to_string(counter++);
  try {
    write(tmp);
  } catch (...) {
    std::remove(tmp.c_str());
    throw;
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    int e = errno;
    std::remove(tmp.c_str());
    fail(Errc::io, path + ": cannot rename temporary file into place (" + std::strerror(e) + ")");
  }
}

}  // namespace mvfit::io
