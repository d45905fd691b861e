// The take refinement's parameters by pinned number (mvfit_take_param), shared
// by mvfit_take_*_param (take.cpp) and mvfit_tracker_*_take_param (multi.cpp).
#pragma once

#include "core/take/take_options.hpp"

namespace mvfit::capi {

// Throw Error(inval) for an unknown parameter or a value outside its bounds
// (or not integral for the integer ones, or rejected by TakeOptions::check).
void take_param_bounds(double* out_lower, double* out_upper, int param);
void set_take_param(mvfit::take::TakeOptions& options, int param, double value);
double get_take_param(const mvfit::take::TakeOptions& options, int param);

}  // namespace mvfit::capi
