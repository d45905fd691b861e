// A suite's temporary folder (shared by the CLI and export suites).
#pragma once

#include <stdlib.h>

#include <filesystem>
#include <string>
#include <system_error>

namespace mvfit::testing {

// A new folder /tmp/<prefix>XXXXXX for a suite's files ("" if it cannot be made).
inline std::string make_temp_dir(const std::string& prefix) {
  std::string t = "/tmp/" + prefix + "XXXXXX";
  return mkdtemp(t.data()) ? t : std::string();
}

// Removes it and everything in it: 0, or -1 when that failed.
inline int remove_temp_dir(const std::string& dir) {
  std::error_code ec;
  std::filesystem::remove_all(dir, ec);
  return ec ? -1 : 0;
}

}  // namespace mvfit::testing
