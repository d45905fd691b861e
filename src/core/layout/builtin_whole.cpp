// The whole-body layouts: a body layout (builtin.cpp) plus 21 keypoints per hand
// and a face (docs/layouts.md has the tables).
//
// Hand and face points are attached by name, so one layout fits every model:
//  - a hand's 21 points (OpenPose / COCO-WholeBody / Halpe order: root, then
//    thumb, index, middle, ring, pinky, four points each from the knuckle out)
//    name the model's joints of SMPL-H / SMPL-X / MANO naming (left_wrist,
//    left_thumb1..3, left_index1..3, ...) and the fingertip landmarks
//    (left_thumb_tip, ...). resolve() attaches a landmark name that is one of
//    the model's joint names to that joint; on a model without finger joints
//    (the 24-joint default body) the finger points are unattached.
//  - face points name landmarks face_0..face_67 (the iBUG-68 numbering every
//    68-point detector uses; OpenPose adds face_68 / face_69, its pupils). No
//    standard vertex ids exist for them: a model file names them in its
//    landmark table, else they are unattached.
// Weights: hands 1 (they are fitted in their own stage, with the body held:
// fitting.md); the face 0.3, because 68 points of a few pixels' noise each
// would otherwise outweigh the body's handful on the head's orientation.
#include <string>

#include "core/layout/builtin_parts.hpp"

namespace mvfit::layout_detail {

namespace {

constexpr double kFaceWeight = 0.3;

void add(Layout& l, const std::string& name, Attachment at, double w, KeypointPart part) {
  if (l.parts.empty()) l.parts.assign(l.keypoints.size(), KeypointPart::body);
  l.keypoints.push_back(name);
  l.attachments.push_back(std::move(at));
  l.weights.push_back(w);
  l.parts.push_back(part);
}

// 21 points of one hand, named as MMPose names COCO-WholeBody's
// (left_hand_root, left_thumb1..4, left_forefinger1..4, ...).
void add_hand(Layout& l, bool left) {
  const std::string side = left ? "left_" : "right_";
  const KeypointPart part = left ? KeypointPart::left_hand : KeypointPart::right_hand;
  const int root = l.size();
  add(l, side + "hand_root", Attachment::landmark(side + "wrist"), 1.0, part);
  struct Finger {
    const char* detector;  // MMPose's name
    const char* model;     // SMPL-H / MANO joint name stem
  };
  const Finger fingers[] = {{"thumb", "thumb"}, {"forefinger", "index"}, {"middle_finger", "middle"},
                            {"ring_finger", "ring"}, {"pinky_finger", "pinky"}};
  for (const Finger& f : fingers) {
    int parent = root;
    for (int s = 1; s <= 4; ++s) {
      const std::string target = side + f.model + (s < 4 ? std::to_string(s) : std::string("_tip"));
      add(l, side + f.detector + std::to_string(s), Attachment::landmark(target), 1.0, part);
      l.edges.push_back({parent, l.size() - 1});
      parent = l.size() - 1;
    }
  }
}

// n face points (68, or 70 with OpenPose's pupils), no edges: stage 1's bone
// directions are the body's.
void add_face(Layout& l, int n, const char* prefix) {
  for (int i = 0; i < n; ++i)
    add(l, prefix + std::to_string(i), Attachment::landmark("face_" + std::to_string(i)), kFaceWeight,
        KeypointPart::face);
}

// A foot point of COCO-WholeBody (a landmark of the body layouts), hung from its ankle.
void add_foot(Layout& l, const char* name, int ankle) {
  add(l, name, Attachment::landmark(name), 1.0, KeypointPart::body);
  l.edges.push_back({ankle, l.size() - 1});
}

Layout done(Layout l, const char* name) {
  l.name = name;
  validate(l);
  return l;
}

}  // namespace

Layout body25_hands_face() {
  // OpenPose's pose_keypoints_2d, hand_left_keypoints_2d, hand_right_keypoints_2d,
  // face_keypoints_2d, concatenated in that order (io/keypoints does so).
  Layout l = body25();
  add_hand(l, true);
  add_hand(l, false);
  add_face(l, 70, "face-");
  return done(std::move(l), "BODY_25_HANDS_FACE");
}

Layout coco_wholebody133() {
  // COCO-WholeBody as MMPose / RTMPose output it: 17 body, 6 feet, 68 face, hands.
  Layout l = coco17();
  add_foot(l, "left_big_toe", 15);
  add_foot(l, "left_small_toe", 15);
  add_foot(l, "left_heel", 15);
  add_foot(l, "right_big_toe", 16);
  add_foot(l, "right_small_toe", 16);
  add_foot(l, "right_heel", 16);
  add_face(l, 68, "face-");
  add_hand(l, true);
  add_hand(l, false);
  return done(std::move(l), "COCO_WHOLEBODY_133");
}

Layout halpe136() {
  // Halpe-FullBody: HALPE_26, 68 face, hands (AlphaPose / MMPose order).
  Layout l = halpe26();
  add_face(l, 68, "face-");
  add_hand(l, true);
  add_hand(l, false);
  return done(std::move(l), "HALPE_136");
}

}  // namespace mvfit::layout_detail
