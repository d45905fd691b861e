// Initialization of a cold fit (design.md section 1): mean shape, an A pose, and
// the global orientation and translation that align the model's torso with the
// triangulated one (weighted Kabsch), so stage 1 never starts facing backwards.
#pragma once

#include <vector>

#include "core/fit/model_keypoints.hpp"

namespace mvfit::fit {

// The A pose: arms ~45 degrees below horizontal, elbows and knees slightly bent
// (the joints of those names; every other value 0). pose: 3J values.
void a_pose(const Model& model, double* pose);

// True if every source of the keypoint is a torso joint of the model (pelvis,
// hips, spine, neck, collars, shoulders, by SMPL's names).
bool is_torso_keypoint(const FitKeypoint& k, const Model& model);

struct TorsoAlignment {
  double global_orient[3] = {0, 0, 0};
  double trans[3] = {0, 0, 0};
  int points_used = 0;
  bool from_torso = false;  // false: fell back to all keypoints
};

// kp: workspace; betas: shape used (num_betas values); pose: the A pose (3J
// values; its global orientation is replaced). Throws Errc::nodata if fewer than three
// usable keypoints are present (orientation undetermined).
TorsoAlignment align_torso(ModelKeypoints& kp, const double* betas, const double* pose,
                           const MatX3& target, const std::vector<double>& conf);

// The translation minimising sum_k c_k |K_k + gamma - target_k|^2 for fixed
// betas and pose (closed form); false if no keypoint is present.
bool best_translation(ModelKeypoints& kp, const double* betas, const double* pose,
                      const MatX3& target, const std::vector<double>& conf, double trans[3]);

}  // namespace mvfit::fit
