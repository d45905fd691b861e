// SO(3) exponential map (Rodrigues) and its derivatives, for the body model.
//
// rodrigues() is the exact map r -> exp(hat(r)). smplx's batch_rodrigues instead
// computes angle = |r + 1e-8 (1,1,1)| and axis = r / angle, which perturbs R by
// O(1e-8) (componentwise epsilon, not an epsilon on the norm) and makes it very
// slightly non-orthonormal. We keep the exact map so that R is a rotation and
// the derivatives are exact; rodrigues_smplx() reproduces smplx bit-for-bit in
// spirit (same formula) for tests that quantify the gap (< 1e-7 on R entries,
// i.e. far below the 1e-5 m cross-check tolerance).
//
// Numerics: every coefficient is evaluated in a cancellation-free form, with
// Taylor series where the closed form is 0/0 or loses digits:
//   a = sin t / t, b = (1 - cos t) / t^2 = 2 sin^2(t/2) / t^2 (Taylor below 1e-4),
//   c = (t - sin t) / t^3 (Taylor below 2e-2, where the closed form would lose
//   more than ~1e-12 relative). Near t = pi nothing is singular for exp (a -> 0,
//   b -> 2/pi^2); the right Jacobian is only singular at t = 2 pi k, where the
//   map itself is genuinely degenerate.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products

namespace mvfit::so3 {

using Mat3 = Eigen::Matrix3d;
using Vec3 = Eigen::Vector3d;

// hat(v) x = v x x.
inline Mat3 hat(const Vec3& v) {
  Mat3 m;
  m << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return m;
}

// R = exp(hat(r)).
Mat3 rodrigues(const Vec3& r);

// R and the right Jacobian Jr: exp(hat(r + d)) = exp(hat(r)) exp(hat(Jr d)) + O(|d|^2).
// Hence dR/dr_i = R hat(Jr e_i), and for a world rotation Q = P R,
// dQ/dr_i = hat(Q Jr e_i) Q (the world angular velocity is omega_i = Q Jr e_i).
void rodrigues(const Vec3& r, Mat3& R, Mat3& Jr);

// R and dR/dr_i (i = 0, 1, 2).
void rodrigues_derivatives(const Vec3& r, Mat3& R, Mat3 dR[3]);

// smplx's batch_rodrigues formula, including its epsilon (for tests only).
Mat3 rodrigues_smplx(const Vec3& r);

}  // namespace mvfit::so3
