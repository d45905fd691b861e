// Shelf's metrics as the field computes them (VoxelPose's lib/dataset/shelf.py
// `evaluate`, MVPose's src/m_utils/evaluate.py; docs/BENCHMARKS.md cites them):
// PCP over 10 limbs - upper/lower arms and legs, the head (bottom of head to
// top of head) and the torso (midpoint of the hips to the bottom of head); a
// limb is correct when the mean of its two end errors is at most half its
// ground-truth length; a frame without a prediction counts every limb wrong.
// The mean error is over 13 joints: the 12 limb joints and the pelvis.
#pragma once

#include <array>
#include <string>
#include <vector>

namespace shelf {

// Shelf joint order (ground_truth.json): 0 r_ankle, 1 r_knee, 2 r_hip, 3 l_hip,
// 4 l_knee, 5 l_ankle, 6 r_wrist, 7 r_elbow, 8 r_shoulder, 9 l_shoulder,
// 10 l_elbow, 11 l_wrist, 12 bottom_head, 13 top_head, 14 pelvis.
constexpr int kMeanJoints[13] = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 14};
constexpr int kNumLimbs = 10;
const char* limb_name(int limb);  // "r_lower_leg", ..., "head", "torso"

struct ActorScore {
  long gt_frames = 0;      // frames with ground truth
  long predicted = 0;      // of those, frames with a prediction
  long limb_correct[kNumLimbs] = {0};
  double joint_sum[15] = {0};
  long joint_n[15] = {0};

  // gt, pred: 15 x 3 metres; pred null = no prediction; NaN rows = missing.
  void add(const double* gt, const double* pred);
  double mean13_mm() const;  // over (frame, joint) pairs present
  double joint_mm(int j) const;
  double pcp() const;        // 0..1
  double limb_pcp(int limb) const;
  double coverage13() const;  // share of the 13 joints x gt frames that had a prediction
  ActorScore& operator+=(const ActorScore& o);  // pools frames (several actors)
};

// Running mean of 3-vectors.
struct Mean3 {
  double sum[3] = {0, 0, 0};
  long n = 0;
  void add(const double* v);
  double get(int c) const;
};

// R^T (a - b) with R = rotation of axis-angle `aa` (the fit's global
// orientation: x = the person's left, y = up, z = forward).
std::array<double, 3> in_body_frame(const double aa[3], const double* a, const double* b);

double median(std::vector<double> v);

}  // namespace shelf
