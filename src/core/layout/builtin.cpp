// The built-in body layouts: OpenPose BODY_25 and BODY_25B, COCO-17, HALPE-26
// (the whole-body ones, which extend three of them, are in builtin_whole.cpp).
//
// Joint indices are SMPL's: 0 pelvis, 1 L hip, 2 R hip, 4/5 knees, 7/8 ankles,
// 12 neck, 15 head, 16/17 shoulders, 18/19 elbows, 20/21 wrists.
// Weights (docs/layouts.md explains each): 1 where the detector's point and the
// model's point are the same anatomical spot; lower where they are not:
//  - hips and mid-hip: 1 since their offset (kHip) puts the layout's point
//    where detectors mark the hip (0.5 before, when it sat at the joint;
//    bench_shelf's sweep, docs/layouts.md).
//  - BODY_25/HALPE neck (0.7): the midpoint of the layout's shoulder points,
//    as a COCO-trained detector derives it; its own error adds to theirs.
//  - upper neck / head top (0.7): MPII-style annotations with more spread.
#include <algorithm>
#include <cctype>

#include "core/common/error.hpp"
#include "core/layout/builtin_parts.hpp"
#include "core/layout/layout.hpp"

namespace mvfit {

namespace {

enum J : int {
  pelvis = 0, l_hip = 1, r_hip = 2, l_knee = 4, r_knee = 5, l_ankle = 7, r_ankle = 8,
  spine3 = 9, neck = 12, l_collar = 13, r_collar = 14, head = 15, l_shoulder = 16,
  r_shoulder = 17, l_elbow = 18, r_elbow = 19, l_wrist = 20, r_wrist = 21,
};

// Where a 2D detector puts its keypoints on the default body, relative to the
// model's joints: offsets in the frame of a joint (x = the person's left, y =
// up, z = forward at rest). Left-side values; the right side mirrors x.
// Shoulders and necks: the median of (triangulated detection - fitted keypoint)
// over Shelf actor 0 and the Pose2Sim demo. Hips: the offset that brings the
// fitted joints nearest Shelf's 3D annotations on actor 0's first 150 frames
// (bench_shelf's sweep; docs/layouts.md): the detectors' hips sit ~5 cm above
// the hip joints, which a median against the fit cannot see (the fit moves its
// hips onto the detections whatever the offset).
constexpr double kHip[3] = {0.0, 0.05, -0.01};        // pelvis frame: above the hip joint
constexpr double kShoulder[3] = {0.0, 0.025, -0.005}; // collar frame: the top of the shoulder
// Elbows and knees get none: their medians (1-2 cm along the bone) are what the fit
// leaves where the body's proportions do not match the person's, not where the
// detector marks the joint (against Shelf's 3D annotations such offsets made the
// elbows and knees worse: docs/layouts.md).
// BODY_25B upper neck: 4.8 cm below and 1.1 cm behind the neck/head midpoint.
constexpr double kUpperNeck[3] = {0.0, -0.048, -0.011};  // spine3 frame

// joint + offset (left-side values, mirrored for the right) in frame `frame`.
AttachTerm at(int joint, const double (&o)[3], int frame, bool left, double coef = 1.0) {
  const double s = left ? 1.0 : -1.0;
  return AttachTerm{joint, {}, coef, {s * o[0], o[1], o[2]}, frame};
}

struct Def {
  const char* name;
  Attachment at;
  double weight;
};

Def jt(const char* n, int j, double w = 1.0) { return {n, Attachment::joint(j), w}; }
Def lm(const char* n, const char* landmark, double w = 1.0) {
  return {n, Attachment::landmark(landmark), w};
}
Def blend(const char* n, std::vector<AttachTerm> terms, double w) { return {n, {std::move(terms)}, w}; }

// A COCO-trained detector's neck is by definition the midpoint of its two
// shoulders (OpenPose's training data derives it so), so the layout's neck is
// the midpoint of the layout's own shoulder points, offsets included.
std::vector<AttachTerm> shoulder_neck() {
  return {at(l_shoulder, kShoulder, l_collar, true, 0.5), at(r_shoulder, kShoulder, r_collar, false, 0.5)};
}

AttachTerm hip_point(int joint, double coef = 1.0) { return at(joint, kHip, pelvis, joint == l_hip, coef); }
Def hip(const char* n, int joint) { return {n, Attachment{{hip_point(joint)}}, 1.0}; }
Def shoulder(const char* n, int joint) {
  const bool left = joint == l_shoulder;
  return {n, Attachment{{at(joint, kShoulder, left ? l_collar : r_collar, left)}}, 1.0};
}

// A detector's mid-hip is the midpoint of its two hips (OpenPose's BODY_25
// MidHip, Halpe's Hip), not SMPL's pelvis joint, which sits ~9 cm above the
// hip joints: the midpoint of the model's hip points.
Def mid_hip(const char* n) { return {n, Attachment{{hip_point(l_hip, 0.5), hip_point(r_hip, 0.5)}}, 1.0}; }

Layout make(const char* name, const std::vector<Def>& defs,
            const std::vector<std::pair<int, int>>& edges) {
  Layout l;
  l.name = name;
  for (const Def& d : defs) {
    l.keypoints.emplace_back(d.name);
    l.attachments.push_back(d.at);
    l.weights.push_back(d.weight);
  }
  for (auto [p, c] : edges) l.edges.push_back({p, c});
  validate(l);
  return l;
}

}  // namespace

namespace layout_detail {

Layout body25() {
  // design.md section 3 map [24,12,17,19,21,16,18,20,0,2,5,8,1,4,7,25..34], with
  // the neck and mid-hip as the detectors define them (see the top of this file).
  return make("BODY_25",
              {lm("Nose", "nose"), blend("Neck", shoulder_neck(), 0.7),
               shoulder("RShoulder", r_shoulder), jt("RElbow", r_elbow), jt("RWrist", r_wrist),
               shoulder("LShoulder", l_shoulder), jt("LElbow", l_elbow), jt("LWrist", l_wrist),
               mid_hip("MidHip"), hip("RHip", r_hip), jt("RKnee", r_knee),
               jt("RAnkle", r_ankle), hip("LHip", l_hip), jt("LKnee", l_knee),
               jt("LAnkle", l_ankle), lm("REye", "right_eye"), lm("LEye", "left_eye"),
               lm("REar", "right_ear"), lm("LEar", "left_ear"), lm("LBigToe", "left_big_toe"),
               lm("LSmallToe", "left_small_toe"), lm("LHeel", "left_heel"),
               lm("RBigToe", "right_big_toe"), lm("RSmallToe", "right_small_toe"),
               lm("RHeel", "right_heel")},
              {{1, 8}, {8, 9}, {9, 10}, {10, 11}, {11, 22}, {22, 23}, {11, 24},
               {8, 12}, {12, 13}, {13, 14}, {14, 19}, {19, 20}, {14, 21},
               {1, 2}, {2, 3}, {3, 4}, {1, 5}, {5, 6}, {6, 7},
               {1, 0}, {0, 15}, {15, 17}, {0, 16}, {16, 18}});
}

}  // namespace layout_detail

namespace {

Layout body25b() {
  // Order of ../shared/data/pose2sim-demo/README.md (OpenPose's BODY_25B).
  // No mid-hip: the trunk bones run from the upper neck to each hip.
  return make("BODY_25B",
              {lm("Nose", "nose"), lm("LEye", "left_eye"), lm("REye", "right_eye"),
               lm("LEar", "left_ear"), lm("REar", "right_ear"), shoulder("LShoulder", l_shoulder),
               shoulder("RShoulder", r_shoulder), jt("LElbow", l_elbow), jt("RElbow", r_elbow),
               jt("LWrist", l_wrist), jt("RWrist", r_wrist), hip("LHip", l_hip),
               hip("RHip", r_hip), jt("LKnee", l_knee), jt("RKnee", r_knee),
               jt("LAnkle", l_ankle), jt("RAnkle", r_ankle),
               // upper neck: the top of the neck, halfway from SMPL's neck to head joint
               blend("UpperNeck", {at(neck, kUpperNeck, spine3, true, 0.5), at(head, kUpperNeck, spine3, true, 0.5)}, 0.7),
               lm("HeadTop", "head_top", 0.7), lm("LBigToe", "left_big_toe"),
               lm("LSmallToe", "left_small_toe"), lm("LHeel", "left_heel"),
               lm("RBigToe", "right_big_toe"), lm("RSmallToe", "right_small_toe"),
               lm("RHeel", "right_heel")},
              {{17, 11}, {11, 13}, {13, 15}, {15, 19}, {19, 20}, {15, 21},
               {17, 12}, {12, 14}, {14, 16}, {16, 22}, {22, 23}, {16, 24},
               {17, 5}, {5, 7}, {7, 9}, {17, 6}, {6, 8}, {8, 10},
               {17, 18}, {17, 0}, {0, 1}, {1, 3}, {0, 2}, {2, 4}});
}

}  // namespace

namespace layout_detail {

Layout coco17() {
  // COCO has no neck, mid-hip or feet; the trunk is hung from the left hip.
  return make("COCO_17",
              {lm("nose", "nose"), lm("left_eye", "left_eye"), lm("right_eye", "right_eye"),
               lm("left_ear", "left_ear"), lm("right_ear", "right_ear"),
               shoulder("left_shoulder", l_shoulder), shoulder("right_shoulder", r_shoulder),
               jt("left_elbow", l_elbow), jt("right_elbow", r_elbow),
               jt("left_wrist", l_wrist), jt("right_wrist", r_wrist),
               hip("left_hip", l_hip), hip("right_hip", r_hip),
               jt("left_knee", l_knee), jt("right_knee", r_knee), jt("left_ankle", l_ankle),
               jt("right_ankle", r_ankle)},
              {{11, 12}, {11, 5}, {12, 6}, {11, 13}, {13, 15}, {12, 14}, {14, 16},
               {5, 7}, {7, 9}, {6, 8}, {8, 10}, {5, 0}, {0, 1}, {1, 3}, {0, 2}, {2, 4}});
}

Layout halpe26() {
  // AlphaPose / Halpe-FullBody body part: COCO-17 + head top, neck, mid-hip, feet.
  return make("HALPE_26",
              {lm("Nose", "nose"), lm("LEye", "left_eye"), lm("REye", "right_eye"),
               lm("LEar", "left_ear"), lm("REar", "right_ear"), shoulder("LShoulder", l_shoulder),
               shoulder("RShoulder", r_shoulder), jt("LElbow", l_elbow), jt("RElbow", r_elbow),
               jt("LWrist", l_wrist), jt("RWrist", r_wrist), hip("LHip", l_hip),
               hip("RHip", r_hip), jt("LKnee", l_knee), jt("RKnee", r_knee),
               jt("LAnkle", l_ankle), jt("RAnkle", r_ankle), lm("Head", "head_top", 0.7),
               blend("Neck", shoulder_neck(), 0.7), mid_hip("Hip"),
               lm("LBigToe", "left_big_toe"), lm("RBigToe", "right_big_toe"),
               lm("LSmallToe", "left_small_toe"), lm("RSmallToe", "right_small_toe"),
               lm("LHeel", "left_heel"), lm("RHeel", "right_heel")},
              {{19, 11}, {11, 13}, {13, 15}, {15, 20}, {20, 22}, {15, 24},
               {19, 12}, {12, 14}, {14, 16}, {16, 21}, {21, 23}, {16, 25},
               {19, 18}, {18, 5}, {5, 7}, {7, 9}, {18, 6}, {6, 8}, {8, 10},
               {18, 17}, {18, 0}, {0, 1}, {1, 3}, {0, 2}, {2, 4}});
}

}  // namespace layout_detail

namespace {

std::string upper(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::toupper(c)); });
  return s;
}

}  // namespace

const std::vector<std::string>& builtin_layout_names() {
  static const std::vector<std::string> names = {"BODY_25",  "BODY_25B",          "COCO_17",
                                                 "HALPE_26", "BODY_25_HANDS_FACE", "COCO_WHOLEBODY_133",
                                                 "HALPE_136"};
  return names;
}

Layout builtin_layout(const std::string& name) {
  const std::string u = upper(name);
  using namespace layout_detail;
  if (u == "BODY_25") return body25();
  if (u == "BODY_25B") return body25b();
  if (u == "COCO_17") return coco17();
  if (u == "HALPE_26") return halpe26();
  if (u == "BODY_25_HANDS_FACE") return body25_hands_face();
  if (u == "COCO_WHOLEBODY_133") return coco_wholebody133();
  if (u == "HALPE_136") return halpe136();
  std::string list;
  for (const auto& n : builtin_layout_names()) list += (list.empty() ? "" : ", ") + n;
  fail(Errc::notfound, "unknown layout '" + name + "' (built-in layouts: " + list + ")");
}

}  // namespace mvfit
