// Distortion, its inverse and projection. The formulas are OpenCV's
// (cv::projectPoints and cv::fisheye::projectPoints); the inverse is Newton's
// method rather than OpenCV's fixed-point iteration, so it converges to machine
// precision across the whole image instead of stopping after a fixed count.
#include "core/camera/camera.hpp"

#include <Eigen/LU>
#include <cmath>
#include <limits>

#include "core/common/error.hpp"
#include "core/camera/rotation.hpp"

namespace mvfit {
namespace {

Eigen::Vector2d distort_opencv(const std::array<double, 8>& d, const Eigen::Vector2d& p,
                               Eigen::Matrix2d* J) {
  const double k1 = d[0], k2 = d[1], p1 = d[2], p2 = d[3], k3 = d[4], k4 = d[5], k5 = d[6],
               k6 = d[7];
  const double x = p.x(), y = p.y();
  const double r2 = x * x + y * y;
  const double num = 1 + r2 * (k1 + r2 * (k2 + r2 * k3));
  const double den = 1 + r2 * (k4 + r2 * (k5 + r2 * k6));
  const double radial = num / den;
  const Eigen::Vector2d out(x * radial + 2 * p1 * x * y + p2 * (r2 + 2 * x * x),
                            y * radial + p1 * (r2 + 2 * y * y) + 2 * p2 * x * y);
  if (J) {
    const double dnum = k1 + r2 * (2 * k2 + 3 * k3 * r2);  // d num / d r2
    const double dden = k4 + r2 * (2 * k5 + 3 * k6 * r2);
    const double drad = (dnum * den - num * dden) / (den * den);  // d radial / d r2
    // d r2/dx = 2x, d r2/dy = 2y
    (*J)(0, 0) = radial + x * drad * 2 * x + 2 * p1 * y + p2 * 6 * x;
    (*J)(0, 1) = x * drad * 2 * y + 2 * p1 * x + p2 * 2 * y;
    (*J)(1, 0) = y * drad * 2 * x + p1 * 2 * x + 2 * p2 * y;
    (*J)(1, 1) = radial + y * drad * 2 * y + p1 * 6 * y + 2 * p2 * x;
  }
  return out;
}

// theta_d(theta) of the fisheye model and its derivative.
inline double fisheye_theta_d(const std::array<double, 8>& d, double th, double* dth) {
  const double t2 = th * th;
  const double poly = 1 + t2 * (d[0] + t2 * (d[1] + t2 * (d[2] + t2 * d[3])));
  if (dth) *dth = 1 + t2 * (3 * d[0] + t2 * (5 * d[1] + t2 * (7 * d[2] + t2 * 9 * d[3])));
  return th * poly;
}

Eigen::Vector2d distort_fisheye(const std::array<double, 8>& d, const Eigen::Vector2d& p,
                                Eigen::Matrix2d* J) {
  const double r = p.norm();
  if (r < 1e-12) {  // theta_d / r -> 1 at the centre
    if (J) J->setIdentity();
    return p;
  }
  const double th = std::atan(r);
  double dtd;
  const double td = fisheye_theta_d(d, th, &dtd);
  const double s = td / r;  // scale applied to (x, y)
  if (J) {
    // ds/dr = (dtd * dtheta/dr * r - td) / r^2, dtheta/dr = 1 / (1 + r^2)
    const double ds = (dtd / (1 + r * r) * r - td) / (r * r);
    const Eigen::Vector2d u = p / r;  // dr/dp
    *J = s * Eigen::Matrix2d::Identity() + ds * p * u.transpose();
  }
  return s * p;
}

}  // namespace

Eigen::Vector2d Camera::distort(const Eigen::Vector2d& xn, Eigen::Matrix2d* J) const {
  switch (model) {
    case Distortion::opencv: return distort_opencv(dist, xn, J);
    case Distortion::fisheye: return distort_fisheye(dist, xn, J);
    case Distortion::none: break;
  }
  if (J) J->setIdentity();
  return xn;
}

Eigen::Vector2d Camera::normalized_to_pixel(const Eigen::Vector2d& xn, Eigen::Matrix2d* J) const {
  Eigen::Matrix2d Jd;
  const Eigen::Vector2d xd = distort(xn, J ? &Jd : nullptr);
  if (J) {
    Eigen::Matrix2d K;
    K << fx, skew, 0, fy;
    *J = K * Jd;
  }
  return to_pixel(xd);
}

bool Camera::undistort(const Eigen::Vector2d& px, Eigen::Vector2d* xn) const {
  const Eigen::Vector2d target = from_pixel(px);
  if (model == Distortion::none) {
    *xn = target;
    return true;
  }
  if (model == Distortion::fisheye) {
    // Radially symmetric: solve theta_d(theta) = |target| in 1D (as
    // cv::fisheye::undistortPoints does, but to convergence).
    const double rd = target.norm();
    if (rd < 1e-15) {
      *xn = target;
      return true;
    }
    double th = std::min(rd, M_PI / 2 - 1e-9);
    bool ok = false;
    for (int it = 0; it < 50; ++it) {
      double dtd;
      const double f = fisheye_theta_d(dist, th, &dtd) - rd;
      if (!(dtd > 0)) break;  // beyond the fold: no inverse
      const double step = f / dtd;
      th -= step;
      if (th < 0) th = 0.5 * (th + step);  // stay on the physical branch
      if (th >= M_PI / 2) th = 0.5 * (th + step + M_PI / 2);
      if (std::abs(step) < 1e-15 * std::max(1.0, th)) {
        ok = true;
        break;
      }
    }
    const double r = std::tan(th);
    *xn = target * (r / rd);
    return ok && std::abs(fisheye_theta_d(dist, th, nullptr) - rd) < 1e-12;
  }
  // OpenCV model: a few of OpenCV's fixed-point steps give a good start, then
  // Newton on distort(x) = target with the analytic Jacobian.
  Eigen::Vector2d x = target;
  Eigen::Matrix2d J;
  for (int it = 0; it < 50; ++it) {
    const Eigen::Vector2d res = distort(x, &J) - target;
    if (res.norm() < 1e-14) {
      *xn = x;
      // A root past the fold (det J <= 0) is not the physical pre-image.
      return J.determinant() > 0;
    }
    const double det = J.determinant();
    if (!(std::abs(det) > 1e-12)) break;  // fold of the distortion: no inverse
    const Eigen::Vector2d step = J.inverse() * res;
    x -= step;
    if (!x.allFinite()) break;
  }
  *xn = x;
  return false;
}

bool Camera::project(const Eigen::Vector3d& X, Eigen::Vector2d* px, Mat23* J) const {
  const Eigen::Vector3d Xc = R * X + t;
  if (!(Xc.z() > 0)) return false;
  const double iz = 1.0 / Xc.z();
  const Eigen::Vector2d xn(Xc.x() * iz, Xc.y() * iz);
  Eigen::Matrix2d Jp;
  *px = normalized_to_pixel(xn, J ? &Jp : nullptr);
  if (J) {
    Mat23 dn;  // d xn / d Xc
    dn << iz, 0, -xn.x() * iz, 0, iz, -xn.y() * iz;
    *J = Jp * dn * R;
  }
  return true;
}

void validate(const Camera& c) {
  const std::string who = "camera '" + c.name + "': ";
  if (c.name.empty()) fail(Errc::inval, "camera name must not be empty");
  // A file can spell one ("\u0000"); the C API hands names out as C strings.
  if (c.name.find('\0') != std::string::npos) fail(Errc::inval, "camera name holds a NUL character");
  const double vals[] = {c.fx, c.fy, c.cx, c.cy, c.skew};
  for (double v : vals)
    if (!std::isfinite(v)) fail(Errc::nonfinite, who + "intrinsics are not finite");
  for (double v : c.dist)
    if (!std::isfinite(v)) fail(Errc::nonfinite, who + "distortion is not finite");
  if (!c.R.allFinite() || !c.t.allFinite())
    fail(Errc::nonfinite, who + "extrinsics are not finite");
  if (!(c.fx > 0) || !(c.fy > 0)) fail(Errc::inval, who + "fx and fy must be > 0");
  if (c.width < 0 || c.height < 0) fail(Errc::inval, who + "image size must be >= 0");
  if (!is_rotation(c.R)) fail(Errc::inval, who + "R is not a rotation matrix (orthonormal, det +1)");
  switch (c.model) {
    case Distortion::none:
      for (double v : c.dist)
        if (v != 0) fail(Errc::inval, who + "distortion model 'none' with non-zero coefficients");
      break;
    case Distortion::fisheye:
      for (int i = 4; i < 8; ++i)
        if (c.dist[static_cast<size_t>(i)] != 0)
          fail(Errc::inval, who + "fisheye distortion has 4 coefficients; entries 4..7 must be 0");
      break;
    case Distortion::opencv: break;
    default: fail(Errc::inval, who + "unknown distortion model");
  }
}

}  // namespace mvfit
