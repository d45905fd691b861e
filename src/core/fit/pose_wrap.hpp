// Axis-angle joints beyond pi. The joint limits are per-axis boxes on the
// axis-angle components, and a box whose corners reach past |theta| = pi lets a
// joint settle in an aliased rotation: theta and theta * (1 - 2 pi / |theta|) are
// the same rotation, the box holds the first but not the second, and the fit can
// sit in a wrapped minimum it cannot leave (an elbow on three limits at once at
// |theta| ~ 4.3, docs/fitting.md "Rotations beyond pi"). These helpers find such
// joints and bring them back to the principal angle inside the limits.
#pragma once

#include "core/fit/joint_limits.hpp"

namespace mvfit::fit {

// Number of non-root joints (pose values 3.. of limits.size()) whose angle exceeds pi.
int joints_beyond_pi(const JointLimits& limits, const double* pose);

// Rewraps every non-root joint with |theta| > pi to its principal axis-angle
// (angle 2 pi - |theta|, the axis reversed) and clamps it into the limits; the
// other joints are left alone. Returns the number of joints rewrapped.
int rewrap_beyond_pi(const JointLimits& limits, double* pose);

}  // namespace mvfit::fit
