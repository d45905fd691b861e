// Confidence-weighted DLT triangulation (paper Eq. 1) with an optional robust
// mode that drops the worst view while its reprojection error is too large.
//
// Triangulator owns a copy of the cameras and a fixed workspace: after
// construction, triangulate_keypoint() and run() never allocate. One thread at a
// time per Triangulator; make one per thread.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/camera/rig.hpp"

namespace mvfit {

struct TriangulateOptions {
  int min_views = 2;               // >= 2
  double min_confidence = 0.05;    // views below do not contribute
  bool weighted = true;            // false: every contributing view has weight 1
  bool robust = true;              // drop the worst view while it exceeds the threshold
  double robust_threshold_px = 15.0;
  double min_ray_angle_deg = 1.0;  // below, in every pair of views: degenerate

  // Throws Error(inval) naming the bad field.
  void validate() const;
};

enum class TriStatus : int {
  ok = 0,
  missing = 1,        // fewer than min_views usable views
  degenerate = 2,     // rays (near) parallel / coincident, or point at infinity
  behind_camera = 3,  // solution not in front of every used camera
  inconsistent = 4,   // robust: even min_views views disagree beyond the threshold
};

struct TriPoint {
  Eigen::Vector3d X;        // metres; NaN unless status == ok
  double confidence = 0;    // mean confidence of used views; 0 unless ok
  double reproj_error_px;   // mean over used views; NaN unless ok
  uint64_t view_mask = 0;   // bit v: view v used
  int views_used = 0;
  TriStatus status = TriStatus::missing;
};

class Triangulator {
 public:
  static constexpr int kMaxViews = 64;

  // Errc::inval if the rig is empty or has more than kMaxViews cameras, or if
  // the options are invalid.
  explicit Triangulator(const Rig& rig, const TriangulateOptions& options = {});

  void set_options(const TriangulateOptions& options);  // validates
  const TriangulateOptions& options() const { return opts_; }
  int num_views() const { return static_cast<int>(cams_.size()); }
  const Camera& camera(int v) const { return cams_[static_cast<size_t>(v)]; }

  // One keypoint: obs + v * view_stride points at (x, y, confidence) of view v
  // (pixels) for v in 0..num_views()-1. Non-finite or <= 0 confidences and
  // non-finite coordinates are absent views. No allocation.
  TriPoint triangulate_keypoint(const double* obs, std::ptrdiff_t view_stride);

  // A frame laid out [view][keypoint][x, y, c]; out has num_keypoints entries.
  void run(const double* keypoints, int num_keypoints, TriPoint* out);

  // Pixel distance between the projection of X into view v and (u, v_px); +inf
  // if X is not in front of the camera.
  double reprojection_error(int view, const Eigen::Vector3d& X, double u, double v_px) const;

 private:
  struct ViewObs {
    double u, v, conf, weight;
    Eigen::Vector2d xn;  // undistorted normalized
    Eigen::Vector3d ray; // unit ray direction in world frame
    Eigen::Matrix4d M;   // this view's rows' contribution to A^T A
    int view;
  };
  // Solves with the first n entries of obs_, leaving out entry `skip` (-1:
  // none); returns the status and fills X.
  TriStatus solve(int n, int skip, Eigen::Vector3d* X) const;
  // Largest reprojection error over the first n entries except `skip`.
  double worst_error(int n, int skip, const Eigen::Vector3d& X, int* worst) const;

  std::vector<Camera> cams_;
  std::vector<Eigen::Matrix<double, 3, 4>> P_;
  TriangulateOptions opts_;
  double min_sin_angle_ = 0;
  std::array<ViewObs, kMaxViews> obs_;
};

}  // namespace mvfit
