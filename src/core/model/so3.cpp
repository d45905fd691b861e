#include "core/model/so3.hpp"

#include <cmath>

namespace mvfit::so3 {
namespace {

// Below these angles the closed forms are replaced by their Taylor series
// (see so3.hpp); the truncation error there is < 1e-20 relative.
constexpr double kTaylorAB = 1e-4;
constexpr double kTaylorC = 2e-2;

struct Coeffs {
  double a;  // sin t / t
  double b;  // (1 - cos t) / t^2
  double c;  // (t - sin t) / t^3
};

Coeffs coeffs(double t2, bool need_c) {
  Coeffs k{};
  const double t = std::sqrt(t2);
  if (t < kTaylorAB) {
    k.a = 1.0 - t2 / 6.0 * (1.0 - t2 / 20.0);
    k.b = 0.5 - t2 / 24.0 * (1.0 - t2 / 30.0);
  } else {
    const double h = 0.5 * t;
    const double sh = std::sin(h), ch = std::cos(h);
    k.a = 2.0 * sh * ch / t;
    const double q = sh / h;
    k.b = 0.5 * q * q;
  }
  if (need_c) {
    if (t < kTaylorC) {
      // 1/6 - t^2/120 + t^4/5040 - t^6/362880
      k.c = 1.0 / 6.0 - t2 * (1.0 / 120.0 - t2 * (1.0 / 5040.0 - t2 / 362880.0));
    } else {
      k.c = (t - k.a * t) / (t2 * t);
    }
  }
  return k;
}

// One code path for R, so values are bit-identical with and without Jacobians.
Mat3 compose_R(const Coeffs& k, const Mat3& K, const Mat3& K2) {
  Mat3 R = k.a * K + k.b * K2;
  R.diagonal().array() += 1.0;
  return R;
}

}  // namespace

Mat3 rodrigues(const Vec3& r) {
  const Coeffs k = coeffs(r.squaredNorm(), false);
  const Mat3 K = hat(r);
  const Mat3 K2 = K * K;
  return compose_R(k, K, K2);
}

void rodrigues(const Vec3& r, Mat3& R, Mat3& Jr) {
  const Coeffs k = coeffs(r.squaredNorm(), true);
  const Mat3 K = hat(r);
  const Mat3 K2 = K * K;
  R = compose_R(k, K, K2);
  Jr = Mat3::Identity() - k.b * K + k.c * K2;
}

void rodrigues_derivatives(const Vec3& r, Mat3& R, Mat3 dR[3]) {
  Mat3 Jr;
  rodrigues(r, R, Jr);
  for (int i = 0; i < 3; ++i) dR[i] = R * hat(Jr.col(i));
}

Mat3 rodrigues_smplx(const Vec3& r) {
  const double angle = (r + Vec3::Constant(1e-8)).norm();
  const Vec3 dir = r / angle;
  const Mat3 K = hat(dir);
  return Mat3::Identity() + std::sin(angle) * K + (1.0 - std::cos(angle)) * (K * K);
}

}  // namespace mvfit::so3
