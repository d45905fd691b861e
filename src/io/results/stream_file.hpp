// A text file written in pieces whose header is known only at the end (a BVH
// frame count, a TRC NumFrames): the body goes to an anonymous temporary file
// as it comes (an unlinked spool beside the target, spool_beside); finish()
// writes header + body to a temporary file beside the target and renames it
// into place. Until then the target is untouched, and a
// writer destroyed unfinished leaves nothing behind.
#pragma once

#include <cstdio>
#include <string>

namespace mvfit::io {

class StreamFile {
 public:
  // Checks that path's folder exists and is writable (Errc::io).
  explicit StreamFile(std::string path);
  ~StreamFile();
  StreamFile(const StreamFile&) = delete;
  StreamFile& operator=(const StreamFile&) = delete;

  // Appends to the body (Errc::io on a failed write).
  void write(const std::string& text);
  // Writes header then the body to path, atomically. Once only.
  void finish(const std::string& header);
  bool finished() const { return finished_; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::FILE* body_ = nullptr;
  bool finished_ = false;
};

// printf into a std::string (numbers of the text writers).
std::string strprintf(const char* fmt, ...) __attribute__((format(printf, 1, 2)));

}  // namespace mvfit::io
