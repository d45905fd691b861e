// Per-point shift vectors (the paper's section 3, docs/offsets.md): for each
// reported point, an offset in the frame of the joint it rides on, so it moves
// and rotates with the bone. Learned as the mean (or median) of
// R_c^T (truth - fitted) over frames with ground truth, R_c the world rotation
// of the carrier joint's frame; applied as fitted + R_c offset. Offsets change
// the reported points only, never the fit.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "core/model/model.hpp"
#include "core/offsets/joint_map.hpp"
#include "core/offsets/point_ref.hpp"

namespace mvfit::offsets {

struct Offset {
  PointRef point;
  int frame_joint = 0;                            // SMPL joint (0..23; the model's of that name and index) whose frame `offset` is in
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  // metres, that frame's axes
  int64_t samples = 0;                            // frames it was learned from
  double rms_before = 0, rms_after = 0;           // metres: |truth - fitted| without / with it
};

struct Offsets {
  std::string layout;  // the layout keypoint entries belong to ("" if there are none)
  std::string model;   // the model it was learned on (informational)
  std::string note;    // provenance (free text)
  std::vector<Offset> entries;
};

// Distinct points, frame joints in 0..23, finite offsets and statistics,
// samples >= 0, a layout name when a keypoint is named. Errc::inval /
// nonfinite naming the entry.
void validate(const Offsets& offsets);

// World rotation of each joint's frame for a pose (3J axis-angle values):
// R_0 = R(pose_0), R_j = R_parent(j) R(pose_j). Errc::nonfinite for a NaN pose.
void joint_frames(const Model& model, const double* pose, std::vector<Eigen::Matrix3d>& out);

// Fitted frames paired with ground truth (row-major, NaN = missing).
struct Samples {
  int64_t num_frames = 0;
  int num_points = 0;             // J + K
  const double* poses = nullptr;  // num_frames x 3J
  const double* points = nullptr; // num_frames x num_points x 3
  int num_truth = 0;              // J
  const double* truth = nullptr;  // num_frames x J x 3
};

struct LearnOptions {
  bool median = false;       // component-wise median instead of the mean
  int64_t min_samples = 1;   // fewer samples: the entry's offset stays zero
  std::string note;
};

// Learns one offset per single-point map entry. Errc::inval (map without a
// single-point entry, num_points != J + the layout's K, bad options),
// notfound (bind_map()), nonfinite (a non-finite pose, or Inf anywhere), nodata (no
// frame has a fitted point together with its ground truth).
Offsets learn(const Model& model, const Layout* layout, const JointMap& map,
              const std::vector<std::string>& truth_joints, const Samples& samples, const LearnOptions& options);

// out = in + R_c offset for every entry's point (rows J + K; NaN rows stay
// NaN; rows without an entry are copied). in and out may be the same buffer.
// Errc::inval when keypoint entries need a layout that is absent or has
// another name, num_points is not J + K, or a frame joint the model does not
// have as SMPL does (name and index); notfound for a keypoint the
// layout lacks; nonfinite for a non-finite pose.
void apply(const Offsets& offsets, const Model& model, const Layout* layout, const double* pose,
           const double* in, double* out, int num_points);

}  // namespace mvfit::offsets
