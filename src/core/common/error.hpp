// mvfit::Error: the one exception type the core throws for expected failures.
// The C shim (src/capi/guard.hpp) maps it to a code and message; the codes mirror
// include/mvfit/common.h (checked by static_assert in src/capi/error.cpp) so the
// core does not include C headers.
#pragma once

#include <stdexcept>
#include <string>

namespace mvfit {

enum class Errc : int {
  ok = 0,
  inval = -1,
  nomem = -2,
  io = -3,
  format = -4,
  truncated = -5,
  missing = -6,
  shape = -7,
  nonfinite = -8,
  tree = -9,
  weights = -10,
  version = -11,
  bufsize = -12,
  notfound = -13,
  degenerate = -14,
  nodata = -15,
  solver = -16,
  units = -17,
  internal = -100,
};

class Error : public std::runtime_error {
 public:
  Error(Errc code, const std::string& message) : std::runtime_error(message), code_(code) {}
  Errc code() const noexcept { return code_; }

 private:
  Errc code_;
};

// Throws Error(code, message). Keeps call sites to one line.
[[noreturn]] inline void fail(Errc code, const std::string& message) { throw Error(code, message); }

}  // namespace mvfit
