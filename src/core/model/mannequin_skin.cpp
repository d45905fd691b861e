// Skinning weights and the joint regressor of the mannequin.
//
// Weights: each vertex is first labelled with the nearest bone segment among
// the bones its body part may use (a left-leg vertex never takes a right-leg or
// arm bone), then the one-hot labels are diffused over the mesh graph, which
// blends them over a few centimetres around each joint along the surface (never
// across the gap between the legs or between arm and torso), and pruned to the
// strongest influences.
//
// Regressor: each joint is an affine combination of a ring of vertices around it
// (a slab across its bone, vertices labelled with the joint or a neighbour in
// the tree), with non-negative weights close to a Gaussian prior that reproduce
// the designed joint exactly (equality-constrained least squares with the
// negative weights dropped until none is left).
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "core/common/error.hpp"
#include "core/model/mannequin_impl.hpp"

namespace mvfit::mannequin {
namespace {

std::vector<int> allowed_bones(Group g) {
  switch (g) {
    case kLegL: return {0, 1, 4, 7, 10};
    case kLegR: return {0, 2, 5, 8, 11};
    case kArmL: return {9, 13, 16, 18, 20, 22};
    case kArmR: return {9, 14, 17, 19, 21, 23};
    default: return {0, 1, 2, 3, 6, 9, 12, 13, 14, 15};  // shoulders: arm group only
  }
}

double segment_distance(const Skeleton& s, int k, const Vec3& p) {
  const double t = segment_param(s.bone_a[k], s.bone_b[k], p);
  return (s.bone_a[k] + t * (s.bone_b[k] - s.bone_a[k]) - p).norm();
}

constexpr int kDiffuseIters = 28;
constexpr int kMaxInfluences = 4;
constexpr double kMinWeight = 0.02;

}  // namespace

double segment_param(const Vec3& a, const Vec3& b, const Vec3& p) {
  const Vec3 ab = b - a;
  const double l2 = ab.squaredNorm();
  if (l2 < 1e-18) return 0.0;
  return std::clamp((p - a).dot(ab) / l2, 0.0, 1.0);
}

MatX skinning_weights(const Skeleton& s, const Mesh& m,
                      const std::vector<std::vector<int>>& nbrs) {
  const int n = static_cast<int>(m.v.size());
  MatX w = MatX::Zero(n, kNumJoints);
  for (int i = 0; i < n; ++i) {
    int best = 0;
    double bd = 1e30;
    for (int k : allowed_bones(nearest_group(s, m.v[i]))) {
      const double d = segment_distance(s, k, m.v[i]);
      if (d < bd) {
        bd = d;
        best = k;
      }
    }
    w(i, best) = 1.0;
  }
  // Diffusion on the mesh graph: w <- (w + mean of neighbours) / 2.
  MatX next(n, kNumJoints);
  for (int it = 0; it < kDiffuseIters; ++it) {
    for (int i = 0; i < n; ++i) {
      Eigen::Matrix<double, 1, kNumJoints> avg = Eigen::Matrix<double, 1, kNumJoints>::Zero();
      for (int j : nbrs[i]) avg += w.row(j);
      next.row(i) = 0.5 * w.row(i) + (0.5 / static_cast<double>(nbrs[i].size())) * avg;
    }
    w.swap(next);
  }
  // Keep the strongest few influences above a floor; rows sum to one.
  for (int i = 0; i < n; ++i) {
    std::array<int, kNumJoints> idx;
    for (int k = 0; k < kNumJoints; ++k) idx[k] = k;
    std::stable_sort(idx.begin(), idx.end(), [&](int a, int b) { return w(i, a) > w(i, b); });
    double sum = 0.0;
    for (int r = 0; r < kNumJoints; ++r) {
      const int k = idx[r];
      if (r >= kMaxInfluences || w(i, k) < kMinWeight) w(i, k) = 0.0;
      sum += w(i, k);
    }
    w.row(i) /= sum;
  }
  return w;
}

MatX joint_regressor(const Skeleton& s, const Mesh& m, const MatX& weights) {
  const int n = static_cast<int>(m.v.size());
  MatX reg = MatX::Zero(kNumJoints, n);
  std::vector<int> label(n);
  for (int i = 0; i < n; ++i) weights.row(i).maxCoeff(&label[i]);
  for (int j = 0; j < kNumJoints; ++j) {
    const Vec3 J = s.joints[j];
    Vec3 axis = (j == 0) ? Vec3(0, 1, 0) : (s.bone_b[j] - s.bone_a[j]).normalized();
    std::vector<bool> near_label(kNumJoints, false);
    near_label[j] = true;
    if (s.parents[j] >= 0) near_label[s.parents[j]] = true;
    for (int k = 0; k < kNumJoints; ++k)
      if (s.parents[k] == j) near_label[k] = true;
    // The ring: a slab across the bone, limited to a ball around the joint.
    std::vector<int> ring;
    for (double slab : {0.025, 0.04, 0.06}) {
      ring.clear();
      for (int i = 0; i < n; ++i) {
        const Vec3 d = m.v[i] - J;
        if (near_label[label[i]] && std::abs(d.dot(axis)) < slab && d.norm() < 0.22)
          ring.push_back(i);
      }
      if (ring.size() >= 12) break;
    }
    if (ring.size() < 4) fail(Errc::internal, "mannequin: no vertex ring around a joint");
    // Prior: Gaussian in the distance to the joint, normalized.
    std::vector<double> u(ring.size());
    double us = 0.0;
    for (size_t r = 0; r < ring.size(); ++r) {
      const double d = (m.v[ring[r]] - J).norm();
      u[r] = std::exp(-(d * d) / (2 * 0.08 * 0.08));
      us += u[r];
    }
    for (double& x : u) x /= us;
    // min |w - u|^2 s.t. sum w = 1, sum w v = J, w >= 0 (negatives dropped).
    std::vector<bool> active(ring.size(), true);
    std::vector<double> w(ring.size(), 0.0);
    for (int iter = 0; iter < 100; ++iter) {
      Eigen::Matrix4d AAt = Eigen::Matrix4d::Zero();
      Eigen::Vector4d rhs(J.x(), J.y(), J.z(), 1.0);
      for (size_t r = 0; r < ring.size(); ++r) {
        if (!active[r]) continue;
        const Eigen::Vector4d a(m.v[ring[r]].x(), m.v[ring[r]].y(), m.v[ring[r]].z(), 1.0);
        AAt += a * a.transpose();
        rhs -= a * u[r];
      }
      const Eigen::Vector4d lam = AAt.ldlt().solve(rhs);
      bool negative = false;
      for (size_t r = 0; r < ring.size(); ++r) {
        if (!active[r]) {
          w[r] = 0.0;
          continue;
        }
        const Eigen::Vector4d a(m.v[ring[r]].x(), m.v[ring[r]].y(), m.v[ring[r]].z(), 1.0);
        w[r] = u[r] + a.dot(lam);
        if (w[r] < 0) negative = true;
      }
      if (!negative) break;
      for (size_t r = 0; r < ring.size(); ++r)
        if (active[r] && w[r] < 0) active[r] = false;
    }
    double sum = 0.0;
    for (size_t r = 0; r < ring.size(); ++r) {
      w[r] = std::max(w[r], 0.0);
      sum += w[r];
    }
    for (size_t r = 0; r < ring.size(); ++r) reg(j, ring[r]) = w[r] / sum;
  }
  return reg;
}

}  // namespace mvfit::mannequin
