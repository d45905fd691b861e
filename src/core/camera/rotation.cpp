#include "core/camera/rotation.hpp"

#include <Eigen/Geometry>
#include <cmath>

namespace mvfit {

Eigen::Matrix3d rodrigues_to_matrix(const Eigen::Vector3d& r) {
  const double theta2 = r.squaredNorm();
  Eigen::Matrix3d K;
  K << 0, -r.z(), r.y(), r.z(), 0, -r.x(), -r.y(), r.x(), 0;
  double a, b;  // R = I + a K + b K^2 with a = sin(t)/t, b = (1 - cos(t))/t^2
  if (theta2 < 1e-8) {
    // Taylor series: exact to double precision below 1e-4 rad.
    a = 1.0 - theta2 / 6.0;
    b = 0.5 - theta2 / 24.0;
  } else {
    const double theta = std::sqrt(theta2);
    a = std::sin(theta) / theta;
    b = (1.0 - std::cos(theta)) / theta2;
  }
  return Eigen::Matrix3d::Identity() + a * K + b * K * K;
}

Eigen::Vector3d matrix_to_rodrigues(const Eigen::Matrix3d& R) {
  // Eigen's AngleAxis uses a quaternion path that stays accurate near 0 and pi.
  const Eigen::AngleAxisd aa(Eigen::Quaterniond(R).normalized());
  double angle = aa.angle();
  Eigen::Vector3d axis = aa.axis();
  if (angle > M_PI) {  // keep |r| <= pi as cv::Rodrigues does
    angle = 2 * M_PI - angle;
    axis = -axis;
  }
  return axis * angle;
}

bool is_rotation(const Eigen::Matrix3d& R, double tol) {
  if (!R.allFinite()) return false;
  const double orth = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  return orth < tol && R.determinant() > 0;
}

}  // namespace mvfit
