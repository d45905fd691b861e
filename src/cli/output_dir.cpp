#include "output_dir.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "util.hpp"

namespace fs = std::filesystem;

namespace mvcli {

OutputDir::OutputDir(const std::string& out, bool force) : out_(out), force_(force) {
  if (out.empty()) die(kUsage, "--out: empty path");
  fs::path p = fs::absolute(fs::path(out)).lexically_normal();
  if (p.filename().empty()) p = p.parent_path();  // "dir/" -> "dir"
  fs::path parent = p.parent_path();
  std::error_code ec;
  if (!fs::is_directory(parent, ec))
    die(kOutput, "--out " + out + ": parent folder " + parent.string() + " does not exist");
  if (::access(parent.c_str(), W_OK | X_OK) != 0)
    die(kOutput, "--out " + out + ": parent folder " + parent.string() + " is not writable (" +
                     std::strerror(errno) + ")");
  if (fs::exists(p, ec)) {
    if (!fs::is_directory(p, ec)) die(kOutput, "--out " + out + ": exists and is not a folder");
    if (!fs::is_empty(p, ec) && !force)
      die(kOutput, "--out " + out + ": folder exists and is not empty (use --force to replace it)");
  }
  out_ = p.string();
  std::string tmpl = (parent / ("." + p.filename().string() + ".partial-XXXXXX")).string();
  if (!::mkdtemp(tmpl.data()))
    die(kOutput, "--out " + out + ": cannot create a temporary folder in " + parent.string() +
                     " (" + std::strerror(errno) + ")");
  tmp_ = tmpl;
}

OutputDir::~OutputDir() {
  if (!committed_ && !tmp_.empty()) {
    std::error_code ec;
    fs::remove_all(tmp_, ec);
  }
}

std::string OutputDir::file(const std::string& rel) const {
  fs::path p = fs::path(tmp_) / rel;
  std::error_code ec;
  fs::create_directories(p.parent_path(), ec);
  if (ec) die(kOutput, "--out " + out_ + ": cannot create " + p.parent_path().string() + ": " + ec.message());
  return p.string();
}

void OutputDir::clear() {
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(tmp_, ec)) {
    fs::remove_all(e.path(), ec);
    if (ec) break;
  }
  if (ec) die(kOutput, "--out " + out_ + ": cannot clear " + tmp_ + ": " + ec.message());
}

void OutputDir::commit() {
  std::error_code ec;
  fs::path old;
  if (fs::exists(out_, ec)) {
    if (fs::is_empty(out_, ec)) {
      fs::remove(out_, ec);
    } else if (force_) {
      old = tmp_ + ".old";
      fs::rename(out_, old, ec);
      if (ec) die(kOutput, "--out " + out_ + ": cannot move the old folder aside: " + ec.message());
    }
  }
  fs::rename(tmp_, out_, ec);
  if (ec) {
    if (!old.empty()) fs::rename(old, out_, ec);
    die(kOutput, "--out " + out_ + ": cannot move the results into place: " + ec.message());
  }
  committed_ = true;
  if (!old.empty()) fs::remove_all(old, ec);
}

}  // namespace mvcli
