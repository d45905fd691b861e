#include "core/fit/rotation.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

namespace mvfit::fit {

Eigen::Matrix3d rodrigues(const Eigen::Vector3d& aa) {
  const double angle = aa.norm();
  if (angle < 1e-12) {
    Eigen::Matrix3d k;
    k << 0, -aa.z(), aa.y(), aa.z(), 0, -aa.x(), -aa.y(), aa.x(), 0;
    return Eigen::Matrix3d::Identity() + k;
  }
  return Eigen::AngleAxisd(angle, aa / angle).toRotationMatrix();
}

Eigen::Vector3d rotation_log(const Eigen::Matrix3d& r) {
  // Eigen's quaternion conversion is stable at every angle (incl. near pi).
  Eigen::Quaterniond q(r);
  q.normalize();
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  const Eigen::Vector3d v = q.vec();
  const double s = v.norm();
  if (s < 1e-12) return 2.0 * v;  // small angle: angle ~ 2 s
  const double angle = 2.0 * std::atan2(s, std::clamp(q.w(), -1.0, 1.0));
  return v * (angle / s);
}

}  // namespace mvfit::fit
