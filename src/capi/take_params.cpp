#include "capi/take_params.hpp"

#include <cmath>
#include <string>

#include "core/common/error.hpp"
#include "mvfit/take.h"

namespace mvfit::capi {

namespace {

using mvfit::take::TakeOptions;

struct ParamInfo {
  int id;
  double lower, upper;
  bool integral;
  double TakeOptions::*field;
};

const ParamInfo kParams[] = {
    {MVFIT_TAKE_PARAM_POSE_PRIOR, 0, 1e9, false, &TakeOptions::pose_prior},
    {MVFIT_TAKE_PARAM_SHAPE, 0, 1e9, false, &TakeOptions::shape},
    {MVFIT_TAKE_PARAM_KEYPOINTS, 1e-12, 1e9, false, &TakeOptions::keypoints},
    {MVFIT_TAKE_PARAM_KEYPOINT_SIGMA_MM, 0, 1e6, false, &TakeOptions::keypoint_sigma_mm},
    {MVFIT_TAKE_PARAM_REPROJECTION, 0, 1e9, false, &TakeOptions::reprojection},
    {MVFIT_TAKE_PARAM_REPROJECTION_SIGMA_PX, 0, 1e6, false, &TakeOptions::reprojection_sigma_px},
    {MVFIT_TAKE_PARAM_POSE_VELOCITY, 0, 1e9, false, &TakeOptions::pose_velocity},
    {MVFIT_TAKE_PARAM_POSE_ACCELERATION, 0, 1e9, false, &TakeOptions::pose_acceleration},
    {MVFIT_TAKE_PARAM_TRANS_VELOCITY, 0, 1e9, false, &TakeOptions::trans_velocity},
    {MVFIT_TAKE_PARAM_TRANS_ACCELERATION, 0, 1e9, false, &TakeOptions::trans_acceleration},
    {MVFIT_TAKE_PARAM_SHAPE_BOUND, 0, 10, false, &TakeOptions::shape_bound},
    {MVFIT_TAKE_PARAM_MAX_ITER, 0, 100000, true, nullptr},
    {MVFIT_TAKE_PARAM_IRLS_ROUNDS, 0, 100, true, nullptr},
    {MVFIT_TAKE_PARAM_TOL, 1e-14, 1, false, &TakeOptions::tol},
    {MVFIT_TAKE_PARAM_LEARN_OFFSETS, 0, 1, true, nullptr},
    {MVFIT_TAKE_PARAM_OFFSET_SIGMA_MM, 1e-3, 1e6, false, &TakeOptions::offset_sigma_mm},
    {MVFIT_TAKE_PARAM_OFFSET_BOUND_MM, 0, 1000, false, &TakeOptions::offset_bound_mm},
    {MVFIT_TAKE_PARAM_CUT_SPEED, 0, 1e6, false, &TakeOptions::cut_speed},
    {MVFIT_TAKE_PARAM_CUT_TURN, 0, 1e6, false, &TakeOptions::cut_turn},
    {MVFIT_TAKE_PARAM_KEYPOINTS_WITH_2D, 0, 1, false, &TakeOptions::keypoints_with_2d},
};

const ParamInfo& param(int id) {
  for (const ParamInfo& p : kParams)
    if (p.id == id) return p;
  fail(Errc::inval, "unknown take parameter " + std::to_string(id));
}

}  // namespace

void take_param_bounds(double* out_lower, double* out_upper, int id) {
  const ParamInfo& p = param(id);
  if (out_lower) *out_lower = p.lower;
  if (out_upper) *out_upper = p.upper;
}

void set_take_param(TakeOptions& options, int id, double value) {
  const ParamInfo& p = param(id);
  if (std::isnan(value) || value < p.lower || value > p.upper)
    fail(Errc::inval, "take parameter " + std::to_string(id) + ": value " + std::to_string(value) + " outside [" +
                          std::to_string(p.lower) + ", " + std::to_string(p.upper) + "]");
  if (p.integral && value != std::floor(value))
    fail(Errc::inval, "take parameter " + std::to_string(id) + " takes integer values");
  TakeOptions o = options;
  if (p.field)
    o.*(p.field) = value;
  else if (id == MVFIT_TAKE_PARAM_MAX_ITER)
    o.max_iter = static_cast<int>(value);
  else if (id == MVFIT_TAKE_PARAM_LEARN_OFFSETS)
    o.learn_offsets = value != 0.0;
  else
    o.irls_rounds = static_cast<int>(value);
  const std::string why = o.check();
  if (!why.empty()) fail(Errc::inval, "take parameter " + std::to_string(id) + ": " + why);
  options = o;
}

double get_take_param(const TakeOptions& o, int id) {
  const ParamInfo& p = param(id);
  if (p.field) return o.*(p.field);
  if (id == MVFIT_TAKE_PARAM_MAX_ITER) return static_cast<double>(o.max_iter);
  if (id == MVFIT_TAKE_PARAM_LEARN_OFFSETS) return o.learn_offsets ? 1.0 : 0.0;
  return static_cast<double>(o.irls_rounds);
}

}  // namespace mvfit::capi
