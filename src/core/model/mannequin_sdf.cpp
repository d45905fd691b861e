// Signed distance field of the mannequin: a smooth union (polynomial smooth-min)
// of a lofted torso, round cones and ellipsoids, cut flat at the floor.
//
// Round cones use the exact distance; ellipsoids and the loft use the usual
// first-order approximations, which are distance-like near the surface — all
// that the mesher (sign changes, crossings) and the projection (Newton steps on
// f / |grad f|) need.
#include <algorithm>
#include <cmath>
#include <limits>

#include "core/model/mannequin_impl.hpp"

namespace mvfit::mannequin {
namespace {

double smin(double a, double b, double k) {
  const double h = std::max(k - std::abs(a - b), 0.0) / k;
  return std::min(a, b) - h * h * k * 0.25;
}

double round_cone(const Vec3& p, const Vec3& a, const Vec3& b, double r1, double r2) {
  const Vec3 ba = b - a;
  const double l2 = ba.squaredNorm();
  const double rr = r1 - r2;
  const double a2 = l2 - rr * rr;
  const double il2 = 1.0 / l2;
  const Vec3 pa = p - a;
  const double y = pa.dot(ba);
  const double z = y - l2;
  const double x2 = (pa * l2 - ba * y).squaredNorm();
  const double y2 = y * y * l2;
  const double z2 = z * z * l2;
  const double k = (rr > 0 ? 1.0 : (rr < 0 ? -1.0 : 0.0)) * rr * rr * x2;
  if ((z > 0 ? 1.0 : (z < 0 ? -1.0 : 0.0)) * a2 * z2 > k) return std::sqrt(x2 + z2) * il2 - r2;
  if ((y > 0 ? 1.0 : (y < 0 ? -1.0 : 0.0)) * a2 * y2 < k) return std::sqrt(x2 + y2) * il2 - r1;
  return (std::sqrt(x2 * a2 * il2) + y * rr) * il2 - r1;
}

double ellipsoid(const Vec3& q, const Vec3& r) {
  const double k0 = q.cwiseQuotient(r).norm();
  const double k1 = q.cwiseQuotient(r.cwiseProduct(r)).norm();
  if (k1 < 1e-12) return -r.minCoeff();
  return k0 * (k0 - 1.0) / k1;
}

double primitive(const Primitive& pr, const Vec3& p) {
  if (pr.kind == PrimKind::ellipsoid) return ellipsoid(p - pr.a, pr.radii);
  const Vec3 q = pr.a + (p - pr.a).cwiseQuotient(pr.scale);
  return round_cone(q, pr.a, pr.b, pr.ra, pr.rb) * pr.scale.minCoeff();
}

// Cubic Hermite interpolation of the loft keyframes in y (C1, finite-difference
// tangents), then the approximate distance to the elliptic cross-section.
double loft(const std::vector<std::array<double, 4>>& L, const Vec3& p) {
  const int n = static_cast<int>(L.size());
  const double y = std::clamp(p.y(), L[0][0], L[n - 1][0]);
  int i = 0;
  while (i < n - 2 && y > L[i + 1][0]) ++i;
  const double y0 = L[i][0], y1 = L[i + 1][0], dy = y1 - y0;
  const double t = (y - y0) / dy;
  const double h00 = 2 * t * t * t - 3 * t * t + 1, h10 = t * t * t - 2 * t * t + t;
  const double h01 = -2 * t * t * t + 3 * t * t, h11 = t * t * t - t * t;
  double v[3];
  for (int c = 1; c < 4; ++c) {
    auto slope = [&](int j) {
      const int a = std::max(j - 1, 0), b = std::min(j + 1, n - 1);
      return (L[b][c] - L[a][c]) / (L[b][0] - L[a][0]);
    };
    v[c - 1] = h00 * L[i][c] + h10 * dy * slope(i) + h01 * L[i + 1][c] + h11 * dy * slope(i + 1);
  }
  const double half_w = v[0], zc = 0.5 * (v[1] + v[2]), half_d = 0.5 * (v[1] - v[2]);
  const Eigen::Vector2d q(p.x() / half_w, (p.z() - zc) / half_d);
  const Eigen::Vector2d q2(p.x() / (half_w * half_w), (p.z() - zc) / (half_d * half_d));
  const double k0 = q.norm(), k1 = q2.norm();
  double d = k1 < 1e-12 ? -std::min(half_w, half_d) : k0 * (k0 - 1.0) / k1;
  d = std::max(d, std::max(L[0][0] - p.y(), p.y() - L[n - 1][0]));
  return d;
}

bool outside_box(const Primitive& pr, const Vec3& p) {
  return (p.array() < pr.box_lo.array()).any() || (p.array() > pr.box_hi.array()).any();
}

}  // namespace

double sdf(const Skeleton& s, const Vec3& p) {
  double f = loft(s.loft, p);
  for (const Primitive& pr : s.prims) {
    // Outside the grown bounds a primitive is at least blend + 3 cm away, so it
    // cannot change f anywhere near the surface (where the mesher looks).
    if (outside_box(pr, p)) continue;
    f = smin(f, primitive(pr, p), pr.blend);
  }
  // Flat soles: smooth intersection with the half-space above the floor.
  const double k = 0.006, g = s.floor_y - p.y();
  return -smin(-f, -g, k);
}

Group nearest_group(const Skeleton& s, const Vec3& p) {
  double best = loft(s.loft, p);
  Group g = kTrunk;
  for (const Primitive& pr : s.prims) {
    if (outside_box(pr, p) && best < pr.blend + 0.03) continue;  // cannot be nearer
    const double d = primitive(pr, p);
    if (d < best) {
      best = d;
      g = pr.group;
    }
  }
  return g;
}

double sdf_grad(const Skeleton& s, const Vec3& p, Vec3& grad) {
  const double e = 1e-5;
  const double f = sdf(s, p);
  for (int c = 0; c < 3; ++c) {
    Vec3 q = p;
    q[c] += e;
    grad[c] = (sdf(s, q) - f) / e;
  }
  return f;
}

}  // namespace mvfit::mannequin
