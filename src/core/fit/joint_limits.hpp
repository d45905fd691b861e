// Anatomical joint limits as box bounds on the axis-angle components of the 23
// body joints (SMPL local axes: x = person's left, y = up, z = forward in the T
// pose). Ipopt treats them as variable bounds, so no result leaves them
// (docs/fitting.md has the table). Global orientation is unbounded.
#pragma once

namespace mvfit::fit {

struct JointLimits {
  double lower[72];
  double upper[72];
};

// The built-in table, derived from CMU motion capture (tools/mocap/build.py
// writes joint_limits_table.inc). Entries 0..2 (global orientation) are +-1e20
// (Ipopt: none).
const JointLimits& default_joint_limits();

// The hand-written table of earlier versions (benchmarks compare against it).
const JointLimits& legacy_joint_limits();

// Clamps pose (72) into the limits; returns the largest correction applied.
double clamp_to_limits(const JointLimits& limits, double* pose);

// True if every body-pose value lies within [lower - tol, upper + tol].
bool within_limits(const JointLimits& limits, const double* pose, double tol = 0.0);

}  // namespace mvfit::fit
