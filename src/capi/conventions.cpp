// The 1.0 conventions' shared checks (conventions.hpp): the buffer protocol for
// rows of 3 doubles and the version check of versioned structs.
#include "capi/conventions.hpp"

#include <string>

#include "core/common/error.hpp"

namespace mvfit::capi {

bool rows_wanted(const double* out, size_t capacity, size_t* out_count, size_t rows, const char* what) {
  if (!out && capacity == 0) {  // a count query: useless without out_count (as layout.h's)
    if (!out_count) fail(Errc::inval, std::string(what) + ": a count query (out NULL, capacity 0) needs out_count");
    *out_count = rows;
    return false;
  }
  if (out_count) *out_count = rows;
  if (!out) fail(Errc::inval, std::string(what) + ": out is NULL with capacity " + std::to_string(capacity));
  if (capacity < rows)
    fail(Errc::bufsize, std::string(what) + ": capacity " + std::to_string(capacity) + " rows < " + std::to_string(rows));
  return true;
}

void check_version(unsigned int version, unsigned int current, const char* what) {
  if (version < 1 || version > current)
    fail(Errc::version, std::string("unsupported ") + what + " version " + std::to_string(version) +
                            " (this library knows 1.." + std::to_string(current) + ")");
}

}  // namespace mvfit::capi
