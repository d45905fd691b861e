// The joint-limit tables. Signs follow SMPL's axes: knee flexion is +x, hip
// flexion -x, left elbow flexion -y and right elbow flexion +y (the forearm
// swings forward), left arm elevation +z, right arm elevation -z.
// The default table is generated from CMU motion capture (the range of the
// mirrored training poses plus a margin; hinges bend one way): see
// joint_limits_table.inc and tools/mocap/README.md. The legacy table below was
// written by hand (generous guesses; real motion leaves it, e.g. the collars).
#include <algorithm>
#include <cstddef>
#include <cmath>

#include "core/fit/joint_limits.hpp"

namespace mvfit::fit {
namespace {

struct Row {
  int joint;
  double lo[3], hi[3];
};

const Row kRows[] = {
#include "core/fit/joint_limits_table.inc"
};

const Row kLegacyRows[] = {
    {1, {-2.5, -0.8, -0.6}, {0.9, 0.8, 1.4}},      // left hip
    {2, {-2.5, -0.8, -1.4}, {0.9, 0.8, 0.6}},      // right hip
    {3, {-0.5, -0.6, -0.5}, {1.0, 0.6, 0.5}},      // spine1
    {4, {-0.1, -0.3, -0.2}, {2.7, 0.3, 0.2}},      // left knee (one way)
    {5, {-0.1, -0.3, -0.2}, {2.7, 0.3, 0.2}},      // right knee (one way)
    {6, {-0.5, -0.6, -0.5}, {1.0, 0.6, 0.5}},      // spine2
    {7, {-0.8, -0.5, -0.6}, {1.0, 0.5, 0.6}},      // left ankle
    {8, {-0.8, -0.5, -0.6}, {1.0, 0.5, 0.6}},      // right ankle
    {9, {-0.5, -0.6, -0.5}, {1.0, 0.6, 0.5}},      // spine3
    {10, {-0.6, -0.3, -0.3}, {0.6, 0.3, 0.3}},     // left foot
    {11, {-0.6, -0.3, -0.3}, {0.6, 0.3, 0.3}},     // right foot
    {12, {-0.7, -0.9, -0.6}, {0.9, 0.9, 0.6}},     // neck
    {13, {-0.4, -0.5, -0.4}, {0.4, 0.5, 0.6}},     // left collar
    {14, {-0.4, -0.5, -0.6}, {0.4, 0.5, 0.4}},     // right collar
    {15, {-0.6, -0.9, -0.5}, {0.7, 0.9, 0.5}},     // head
    {16, {-1.6, -2.2, -1.8}, {1.6, 1.0, 1.8}},     // left shoulder
    {17, {-1.6, -1.0, -1.8}, {1.6, 2.2, 1.8}},     // right shoulder
    {18, {-1.2, -2.7, -0.3}, {1.2, 0.1, 0.3}},     // left elbow (one way)
    {19, {-1.2, -0.1, -0.3}, {1.2, 2.7, 0.3}},     // right elbow (one way)
    {20, {-0.9, -0.7, -1.1}, {0.9, 0.7, 1.1}},     // left wrist
    {21, {-0.9, -0.7, -1.1}, {0.9, 0.7, 1.1}},     // right wrist
    {22, {-0.6, -0.6, -0.6}, {0.6, 0.6, 0.6}},     // left hand
    {23, {-0.6, -0.6, -0.6}, {0.6, 0.6, 0.6}},     // right hand
};

template <size_t N>
JointLimits build(const Row (&rows)[N]) {
  JointLimits l{};
  for (int c = 0; c < 3; ++c) {
    l.lower[c] = -1e20;
    l.upper[c] = 1e20;
  }
  for (const Row& r : rows)
    for (int c = 0; c < 3; ++c) {
      l.lower[3 * r.joint + c] = r.lo[c];
      l.upper[3 * r.joint + c] = r.hi[c];
    }
  return l;
}

}  // namespace

const JointLimits& default_joint_limits() {
  static const JointLimits limits = build(kRows);
  return limits;
}

const JointLimits& legacy_joint_limits() {
  static const JointLimits limits = build(kLegacyRows);
  return limits;
}

double clamp_to_limits(const JointLimits& limits, double* pose) {
  double worst = 0.0;
  for (int i = 3; i < 72; ++i) {
    const double v = std::clamp(pose[i], limits.lower[i], limits.upper[i]);
    worst = std::max(worst, std::abs(v - pose[i]));
    pose[i] = v;
  }
  return worst;
}

bool within_limits(const JointLimits& limits, const double* pose, double tol) {
  for (int i = 3; i < 72; ++i)
    if (!(pose[i] >= limits.lower[i] - tol && pose[i] <= limits.upper[i] + tol)) return false;
  return true;
}

}  // namespace mvfit::fit
