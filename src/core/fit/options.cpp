#include <cmath>
#include <string>

#include "core/fit/options.hpp"

namespace mvfit::fit {
namespace {

bool nonneg(double v) { return std::isfinite(v) && v >= 0.0; }

}  // namespace

std::string FitOptions::check() const {
  const StageWeights* st[2] = {&stage1, &stage2};
  for (int s = 0; s < 2; ++s) {
    const StageWeights& w = *st[s];
    if (!nonneg(w.pose_prior) || !nonneg(w.bone) || !nonneg(w.shape) || !nonneg(w.keypoints) ||
        !nonneg(w.reprojection))
      return "stage " + std::to_string(s + 1) + " weights must be finite and >= 0";
  }
  if (!(stage2.keypoints > 0.0)) return "the stage 2 keypoint weight must be > 0";
  if (!nonneg(temporal_pose) || !nonneg(temporal_trans)) return "temporal weights must be >= 0";
  if (!nonneg(reprojection_sigma_px)) return "reprojection_sigma_px must be finite and >= 0";
  if (!nonneg(shape_bound)) return "shape_bound must be >= 0";
  if (num_betas < 0 || num_betas > 300) return "num_betas must be in [0, 300]";
  if (num_expression < 0 || num_expression > 100) return "num_expression must be in [0, 100]";
  if (!nonneg(expression_prior)) return "expression_prior must be finite and >= 0";
  if (max_iter_stage1 < 0 || max_iter_stage2 < 0) return "iteration limits must be >= 0";
  if (!(tol > 0.0) || !std::isfinite(tol)) return "tol must be > 0";
  if (!(acceptable_tol > 0.0) || !std::isfinite(acceptable_tol)) return "acceptable_tol must be > 0";
  if (acceptable_iter < 0) return "acceptable_iter must be >= 0";
  if (presolve_iter < 0) return "presolve_iter must be >= 0";
  if (!(presolve_tol > 0.0 && presolve_tol <= 1.0)) return "presolve_tol must be in (0, 1]";
  if (!(warm_mu_init > 0.0) || !std::isfinite(warm_mu_init)) return "warm_mu_init must be > 0";
  if (!(acceptable_obj_change > 0.0) || !std::isfinite(acceptable_obj_change))
    return "acceptable_obj_change must be > 0";
  if (!(max_cpu_time > 0.0)) return "max_cpu_time must be > 0";
  if (print_level < 0 || print_level > 12) return "print_level must be in [0, 12]";
  if (!nonneg(min_confidence) || min_confidence > 1.0) return "min_confidence must be in [0, 1]";
  if (!(robust_threshold_px > 0.0)) return "robust_threshold_px must be > 0";
  if (shape_frames < 0) return "shape_frames must be >= 0";
  return {};
}

}  // namespace mvfit::fit
