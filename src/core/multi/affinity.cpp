// Epipolar affinity between detections of two views (see affinity.hpp).
#include "core/multi/affinity.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace mvfit::multi {

namespace {

Eigen::Matrix3d skew(const Eigen::Vector3d& t) {
  Eigen::Matrix3d m;
  m << 0, -t.z(), t.y(), t.z(), 0, -t.x(), -t.y(), t.x(), 0;
  return m;
}

double median_of(std::vector<double>& v) {
  const size_t m = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(m), v.end());
  return v[m];
}

}  // namespace

void AffinityOptions::validate() const {
  if (!(std::isfinite(min_confidence) && min_confidence >= 0))
    fail(Errc::inval, "association: min_confidence must be finite and >= 0");
  if (min_shared < 2) fail(Errc::inval, "association: min_shared must be >= 2");
  if (full_shared < min_shared) fail(Errc::inval, "association: full_shared must be >= min_shared");
  if (!(std::isfinite(epipolar_px) && epipolar_px > 0)) fail(Errc::inval, "association: epipolar_px must be finite and > 0");
  if (!(std::isfinite(max_extent_m) && max_extent_m > 0)) fail(Errc::inval, "association: max_extent_m must be finite and > 0");
}

Affinity::Affinity(const std::vector<Camera>& cameras) : cams_(cameras) {
  const size_t V = cams_.size();
  E_.resize(V * V);
  for (size_t a = 0; a < V; ++a) {
    focal_.push_back(0.5 * (cams_[a].fx + cams_[a].fy));
    centre_.push_back(cams_[a].centre());
    for (size_t b = 0; b < V; ++b) {
      const Eigen::Matrix3d R = cams_[b].R * cams_[a].R.transpose();
      const Eigen::Vector3d t = cams_[b].t - R * cams_[a].t;
      E_[a * V + b] = skew(t) * R;
    }
  }
}

double Affinity::pair(int va, int da, int vb, int db, const AffinityOptions& o, int k) const {
  const size_t V = cams_.size();
  const Eigen::Matrix3d& E = E_[static_cast<size_t>(va) * V + static_cast<size_t>(vb)];
  const double clip = 2.0 * o.epipolar_px;
  // The keypoints both detected, and their weights.
  shared_.clear();
  w_.clear();
  double wsum = 0;
  for (int i = 0; i < k; ++i) {
    const size_t ia = static_cast<size_t>(da) * static_cast<size_t>(k) + static_cast<size_t>(i);
    const size_t ib = static_cast<size_t>(db) * static_cast<size_t>(k) + static_cast<size_t>(i);
    if (!(conf_[ia] > 0) || !(conf_[ib] > 0)) continue;
    shared_.push_back(i);
    w_.push_back(std::sqrt(conf_[ia] * conf_[ib]));
    wsum += w_.back();
  }
  const int n = static_cast<int>(shared_.size());
  if (n < o.min_shared || !(wsum > 0)) return 0.0;
  // Epipolar distances; stop as soon as their mean must exceed epipolar_px
  // (most pairs of a crowded frame are not the same person).
  dist_.clear();
  double sum = 0;
  for (size_t s = 0; s < shared_.size(); ++s) {
    const size_t ia = static_cast<size_t>(da) * static_cast<size_t>(k) + static_cast<size_t>(shared_[s]);
    const size_t ib = static_cast<size_t>(db) * static_cast<size_t>(k) + static_cast<size_t>(shared_[s]);
    const Eigen::Vector3d& xa = xn_[ia];
    const Eigen::Vector3d& xb = xn_[ib];
    const Eigen::Vector3d lb = E * xa, la = E.transpose() * xb;
    const double nb = std::hypot(lb.x(), lb.y()), na = std::hypot(la.x(), la.y());
    double d = clip;
    if (nb > 0 && na > 0)
      d = std::min(clip, 0.5 * (std::abs(xb.dot(lb)) / nb * focal_[static_cast<size_t>(vb)] +
                                std::abs(xa.dot(la)) / na * focal_[static_cast<size_t>(va)]));
    dist_.push_back(d);
    sum += w_[s] * d;
    if (sum >= o.epipolar_px * wsum) return 0.0;
  }
  // Where each pair of rays (nearly) meets: in front of both cameras, and near
  // the others' meeting points.
  mid_.clear();
  ok_.clear();
  for (int a = 0; a < 3; ++a) coord_[a].clear();
  for (size_t s = 0; s < shared_.size(); ++s) {
    const size_t ia = static_cast<size_t>(da) * static_cast<size_t>(k) + static_cast<size_t>(shared_[s]);
    const size_t ib = static_cast<size_t>(db) * static_cast<size_t>(k) + static_cast<size_t>(shared_[s]);
    const Eigen::Vector3d &ra = ray_[ia], &rb = ray_[ib];
    const Eigen::Vector3d w = centre_[static_cast<size_t>(va)] - centre_[static_cast<size_t>(vb)];
    const double b = ra.dot(rb), dd = ra.dot(w), e = rb.dot(w), den = 1.0 - b * b;
    bool front = false;
    Eigen::Vector3d m = Eigen::Vector3d::Zero();
    if (den > 1e-9) {
      const double t = (b * e - dd) / den, u = (e - b * dd) / den;
      front = t > 0 && u > 0;
      m = 0.5 * (centre_[static_cast<size_t>(va)] + t * ra + centre_[static_cast<size_t>(vb)] + u * rb);
    }
    mid_.push_back(m);
    ok_.push_back(front ? 1 : 0);
    if (front)
      for (int a = 0; a < 3; ++a) coord_[a].push_back(m(a));
  }
  if (coord_[0].empty()) return 0.0;
  const Eigen::Vector3d med(median_of(coord_[0]), median_of(coord_[1]), median_of(coord_[2]));
  sum = 0;
  for (size_t s = 0; s < shared_.size(); ++s) {
    const double d = ok_[s] && (mid_[s] - med).norm() <= o.max_extent_m ? dist_[s] : clip;
    sum += w_[s] * d;
  }
  const double a = 1.0 - sum / wsum / o.epipolar_px;
  return a <= 0 ? 0.0 : a * std::min(1.0, static_cast<double>(n) / o.full_shared);
}

Eigen::MatrixXd Affinity::compute(const Frame2D& f, const AffinityOptions& o) {
  const int V = f.num_views(), N = f.total(), K = f.num_keypoints;
  if (V != static_cast<int>(cams_.size()))
    fail(Errc::inval, "association: " + std::to_string(V) + " views for " + std::to_string(cams_.size()) + " cameras");
  const size_t nk = static_cast<size_t>(N) * static_cast<size_t>(K);
  xn_.assign(nk, Eigen::Vector3d::Zero());
  ray_.assign(nk, Eigen::Vector3d::Zero());
  conf_.assign(nk, 0.0);
  count_.assign(static_cast<size_t>(N), 0);
  for (int v = 0; v < V; ++v)
    for (int d = f.first[static_cast<size_t>(v)]; d < f.first[static_cast<size_t>(v) + 1]; ++d) {
      const double* p = f.detection(d);
      const Camera& cam = cams_[static_cast<size_t>(v)];
      for (int i = 0; i < K; ++i) {
        const double* q = p + 3 * i;
        if (!(std::isfinite(q[0]) && std::isfinite(q[1]) && std::isfinite(q[2]) && q[2] > 0 && q[2] >= o.min_confidence))
          continue;
        Eigen::Vector2d xn;
        if (!cam.undistort(Eigen::Vector2d(q[0], q[1]), &xn)) continue;
        const size_t at = static_cast<size_t>(d) * static_cast<size_t>(K) + static_cast<size_t>(i);
        xn_[at] = Eigen::Vector3d(xn.x(), xn.y(), 1.0);
        ray_[at] = (cam.R.transpose() * xn_[at]).normalized();
        conf_[at] = q[2];
        count_[static_cast<size_t>(d)]++;
      }
    }
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(N, N);
  for (int va = 0; va < V; ++va)
    for (int vb = va + 1; vb < V; ++vb)
      for (int a = f.first[static_cast<size_t>(va)]; a < f.first[static_cast<size_t>(va) + 1]; ++a) {
        if (count_[static_cast<size_t>(a)] < o.min_shared) continue;
        for (int b = f.first[static_cast<size_t>(vb)]; b < f.first[static_cast<size_t>(vb) + 1]; ++b) {
          if (count_[static_cast<size_t>(b)] < o.min_shared) continue;
          S(a, b) = S(b, a) = pair(va, a, vb, b, o, K);
        }
      }
  return S;
}

}  // namespace mvfit::multi
