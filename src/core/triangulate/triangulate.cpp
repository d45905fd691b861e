// Eq. 1 of the paper as a 4x4 symmetric eigenproblem: the smallest right
// singular vector of the weighted 2V x 4 matrix A is the eigenvector of A^T A
// with the smallest eigenvalue. Accumulating A^T A keeps everything fixed-size
// (no allocation) and costs O(V) per solve.
#include "core/triangulate/triangulate.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>

#include "core/common/error.hpp"

namespace mvfit {
namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}

void TriangulateOptions::validate() const {
  if (min_views < 2) fail(Errc::inval, "triangulate options: min_views must be >= 2");
  if (!std::isfinite(min_confidence) || min_confidence < 0)
    fail(Errc::inval, "triangulate options: min_confidence must be finite and >= 0");
  if (!(robust_threshold_px > 0) || !std::isfinite(robust_threshold_px))
    fail(Errc::inval, "triangulate options: robust_threshold_px must be finite and > 0");
  if (!(min_ray_angle_deg >= 0) || !(min_ray_angle_deg < 90))
    fail(Errc::inval, "triangulate options: min_ray_angle_deg must be in [0, 90)");
}

Triangulator::Triangulator(const Rig& rig, const TriangulateOptions& options) {
  if (rig.empty()) fail(Errc::inval, "triangulator: the rig has no cameras");
  if (rig.size() > kMaxViews)
    fail(Errc::inval, "triangulator: at most " + std::to_string(kMaxViews) + " cameras");
  set_options(options);
  cams_ = rig.cameras();
  P_.resize(cams_.size());
  for (size_t v = 0; v < cams_.size(); ++v) {
    P_[v].leftCols<3>() = cams_[v].R;
    P_[v].col(3) = cams_[v].t;
  }
}

void Triangulator::set_options(const TriangulateOptions& options) {
  options.validate();
  opts_ = options;
  min_sin_angle_ = std::sin(options.min_ray_angle_deg * M_PI / 180.0);
}

double Triangulator::reprojection_error(int view, const Eigen::Vector3d& X, double u,
                                        double v) const {
  Eigen::Vector2d px;
  if (!cams_[static_cast<size_t>(view)].project(X, &px)) return std::numeric_limits<double>::infinity();
  return std::hypot(px.x() - u, px.y() - v);
}

TriStatus Triangulator::solve(int n, int skip, Eigen::Vector3d* X) const {
  // Some pair of rays must be at least min_ray_angle apart, else depth is undetermined.
  double best = 0;
  for (int i = 0; i < n && best < min_sin_angle_; ++i)
    for (int j = i + 1; j < n; ++j)
      if (i != skip && j != skip) best = std::max(best, obs_[i].ray.cross(obs_[j].ray).norm());
  if (!(best >= min_sin_angle_) || best == 0) return TriStatus::degenerate;

  Eigen::Matrix4d M = Eigen::Matrix4d::Zero();
  for (int i = 0; i < n; ++i)
    if (i != skip) M += obs_[i].M;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> es(M);
  if (es.info() != Eigen::Success) return TriStatus::degenerate;
  const Eigen::Vector4d h = es.eigenvectors().col(0);
  // A second (near) zero eigenvalue: the solution is a line, not a point.
  const double scale = es.eigenvalues()(3);
  if (!(es.eigenvalues()(1) > 1e-14 * scale)) return TriStatus::degenerate;
  if (!(std::abs(h(3)) > 1e-12 * h.head<3>().norm())) return TriStatus::degenerate;
  *X = h.head<3>() / h(3);
  if (!X->allFinite()) return TriStatus::degenerate;
  for (int i = 0; i < n; ++i)
    if (i != skip && !(cams_[static_cast<size_t>(obs_[i].view)].to_camera(*X).z() > 0))
      return TriStatus::behind_camera;
  return TriStatus::ok;
}

double Triangulator::worst_error(int n, int skip, const Eigen::Vector3d& X, int* worst) const {
  double w = -1;
  for (int i = 0; i < n; ++i) {
    if (i == skip) continue;
    const double e = reprojection_error(obs_[i].view, X, obs_[i].u, obs_[i].v);
    if (e > w) {
      w = e;
      if (worst) *worst = i;
    }
  }
  return w;
}

TriPoint Triangulator::triangulate_keypoint(const double* obs, std::ptrdiff_t view_stride) {
  TriPoint out;
  out.X.setConstant(kNaN);
  out.reproj_error_px = kNaN;
  int n = 0;
  const int V = num_views();
  for (int v = 0; v < V; ++v) {
    const double* o = obs + v * view_stride;
    const double u = o[0], vp = o[1], c = o[2];
    if (!std::isfinite(u) || !std::isfinite(vp) || !(c > 0) || !std::isfinite(c)) continue;
    if (c < opts_.min_confidence) continue;
    ViewObs& w = obs_[static_cast<size_t>(n)];
    const Camera& cam = cams_[static_cast<size_t>(v)];
    if (!cam.undistort(Eigen::Vector2d(u, vp), &w.xn)) continue;  // outside the lens model
    w.u = u;
    w.v = vp;
    w.conf = c;
    w.weight = opts_.weighted ? c : 1.0;
    w.view = v;
    w.ray = (cam.R.transpose() * Eigen::Vector3d(w.xn.x(), w.xn.y(), 1.0)).normalized();
    const auto& P = P_[static_cast<size_t>(v)];
    const Eigen::Vector4d a = w.weight * (w.xn.x() * P.row(2) - P.row(0)).transpose();
    const Eigen::Vector4d b = w.weight * (w.xn.y() * P.row(2) - P.row(1)).transpose();
    w.M.noalias() = a * a.transpose();
    w.M.noalias() += b * b.transpose();
    ++n;
  }
  if (n < opts_.min_views) {  // missing; report what there was
    for (int i = 0; i < n; ++i) out.view_mask |= uint64_t{1} << obs_[i].view;
    out.views_used = n;
    return out;
  }

  Eigen::Vector3d X;
  TriStatus st = solve(n, -1, &X);
  if (opts_.robust) {
    // While the worst view is beyond the threshold, drop one view and re-solve:
    // the view whose removal leaves the smallest worst error among the others
    // (leave-one-out: n solves of a 4x4 each). Dropping the view with the largest
    // residual instead fails when a confident outlier drags the point so far that
    // an inlier shows the largest residual. At most V - min_views drops, unlike
    // Pose2Sim's search over all view subsets.
    while (true) {
      if (st == TriStatus::degenerate) break;
      const double worst = st == TriStatus::ok ? worst_error(n, -1, X, nullptr)
                                               : std::numeric_limits<double>::infinity();
      if (!(worst > opts_.robust_threshold_px)) break;
      if (n <= opts_.min_views) {
        if (st == TriStatus::ok) st = TriStatus::inconsistent;
        break;
      }
      int drop = -1;
      double best = std::numeric_limits<double>::infinity();
      for (int i = 0; i < n; ++i) {
        Eigen::Vector3d Xi;
        if (solve(n, i, &Xi) != TriStatus::ok) continue;
        const double e = worst_error(n, i, Xi, nullptr);
        if (e < best) {
          best = e;
          drop = i;
        }
      }
      if (drop < 0) break;  // no subset is solvable: keep the current status
      // Keep the order of the remaining views (stable results).
      for (int i = drop; i + 1 < n; ++i) obs_[static_cast<size_t>(i)] = obs_[static_cast<size_t>(i + 1)];
      --n;
      st = solve(n, -1, &X);
    }
  }
  out.status = st;
  uint64_t mask = 0;
  for (int i = 0; i < n; ++i) mask |= uint64_t{1} << obs_[i].view;
  out.view_mask = mask;  // for a failure: the views that were considered
  out.views_used = n;
  if (st != TriStatus::ok) return out;
  double err = 0, conf = 0;
  for (int i = 0; i < n; ++i) {
    err += reprojection_error(obs_[i].view, X, obs_[i].u, obs_[i].v);
    conf += obs_[i].conf;
  }
  out.X = X;
  out.reproj_error_px = err / n;
  out.confidence = conf / n;
  return out;
}

void Triangulator::run(const double* keypoints, int num_keypoints, TriPoint* out) {
  const std::ptrdiff_t stride = static_cast<std::ptrdiff_t>(num_keypoints) * 3;
  for (int k = 0; k < num_keypoints; ++k) out[k] = triangulate_keypoint(keypoints + 3 * k, stride);
}

}  // namespace mvfit
