#include "core/take/take_options.hpp"

#include <cmath>

namespace mvfit::take {
namespace {
bool nonneg(double v) { return std::isfinite(v) && v >= 0.0; }
}  // namespace

std::string TakeOptions::check() const {
  if (!(fps > 0.0) || !std::isfinite(fps)) return "fps must be > 0";
  if (!nonneg(pose_prior) || !nonneg(shape) || !nonneg(reprojection)) return "weights must be finite and >= 0";
  if (!(keypoints > 0.0) || !std::isfinite(keypoints)) return "the keypoint weight must be > 0";
  if (!(keypoints_with_2d >= 0.0 && keypoints_with_2d <= 1.0)) return "keypoints_with_2d must be in [0, 1]";
  if (!nonneg(keypoint_sigma_mm) || !nonneg(reprojection_sigma_px)) return "loss scales must be finite and >= 0";
  if (!nonneg(pose_velocity) || !nonneg(pose_acceleration) || !nonneg(trans_velocity) ||
      !nonneg(trans_acceleration))
    return "smoothness weights must be finite and >= 0";
  if (!nonneg(shape_bound)) return "shape_bound must be >= 0";
  if (!nonneg(cut_speed) || !nonneg(cut_turn)) return "cut_speed and cut_turn must be finite and >= 0";
  if (!(offset_sigma_mm > 0.0) || !std::isfinite(offset_sigma_mm)) return "offset_sigma_mm must be > 0";
  if (!nonneg(offset_bound_mm)) return "offset_bound_mm must be >= 0";
  if (max_iter < 0 || max_iter > 100000) return "max_iter must be in [0, 100000]";
  if (later_max_iter < 0 || later_max_iter > 100000) return "later_max_iter must be in [0, 100000]";
  if (!(tol > 0.0 && tol <= 1.0)) return "tol must be in (0, 1]";
  if (threads < 0 || threads > 256) return "threads must be in [0, 256]";
  if (irls_rounds < 0 || irls_rounds > 100) return "irls_rounds must be in [0, 100]";
  return {};
}

}  // namespace mvfit::take
