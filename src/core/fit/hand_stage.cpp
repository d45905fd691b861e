#include "core/fit/hand_stage.hpp"

#include <algorithm>

#include "core/fit/joint_roles.hpp"
#include "core/fit/part_stage.hpp"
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

HandStage::HandStage(const Model& model, const FitLayout& layout, int num_betas)
    : plan_(plan_hand_stage(model, layout)) {
  if (!plan_.active) return;
  FitLayout hl;
  hl.name = layout.name + " (hands)";
  for (int k : plan_.keypoints) hl.keypoints.push_back(layout.keypoints[k]);
  kp_ = std::make_unique<ModelKeypoints>(model, hl, num_betas);
  energy_ = std::make_unique<StageEnergy>(*kp_);
  part_ = std::make_unique<PartEnergy>(*kp_, *energy_);
  for (size_t i = 0; i < plan_.free.size(); ++i)
    if (plan_.free[i]) free_.push_back(static_cast<int>(i));
}

StageReport HandStage::run(const StageSetup& common, const FitOptions& options, const JointLimits& limits,
                           const MatX3& target, const std::vector<double>& conf, const double* betas,
                           const double* trans, bool warm, double* pose) {
  StageReport rep;
  MatX3 hand_target;
  std::vector<double> hand_conf;
  if (!plan_.active || gather_part(plan_.keypoints, target, conf, hand_target, hand_conf) == 0) return rep;
  const int np = static_cast<int>(plan_.free.size());
  StageSetup s = part_setup(common, options, &hand_target, &hand_conf, trans);
  s.vars = StageVars{np, 0, -1, -1, 0};
  s.fixed_betas = betas;
  // Free: the fingers and wrists within their limits; the rest pinned where it is.
  // Warm, they start from the previous frame's: the body stages, which do not
  // see the hand keypoints, moved them by the prior alone (bench_hands: the
  // start's hand keypoints ~9 cm off, 8 steps instead of 4).
  const double* start = warm && common.prev_pose ? common.prev_pose : pose;
  StageSolveInput in;
  in.x0.resize(np);
  in.lower.resize(np);
  in.upper.resize(np);
  for (int i = 0; i < np; ++i) {
    in.lower[i] = plan_.free[i] ? limits.lower[i] : pose[i];
    in.upper[i] = plan_.free[i] ? limits.upper[i] : pose[i];
    in.x0[i] = std::clamp(plan_.free[i] ? start[i] : pose[i], in.lower[i], in.upper[i]);
  }
  std::vector<double> x;
  rep = solve_part_stage(*part_, *energy_, ipopt_, options, s, free_, in, warm, x);
  if (rep.usable()) std::copy(x.begin(), x.begin() + np, pose);
  return rep;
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
