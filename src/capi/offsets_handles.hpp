// The opaque handles of include/mvfit/offsets.h and helpers their shim files share.
#pragma once

#include <string>
#include <vector>

#include "capi/conventions.hpp"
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
