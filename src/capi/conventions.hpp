// Helpers for the C API's 1.0 conventions (one buffer protocol, one version
// check), shared by every shim file that follows them.
#pragma once

#include <cstddef>

namespace mvfit::capi {

// The buffer protocol of the 1.0 conventions for `rows` rows of 3 doubles:
// sets *out_count; returns false for a count query (out NULL, capacity 0;
// Errc::inval without out_count);
// Errc::bufsize (nothing written) when capacity < rows.
bool rows_wanted(const double* out, size_t capacity, size_t* out_count, size_t rows, const char* what);

// A versioned struct is accepted when 1 <= version <= current.
void check_version(unsigned int version, unsigned int current, const char* what);

}  // namespace mvfit::capi
