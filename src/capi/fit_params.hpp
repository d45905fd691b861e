// The pinned parameter numbers of include/mvfit/fit.h mapped onto the core
// FitOptions: bounds, integrality, get and set.
#pragma once

#include "core/fit/options.hpp"

namespace mvfit::capi {

struct ParamInfo {
  int id;
  double lower, upper;
  bool integral;
};

// Null for an unknown id.
const ParamInfo* find_param(int id);
double get_param(const fit::FitOptions& o, int id);
// Checks bounds/integrality (Errc::inval) and writes the value.
void set_param(fit::FitOptions& o, int id, double value);

}  // namespace mvfit::capi
