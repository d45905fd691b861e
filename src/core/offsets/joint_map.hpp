// A joint map: which fitted point stands for each ground-truth joint
// (docs/offsets.md). An entry maps one truth joint to one reported point
// (its offset can be learned) or to the midpoint of two (scored from the two
// ends, after their offsets). Built-in maps cover Shelf's 15 joints.
#pragma once

#include <string>
#include <vector>

#include "core/model/model.hpp"
#include "core/offsets/point_ref.hpp"

namespace mvfit::offsets {

struct MapEntry {
  std::string truth;            // ground-truth joint name
  std::vector<PointRef> points;  // 1 (the point) or 2 (their midpoint)
};

struct JointMap {
  std::string name;
  std::vector<MapEntry> entries;
};

// Checks the map on its own: entries present, truth names non-empty and
// distinct, 1 or 2 points each, no truth joint nor point mapped twice as a
// single point (an offset is per point). Errc::inval naming the entry.
void validate(const JointMap& map);

// Built-in maps by name, case-insensitive: "shelf" (SMPL joints; pelvis = the
// midpoint of the hip joints, as Shelf's annotation is), "shelf_pelvis_joint"
// (the same with the model's pelvis joint), "shelf_body25" (BODY_25 keypoints
// where the layout has one). Unknown -> Errc::notfound listing the names.
JointMap builtin_joint_map(const std::string& name);
const std::vector<std::string>& builtin_joint_map_names();

// A map bound to a ground truth's joint names and a layout: rows into the
// truth joints and into the reported points (point_row).
struct BoundEntry {
  int truth = -1;
  int a = -1, b = -1;  // b = -1: a single point
};
using BoundMap = std::vector<BoundEntry>;

// Errc::notfound for a truth joint or point that does not exist (naming the
// entry and listing what exists), Errc::inval for a keypoint without a layout.
// Rows are the reported points of `model` (null: SMPL's 24 joints).
BoundMap bind_map(const JointMap& map, const std::vector<std::string>& truth_joints, const Layout* layout,
                  const Model* model = nullptr);

// The mapped points, one row per entry (NaN where an end is missing), from
// reported points (num_points x 3, joints then keypoints).
MatX3 mapped_points(const BoundMap& bound, const double* points, int num_points);

}  // namespace mvfit::offsets
