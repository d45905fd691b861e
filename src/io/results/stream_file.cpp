#include "io/results/stream_file.hpp"

#include <cerrno>
#include <cstdarg>
#include <cstring>
#include <fstream>
#include <vector>

#include "core/common/error.hpp"
#include "io/results/atomic_file.hpp"

namespace mvfit::io {

std::string strprintf(const char* fmt, ...) {
  char buf[256];
  va_list ap;
  va_start(ap, fmt);
  const int n = std::vsnprintf(buf, sizeof buf, fmt, ap);
  va_end(ap);
  if (n < 0) fail(Errc::internal, "formatting failed");
  if (static_cast<size_t>(n) < sizeof buf) return std::string(buf, static_cast<size_t>(n));
  std::string s(static_cast<size_t>(n) + 1, '\0');
  va_start(ap, fmt);
  std::vsnprintf(s.data(), s.size(), fmt, ap);
  va_end(ap);
  s.resize(static_cast<size_t>(n));
  return s;
}

StreamFile::StreamFile(std::string path) : path_(std::move(path)) {
  if (path_.empty()) fail(Errc::inval, "output path is empty");
  check_parent_writable(path_);
  body_ = spool_beside(path_);
}

StreamFile::~StreamFile() {
  if (body_) std::fclose(body_);  // an anonymous file: closing removes it
}

void StreamFile::write(const std::string& text) {
  if (finished_) fail(Errc::inval, path_ + ": the file is already finished");
  if (std::fwrite(text.data(), 1, text.size(), body_) != text.size())
    fail(Errc::io, path_ + ": cannot write (" + std::strerror(errno) + ")");
}

void StreamFile::finish(const std::string& header) {
  if (finished_) fail(Errc::inval, path_ + ": the file is already finished");
  if (std::fflush(body_) != 0 || std::fseek(body_, 0, SEEK_SET) != 0)
    fail(Errc::io, path_ + ": cannot write (" + std::strerror(errno) + ")");
  write_atomically(path_, [&](const std::string& tmp) {
    std::FILE* out = std::fopen(tmp.c_str(), "wb");
    if (!out) fail(Errc::io, path_ + ": cannot open for writing (" + std::strerror(errno) + ")");
    bool ok = std::fwrite(header.data(), 1, header.size(), out) == header.size();
    std::vector<char> buf(1 << 16);
    size_t n;
    while (ok && (n = std::fread(buf.data(), 1, buf.size(), body_)) > 0) ok = std::fwrite(buf.data(), 1, n, out) == n;
    ok = ok && !std::ferror(body_);
    ok = (std::fclose(out) == 0) && ok;
    if (!ok) fail(Errc::io, path_ + ": cannot write (" + std::strerror(errno) + ")");
  });
  finished_ = true;
}

}  // namespace mvfit::io
