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
#include <string>

#include "core/fit/joint_limits.hpp"
#include "core/fit/joint_roles.hpp"
#include "core/model/model.hpp"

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
  JointLimits l;
  l.lower.assign(3 * kSmplJoints, 0.0);
  l.upper.assign(3 * kSmplJoints, 0.0);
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

// Fingers of the left hand (the right mirrors y and z). At rest the fingers lie
// along +x, palm down, so flexion towards the palm is a negative rotation about z,
// spreading one about y, twist about x (the bone). Ranges are the usual clinical
// ones (MCP flexion to 90 degrees and ~20 degrees of hyperextension, PIP to
// ~105, DIP to ~80, spread +-20 at the knuckles, a few degrees elsewhere) with
// margin. The thumb's rest direction is oblique (its axes are not the model's),
// so its box is the generous envelope of its range of motion.
struct FingerRow {
  const char* name;  // after the side prefix and finger name: "1" (MCP), "2" (PIP), "3" (DIP)
  double lo[3], hi[3];
};
const FingerRow kFingerRows[] = {
    {"1", {-0.35, -0.45, -1.75}, {0.35, 0.45, 0.45}},
    {"2", {-0.2, -0.2, -2.0}, {0.2, 0.2, 0.15}},
    {"3", {-0.2, -0.2, -1.6}, {0.2, 0.2, 0.2}},
};
const FingerRow kThumbRows[] = {
    {"1", {-1.0, -1.0, -1.0}, {1.0, 1.0, 1.0}},
    {"2", {-0.9, -0.9, -1.2}, {0.9, 0.9, 1.2}},
    {"3", {-0.9, -0.9, -1.4}, {0.9, 0.9, 1.4}},
};
// Jaw: opening is +x (the chin moves down), a little side-to-side and forward.
const Row kJaw = {0, {-0.1, -0.25, -0.2}, {0.65, 0.25, 0.2}};
const Row kEye = {0, {-0.6, -0.8, -0.1}, {0.6, 0.8, 0.1}};

void put(JointLimits& l, int j, const double (&lo)[3], const double (&hi)[3], bool mirror) {
  for (int c = 0; c < 3; ++c) {
    const double s = (mirror && c > 0) ? -1.0 : 1.0;  // mirroring x: y and z change sign
    const double a = s * lo[c], b = s * hi[c];
    l.lower[3 * j + c] = std::min(a, b);
    l.upper[3 * j + c] = std::max(a, b);
  }
}

}  // namespace

JointLimits joint_limits_for(const Model& model, const JointLimits& smpl_table) {
  const int nj = model.num_joints();
  JointLimits l;
  l.lower.assign(3 * static_cast<size_t>(nj), -M_PI);
  l.upper.assign(3 * static_cast<size_t>(nj), M_PI);
  for (int c = 0; c < 3; ++c) {
    l.lower[c] = -1e20;
    l.upper[c] = 1e20;
  }
  for (int j = 1; j < nj; ++j) {
    const JointRole r = joint_role(model.joint_names[j]);
    if (r.smpl > 0 && smpl_table.size() == 3 * kSmplJoints) {
      for (int c = 0; c < 3; ++c) {
        l.lower[3 * j + c] = smpl_table.lower[3 * r.smpl + c];
        l.upper[3 * j + c] = smpl_table.upper[3 * r.smpl + c];
      }
    } else if (r.part == BodyPart::hand && r.segment >= 1) {
      const FingerRow& f = (r.thumb ? kThumbRows : kFingerRows)[r.segment - 1];
      put(l, j, f.lo, f.hi, finger_mirrored(model, j));
    } else if (r.kind == JointKind::jaw) {
      put(l, j, kJaw.lo, kJaw.hi, false);
    } else if (r.kind == JointKind::eye) {
      put(l, j, kEye.lo, kEye.hi, false);
    }
  }
  return l;
}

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
  for (int i = 3; i < limits.size(); ++i) {
    const double v = std::clamp(pose[i], limits.lower[i], limits.upper[i]);
    worst = std::max(worst, std::abs(v - pose[i]));
    pose[i] = v;
  }
  return worst;
}

bool within_limits(const JointLimits& limits, const double* pose, double tol) {
  for (int i = 3; i < limits.size(); ++i)
    if (!(pose[i] >= limits.lower[i] - tol && pose[i] <= limits.upper[i] + tol)) return false;
  return true;
}

}  // namespace mvfit::fit
