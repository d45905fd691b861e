#include "core/fit/hand_stage.hpp"

#include "core/fit/joint_roles.hpp"
#include "core/model/model.hpp"

namespace mvfit::fit {

HandStagePlan plan_hand_stage(const Model& model, const FitLayout& layout) {
  HandStagePlan p;
  const int nj = model.num_joints();
  std::vector<bool> finger(static_cast<size_t>(nj), false), freed(static_cast<size_t>(nj), false);
  bool any_finger = false;
  for (int j = 0; j < nj; ++j)
    if (j < static_cast<int>(model.joint_names.size()) && joint_role(model.joint_names[j]).kind == JointKind::finger)
      finger[j] = freed[j] = any_finger = true;
  // The wrists: the non-finger parents of finger joints (the hand's orientation
  // is the detector's to tell, the body's keypoints end at the wrist).
  for (int j = 0; j < nj; ++j)
    if (finger[j] && model.parents[j] >= 0 && !finger[model.parents[j]]) freed[model.parents[j]] = true;
  // Hand keypoints that move with a finger: a finger joint, or a vertex (the tips).
  bool sees_fingers = false;
  for (int i = 0; i < layout.size(); ++i) {
    const FitKeypoint& k = layout.keypoints[i];
    if (!k.hand()) continue;
    p.keypoints.push_back(i);
    for (const KeypointSource& s : k.sources)
      sees_fingers = sees_fingers || s.vertex >= 0 || (s.joint >= 0 && finger[s.joint]);
  }
  p.active = any_finger && sees_fingers;
  p.free.assign(static_cast<size_t>(3 * nj), false);
  for (int j = 0; j < nj; ++j)
    if (freed[j]) {
      p.joints.push_back(j);
      for (int c = 0; c < 3; ++c) p.free[3 * j + c] = true;
    }
  return p;
}

void part_errors(const FitLayout& layout, const MatX3& fitted, const MatX3& target,
                 const std::vector<double>& conf, double out[4], int used[4]) {
  double sum[4] = {0, 0, 0, 0};
  for (int p = 0; p < 4; ++p) used[p] = 0;
  for (int k = 0; k < layout.size(); ++k) {
    const int p = layout.keypoints[k].part;
    if (!(conf[k] > 0.0) || p < 0 || p > 3) continue;
    sum[p] += (fitted.row(k) - target.row(k)).norm();
    ++used[p];
  }
  for (int p = 0; p < 4; ++p) out[p] = used[p] ? sum[p] / used[p] : -1.0;
}

}  // namespace mvfit::fit
