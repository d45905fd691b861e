#include "core/offsets/joint_map.hpp"

#include <algorithm>
#include <cctype>
#include <set>

#include "core/common/error.hpp"
#include "core/layout/layout.hpp"

namespace mvfit::offsets {

namespace {

std::string entry_name(const JointMap& m, size_t i) {
  return "joint map '" + m.name + "' entry " + std::to_string(i) +
         (m.entries[i].truth.empty() ? "" : " (" + m.entries[i].truth + ")");
}

MapEntry one(const std::string& truth, const std::string& point) { return {truth, {parse_point(point, truth)}}; }

// Shelf's 15 joints (ground_truth.json order): the SMPL joint and the BODY_25
// point standing for each. The neck is Shelf's "bottom of head", nearest SMPL's
// neck joint; the top of the head has no SMPL joint and no BODY_25 keypoint: the
// head joint stands for it (an offset fixes it). The pelvis (last) is special.
struct ShelfJoint {
  const char* truth;
  const char* joint;
  const char* body25;
};
constexpr ShelfJoint kShelf[14] = {
    {"right_ankle", "right_ankle", "keypoint:RAnkle"},       {"right_knee", "right_knee", "keypoint:RKnee"},
    {"right_hip", "right_hip", "keypoint:RHip"},             {"left_hip", "left_hip", "keypoint:LHip"},
    {"left_knee", "left_knee", "keypoint:LKnee"},            {"left_ankle", "left_ankle", "keypoint:LAnkle"},
    {"right_wrist", "right_wrist", "keypoint:RWrist"},       {"right_elbow", "right_elbow", "keypoint:RElbow"},
    {"right_shoulder", "right_shoulder", "keypoint:RShoulder"}, {"left_shoulder", "left_shoulder", "keypoint:LShoulder"},
    {"left_elbow", "left_elbow", "keypoint:LElbow"},         {"left_wrist", "left_wrist", "keypoint:LWrist"},
    {"bottom_head", "neck", "keypoint:Neck"},                {"top_head", "head", "joint:head"}};

enum class Pelvis { hip_midpoint, joint, mid_hip_keypoint };

JointMap shelf(const char* name, bool body25, Pelvis pelvis) {
  JointMap m{name, {}};
  for (const ShelfJoint& j : kShelf) m.entries.push_back(one(j.truth, body25 ? j.body25 : std::string("joint:") + j.joint));
  if (pelvis == Pelvis::hip_midpoint)
    m.entries.push_back({"pelvis", {parse_point("joint:left_hip", "pelvis"), parse_point("joint:right_hip", "pelvis")}});
  else
    m.entries.push_back(one("pelvis", pelvis == Pelvis::joint ? "joint:pelvis" : "keypoint:MidHip"));
  return m;
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

}  // namespace

void validate(const JointMap& m) {
  if (m.entries.empty()) fail(Errc::inval, "joint map '" + m.name + "' has no entries");
  std::set<std::string> truths;
  std::set<std::string> singles;
  for (size_t i = 0; i < m.entries.size(); ++i) {
    const MapEntry& e = m.entries[i];
    if (e.truth.empty()) fail(Errc::inval, entry_name(m, i) + ": empty ground-truth joint name");
    if (!truths.insert(e.truth).second)
      fail(Errc::inval, entry_name(m, i) + ": ground-truth joint '" + e.truth + "' is mapped twice");
    if (e.points.size() != 1 && e.points.size() != 2)
      fail(Errc::inval, entry_name(m, i) + ": " + std::to_string(e.points.size()) +
                            " points (expected one, or two for a midpoint)");
    for (const PointRef& p : e.points)
      if (p.name.empty()) fail(Errc::inval, entry_name(m, i) + ": a point without a name");
    if (e.points.size() == 1 && !singles.insert(format_point(e.points[0])).second)
      fail(Errc::inval, entry_name(m, i) + ": " + format_point(e.points[0]) +
                            " already stands for another ground-truth joint (an offset belongs to one point)");
  }
}

const std::vector<std::string>& builtin_joint_map_names() {
  static const std::vector<std::string> names = {"shelf", "shelf_pelvis_joint", "shelf_body25"};
  return names;
}

JointMap builtin_joint_map(const std::string& name) {
  const std::string n = lower(name);
  if (n == "shelf") return shelf("shelf", false, Pelvis::hip_midpoint);
  if (n == "shelf_pelvis_joint") return shelf("shelf_pelvis_joint", false, Pelvis::joint);
  if (n == "shelf_body25") return shelf("shelf_body25", true, Pelvis::mid_hip_keypoint);
  fail(Errc::notfound, "unknown joint map '" + name + "' (built-in maps: " + join(builtin_joint_map_names()) + ")");
}

BoundMap bind_map(const JointMap& m, const std::vector<std::string>& truth_joints, const Layout* layout,
                  const Model* model) {
  validate(m);
  BoundMap out;
  for (size_t i = 0; i < m.entries.size(); ++i) {
    const MapEntry& e = m.entries[i];
    BoundEntry b;
    const auto it = std::find(truth_joints.begin(), truth_joints.end(), e.truth);
    if (it == truth_joints.end())
      fail(Errc::notfound, entry_name(m, i) + ": the ground truth has no joint '" + e.truth + "' (its joints: " +
                               join(truth_joints) + ")");
    b.truth = static_cast<int>(it - truth_joints.begin());
    b.a = point_row(e.points[0], layout, entry_name(m, i), model);
    if (e.points.size() == 2) b.b = point_row(e.points[1], layout, entry_name(m, i), model);
    out.push_back(b);
  }
  return out;
}

MatX3 mapped_points(const BoundMap& bound, const double* points, int num_points) {
  MatX3 out(static_cast<Eigen::Index>(bound.size()), 3);
  for (size_t i = 0; i < bound.size(); ++i) {
    const BoundEntry& b = bound[i];
    if (b.a >= num_points || b.b >= num_points)
      fail(Errc::shape, "joint map entry " + std::to_string(i) + " needs point row " +
                            std::to_string(std::max(b.a, b.b)) + ", only " + std::to_string(num_points) + " given");
    for (int c = 0; c < 3; ++c)
      out(static_cast<Eigen::Index>(i), c) =
          b.b < 0 ? points[3 * b.a + c] : 0.5 * (points[3 * b.a + c] + points[3 * b.b + c]);
  }
  return out;
}

}  // namespace mvfit::offsets
