// mvfit::Layout: a 2D keypoint layout (design.md section 3) - the keypoint names,
// the skeleton edges whose unit directions stage 1 compares (parent -> child,
// forming a forest), a fitting weight per keypoint, and where each keypoint sits
// on the body model: a model joint (SMPL's numbering for the body joints 0..21,
// which SMPL-H and SMPL-X share), a named landmark vertex, or a blend (an affine
// combination of joints and/or landmarks).
//
// A Layout is a plain value, immutable once validated; share it freely between
// threads. It knows nothing of a particular model: resolve() (resolve.hpp) binds
// it to one.
#pragma once

#include <array>
#include <string>
#include <utility>
#include <vector>

namespace mvfit {

// One term of an attachment: coef * (model joint `joint`) or coef * (landmark
// vertex named `landmark`). Exactly one of joint >= 0 / !landmark.empty() holds.
// A joint term may carry an offset o (metres) in the frame of joint `frame`
// (-1: the term's own joint): the point p_joint + Q_frame o, where Q_frame is the
// posed world rotation of that joint, so the point moves and turns with the
// bone. This is how a detector's point that is no model joint (a hip marked on
// the side of the thigh) is placed on the body (docs/layouts.md).
struct AttachTerm {
  int joint = -1;           // model joint index (0..J-1 of the model it is bound to), or -1
  std::string landmark;     // landmark name (e.g. "left_big_toe"), or empty
  double coef = 1.0;        // blend coefficient; the terms of a keypoint sum to 1
  std::array<double, 3> offset{0.0, 0.0, 0.0};  // joint terms only
  int frame = -1;           // joint whose rotation carries the offset; -1 = `joint`

  bool has_offset() const { return offset[0] != 0.0 || offset[1] != 0.0 || offset[2] != 0.0; }
  int frame_joint() const { return frame >= 0 ? frame : joint; }
};

// Where a keypoint sits on the model. One term = a joint or a landmark; several
// terms = a blend. Coefficients sum to 1 (affine), so a blend moves rigidly
// with the body.
struct Attachment {
  std::vector<AttachTerm> terms;

  static Attachment joint(int j) { return Attachment{{AttachTerm{j, {}, 1.0}}}; }
  static Attachment landmark(std::string name) {
    return Attachment{{AttachTerm{-1, std::move(name), 1.0}}};
  }
  // Joint j plus an offset in the frame of joint `frame` (-1: j's own).
  static Attachment joint_offset(int j, std::array<double, 3> offset, int frame = -1) {
    return Attachment{{AttachTerm{j, {}, 1.0, offset, frame}}};
  }
};

// Which part of the body a keypoint belongs to. The fit uses body keypoints in
// its body stages and hand keypoints in a hand stage of their own (fitting.md),
// and reports errors per part.
enum class KeypointPart : int { body = 0, left_hand = 1, right_hand = 2, face = 3 };

struct Edge {
  int parent = -1;
  int child = -1;
};

struct Layout {
  std::string name;
  std::vector<std::string> keypoints;   // K names
  std::vector<Edge> edges;              // skeleton, parent -> child, a forest
  std::vector<double> weights;          // K fitting weights (>= 0)
  std::vector<Attachment> attachments;  // K
  std::vector<KeypointPart> parts;      // K, or empty: every keypoint is a body keypoint

  int size() const { return static_cast<int>(keypoints.size()); }
  KeypointPart part(int k) const {
    return k >= 0 && k < static_cast<int>(parts.size()) ? parts[k] : KeypointPart::body;
  }
  // Index of a keypoint by exact name, or -1.
  int find(const std::string& keypoint_name) const;
};

// The landmark names with known SMPL-topology (6890-vertex) vertex ids, in the
// order of design.md section 3 plus head_top (see smpl_landmark_vertex).
const std::vector<std::string>& standard_landmark_names();

// smplx's vertex id of a standard landmark on SMPL topology (nose 332, ...,
// head_top 411 - mvfit's choice, smplx has none), or -1 for other names.
int smpl_landmark_vertex(const std::string& landmark_name);
// The same for SMPL-X topology (10475 vertices; smplx's 'smplx' vertex ids), or -1.
int smplx_landmark_vertex(const std::string& landmark_name);

// Checks every invariant and throws mvfit::Error on the first breach, naming
// the keypoint/edge: Errc::inval (empty layout, sizes disagree, empty or
// duplicate name, edge index out of range, self edge, joint index outside
// 0..kMaxJoints-1 (the model's own count is checked by resolve()), a term with
// both or neither of joint/landmark, weight negative/NaN,
// coefficient NaN, coefficients not summing to 1 - negative ones are allowed,
// the combination is affine - a keypoint with no terms, an offset that is not
// finite or on a landmark term, an offset frame outside -1..kMaxJoints-1); Errc::tree (a
// keypoint with two parents, which includes duplicate edges, or a cycle: the
// edges must form a forest); parts neither empty nor K long -> Errc::inval.
void validate(const Layout& layout);

// Built-in layouts, by name, case-insensitive: "BODY_25", "BODY_25B",
// "COCO_17", "HALPE_26" and the whole-body "BODY_25_HANDS_FACE" (137),
// "COCO_WHOLEBODY_133", "HALPE_136". Unknown -> Errc::notfound, the message lists the names.
Layout builtin_layout(const std::string& name);
const std::vector<std::string>& builtin_layout_names();

}  // namespace mvfit
