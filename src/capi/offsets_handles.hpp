// The opaque handles of include/mvfit/offsets.h and helpers their shim files share.
#pragma once

#include <string>
#include <vector>

#include "capi/guard.hpp"
#include "core/offsets/joint_map.hpp"
#include "core/offsets/offsets.hpp"
#include "core/offsets/truth.hpp"

struct mvfit_truth {
  mvfit::offsets::Truth truth;
};

struct mvfit_joint_map {
  mvfit::offsets::JointMap map;
};

struct mvfit_offsets {
  mvfit::offsets::Offsets offsets;
  std::vector<std::string> point_names;  // "joint:..." per entry, for mvfit_offset_info
};

namespace mvfit::capi {

// The buffer protocol of the 1.0 conventions for `rows` rows of 3 doubles:
// sets *out_count; returns false for a count query (out NULL, capacity 0);
// Errc::bufsize (nothing written) when capacity < rows.
bool rows_wanted(const double* out, size_t capacity, size_t* out_count, size_t rows, const char* what);

// A versioned struct is accepted when 1 <= version <= current.
void check_version(unsigned int version, unsigned int current, const char* what);

}  // namespace mvfit::capi
