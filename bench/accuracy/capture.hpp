// Synthetic multi-view captures: two camera rigs modelled on the paper's data
// sets, and a detector model that turns ground-truth keypoints into what an
// OpenPose-like detector reports (noise, occlusion-dependent confidence, image
// bounds, gross outliers, left/right swaps).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/camera/rig.hpp"
#include "core/layout/layout.hpp"
#include "core/model/model.hpp"

namespace bench {

struct RigSpec {
  std::string name;   // "HumanEva-like (3 cams)"
  std::string key;    // "he3"
  mvfit::Rig rig;
};

// 3 cameras, 1000x1000 px, f ~ 1100 px, 3-4 m away (HumanEva-I-like) and
// 4 cameras in the corners of a room, 1920x1080 px, f ~ 1500 px, 4.5-5 m away
// (Human3.6M-like); both with OpenCV radial + tangential lens distortion.
RigSpec humaneva_like_rig();
RigSpec h36m_like_rig();

// Left/right keypoint pairs of a layout by name ("LKnee" <-> "RKnee"): what a
// left/right confusion swaps.
std::vector<std::pair<int, int>> lr_pairs(const mvfit::Layout& l);

struct DetectorSpec {
  double noise_px = 2.0;       // Gaussian sigma on visible keypoints
  double outlier_rate = 0.0;   // share of detected keypoints moved 30-150 px, high confidence
  double swap_rate = 0.0;      // share of frames where one view swaps left and right
  std::string label() const;   // "sigma 2 px, 3 % outliers, 5 % swaps"
};

// Portable deterministic random numbers (splitmix64 + Box-Muller).
class Rng {
 public:
  explicit Rng(uint64_t seed) : s_(seed) {}
  double uniform(double lo = 0, double hi = 1);
  double gauss();
 private:
  uint64_t s_;
};

// Per-camera depth buffer of the posed mesh (a z-buffer at half resolution) and
// the detector model on top of it.
class Detector {
 public:
  // lr_pairs: (left, right) keypoint index pairs swapped by a left/right confusion.
  Detector(const mvfit::Rig& rig, const mvfit::Model& model,
           std::vector<std::pair<int, int>> lr_pairs);

  // vertices: the posed mesh (N x 3, world); keypoints: K x 3 ground truth.
  // Returns [view][keypoint][x, y, c]; undetected keypoints are (0, 0, 0).
  // Also reports how many keypoint observations were occluded / outliers / swapped.
  struct Stats { long observed = 0, occluded = 0, outside = 0, outliers = 0, swapped_views = 0; };
  std::vector<double> detect(const mvfit::MatX3& vertices, const mvfit::MatX3& keypoints,
                             const DetectorSpec& spec, Rng& rng, Stats* stats);

 private:
  void rasterize(int view, const mvfit::MatX3& vertices);
  double depth_at(int view, double u, double v) const;  // +inf where no surface

  const mvfit::Rig& rig_;
  const mvfit::Model& model_;
  std::vector<std::pair<int, int>> lr_;
  std::vector<std::vector<float>> zbuf_;  // per view, (w/2) x (h/2)
  std::vector<int> zw_, zh_;
  std::vector<double> px_, pz_;           // projected vertices of the current view
  std::vector<unsigned char> pok_;
};

}  // namespace bench
