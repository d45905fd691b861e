// Small SO(3) helpers for initialization and results (axis-angle <-> matrix),
// with small-angle and near-pi branches.
#pragma once

#include <Eigen/Core>

namespace mvfit::fit {

Eigen::Matrix3d rodrigues(const Eigen::Vector3d& aa);
// Axis-angle of a rotation matrix, angle in [0, pi].
Eigen::Vector3d rotation_log(const Eigen::Matrix3d& r);

}  // namespace mvfit::fit
