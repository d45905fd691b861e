// Cross-view affinity of two detections by geometry: for the keypoints both
// detected, the distance of each to the epipolar line of the other (pixels,
// symmetric, after undistortion), truncated so one wrong keypoint cannot sink
// a match, and set to the truncation when the two rays meet behind a camera or
// far from the other keypoints' meeting points (the skeleton they would make is
// not a person). The confidence-weighted mean d gives
//   a = max(0, 1 - d / epipolar_px) x min(1, shared / full_shared):
// 1 for a perfect match, 0 beyond epipolar_px, and less for fragments sharing
// few keypoints (they join people later, by reprojection onto the 3D points).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "core/camera/camera.hpp"
#include "core/multi/frame.hpp"

namespace mvfit::multi {

struct AffinityOptions {
  double min_confidence = 0.1;  // keypoints compared
  int min_shared = 4;           // fewer shared keypoints: affinity 0 (not comparable)
  int full_shared = 6;          // shared keypoints for full weight
  double epipolar_px = 30;      // mean epipolar distance at which the affinity reaches 0
  double max_extent_m = 1.3;    // a two-view point this far from the pair's median point is implausible

  void validate() const;  // Errc::inval naming the bad field
};

class Affinity {
 public:
  explicit Affinity(const std::vector<Camera>& cameras);

  // S (total x total, symmetric, zero diagonal and within views) for a frame
  // whose views are the cameras'. Throws Errc::inval on a view count mismatch.
  Eigen::MatrixXd compute(const Frame2D& frame, const AffinityOptions& o);

  // Number of keypoints of detection d (of the last compute) above min_confidence.
  int keypoints_of(int d) const { return count_[static_cast<size_t>(d)]; }

 private:
  double pair(int va, int da, int vb, int db, const AffinityOptions& o, int k) const;

  std::vector<Camera> cams_;
  std::vector<Eigen::Matrix3d> E_;       // [a * V + b]: x_b^T E x_a = 0 (normalized coordinates)
  std::vector<double> focal_;            // pixels per normalized unit, per view
  std::vector<Eigen::Vector3d> centre_;  // camera centres (world)
  // Per detection and keypoint of the frame being computed: normalized
  // homogeneous point, world ray, confidence (0: absent).
  std::vector<Eigen::Vector3d> xn_, ray_;
  std::vector<double> conf_;
  std::vector<int> count_;
  mutable std::vector<Eigen::Vector3d> mid_;  // pair workspace
  mutable std::vector<double> dist_, w_, coord_[3];
  mutable std::vector<char> ok_;
  mutable std::vector<int> shared_;
};

}  // namespace mvfit::multi
