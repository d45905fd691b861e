// Shelf (../shared/data/shelf/README.md) read through the public C API, with
// the benchmark's oracle assignment: in each view, the detection whose
// keypoints best match the actor's projected ground truth (the per-actor rows;
// the multi-person rows, multi.hpp, associate every detection themselves).
#pragma once

#include <string>
#include <vector>

#include "capi.hpp"

namespace shelf {

constexpr int kShelfJoints = 15;
// BODY_25 keypoint for each of Shelf's 12 limb joints (ground_truth.json order).
constexpr int kBody25OfShelf[12] = {11, 10, 9, 12, 13, 14, 4, 3, 2, 5, 6, 7};

struct OracleStats {
  long actor_frames = 0;     // (actor, frame) pairs with ground truth
  long view_slots = 0;       // actor_frames x views
  long assigned = 0;         // views given a detection
  long rejected = 0;         // views whose best detection matched too poorly
  long too_few_views = 0;    // actor frames left with < 2 views
  std::vector<double> match_px;  // median keypoint distance of each accepted match
};

struct ShelfData {
  Rig rig;
  LayoutH layout;  // BODY_25
  size_t views = 0;
  std::vector<std::string> actors;  // ground-truth person ids
  std::vector<long> frames;         // frame numbers, in order
  // [actor][frame]: the actor's detections [view][25][x, y, c] (empty: absent
  // or fewer than 2 views), and ground truth 15 x 3 (NaN: absent).
  std::vector<std::vector<std::vector<double>>> kp2d;
  std::vector<std::vector<std::vector<double>>> gt;
  std::vector<std::string> truth_joints;
  OracleStats oracle;
  // [frame]: every detection as shipped, view after view, [person][25][x, y, c],
  // and the people per view (what the multi-person association gets).
  std::vector<std::vector<double>> all_kp;
  std::vector<std::vector<size_t>> all_counts;
};

// dir: the shelf folder. Throws std::runtime_error naming the file at fault.
ShelfData load_shelf(const std::string& dir, long max_frames);

}  // namespace shelf
