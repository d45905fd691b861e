// Anatomical joint limits as box bounds on the axis-angle components of the
// joints (SMPL local axes: x = person's left, y = up, z = forward in the T
// pose). Ipopt treats them as variable bounds, so no result leaves them
// (docs/fitting.md has the table). Global orientation is unbounded.
#pragma once

#include <vector>

namespace mvfit {
struct Model;
}

namespace mvfit::fit {

// lower/upper hold 3 values per joint (3J; the SMPL tables 72).
struct JointLimits {
  std::vector<double> lower;
  std::vector<double> upper;
  int size() const { return static_cast<int>(lower.size()); }
};

// The built-in table of SMPL's 24 joints, derived from CMU motion capture
// (tools/mocap/build.py writes joint_limits_table.inc). Entries 0..2 (global
// orientation) are +-1e20 (Ipopt: none).
const JointLimits& default_joint_limits();

// The hand-written table of earlier versions (benchmarks compare against it).
const JointLimits& legacy_joint_limits();

// The limits of a model of any skeleton: joints named as SMPL's take their rows
// of `smpl_table` (a 24-joint table; for the SMPL tree itself the result is
// that table), finger joints (SMPL-H / SMPL-X / MANO names: *_index1..3,
// *_middle*, *_ring*, *_pinky*, *_thumb*) the finger table of joint_limits.cpp
// (hinges bend one way, little side motion and twist), jaw and eyes their own
// rows, any other joint +-pi per component. The root is unbounded.
JointLimits joint_limits_for(const Model& model, const JointLimits& smpl_table = default_joint_limits());

// Clamps pose (limits.size() values) into the limits; returns the largest correction applied.
double clamp_to_limits(const JointLimits& limits, double* pose);

// True if every non-root pose value lies within [lower - tol, upper + tol].
bool within_limits(const JointLimits& limits, const double* pose, double tol = 0.0);

}  // namespace mvfit::fit
