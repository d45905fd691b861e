// mvfit::Camera: a pinhole camera with OpenCV's distortion or fisheye model and
// world -> camera extrinsics (x_cam = R x_world + t, metres; +z forward, y down).
// A Camera is plain data; all methods are const and thread-safe.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>

namespace mvfit {

enum class Distortion : int {
  none = 0,
  opencv = 1,   // k1 k2 p1 p2 k3 k4 k5 k6 (rational model; absent = 0)
  fisheye = 2,  // k1 k2 k3 k4 (cv::fisheye), rest 0
};

using Mat23 = Eigen::Matrix<double, 2, 3>;

struct Camera {
  std::string name;
  int width = 0, height = 0;  // image size in pixels; 0 = unknown
  double fx = 0, fy = 0, cx = 0, cy = 0, skew = 0;
  Distortion model = Distortion::none;
  std::array<double, 8> dist{};
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();

  Eigen::Vector3d centre() const { return -R.transpose() * t; }
  Eigen::Vector3d to_camera(const Eigen::Vector3d& X) const { return R * X + t; }

  // Normalized undistorted (x, y) -> distorted normalized (x', y'); J = d(x',y')/d(x,y).
  Eigen::Vector2d distort(const Eigen::Vector2d& xn, Eigen::Matrix2d* J = nullptr) const;
  // Distorted normalized -> pixel (applies K) and back.
  Eigen::Vector2d to_pixel(const Eigen::Vector2d& xd) const {
    return {fx * xd.x() + skew * xd.y() + cx, fy * xd.y() + cy};
  }
  Eigen::Vector2d from_pixel(const Eigen::Vector2d& px) const {
    const double y = (px.y() - cy) / fy;
    return {(px.x() - cx - skew * y) / fx, y};
  }
  // Pixel -> normalized undistorted coordinates, inverting distort() by Newton's
  // method to |distort(x) - x'| < 1e-12 (normalized units). Returns false (and
  // leaves *xn at the best estimate) where no inverse exists.
  bool undistort(const Eigen::Vector2d& px, Eigen::Vector2d* xn) const;
  // Normalized undistorted -> pixel (distortion then K).
  Eigen::Vector2d normalized_to_pixel(const Eigen::Vector2d& xn, Eigen::Matrix2d* J = nullptr) const;
  // World point -> pixel. Returns false if the point is not in front (z <= 0);
  // *px and *J are then unspecified. J = d(pixel)/d(world point).
  bool project(const Eigen::Vector3d& X, Eigen::Vector2d* px, Mat23* J = nullptr) const;
};

// Throws Error(inval / nonfinite) naming the camera if a field is unusable:
// non-finite values, fx/fy <= 0, R not a rotation, empty name, negative size,
// unknown model, non-zero coefficients the model does not use.
void validate(const Camera& cam);

}  // namespace mvfit
