// mvfit::Layout: a 2D keypoint layout (design.md section 3) - the keypoint names,
// the skeleton edges whose unit directions stage 1 compares (parent -> child,
// forming a forest), a fitting weight per keypoint, and where each keypoint sits
// on the body model: an SMPL joint, a named landmark vertex, or a blend (an
// affine combination of joints and/or landmarks).
//
// A Layout is a plain value, immutable once validated; share it freely between
// threads. It knows nothing of a particular model: resolve() (resolve.hpp) binds
// it to one.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace mvfit {

// One term of an attachment: coef * (SMPL joint `joint`) or coef * (landmark
// vertex named `landmark`). Exactly one of joint >= 0 / !landmark.empty() holds.
struct AttachTerm {
  int joint = -1;           // SMPL joint index 0..23, or -1 for a landmark term
  std::string landmark;     // landmark name (e.g. "left_big_toe"), or empty
  double coef = 1.0;        // blend coefficient; the terms of a keypoint sum to 1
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
};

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

  int size() const { return static_cast<int>(keypoints.size()); }
  // Index of a keypoint by exact name, or -1.
  int find(const std::string& keypoint_name) const;
};

// The landmark names with known SMPL-topology (6890-vertex) vertex ids, in the
// order of design.md section 3 plus head_top (see smpl_landmark_vertex).
const std::vector<std::string>& standard_landmark_names();

// smplx's vertex id of a standard landmark on SMPL topology (nose 332, ...,
// head_top 411 - mvfit's choice, smplx has none), or -1 for other names.
int smpl_landmark_vertex(const std::string& landmark_name);

// Checks every invariant and throws mvfit::Error on the first breach, naming
// the keypoint/edge: Errc::inval (empty layout, sizes disagree, empty or
// duplicate name, edge index out of range, self edge, joint index outside
// 0..23, a term with both or neither of joint/landmark, weight negative/NaN,
// coefficient NaN, coefficients not summing to 1 - negative ones are allowed,
// the combination is affine - or a keypoint with no terms); Errc::tree (a
// keypoint with two parents, which includes duplicate edges, or a cycle: the
// edges must form a forest).
void validate(const Layout& layout);

// Built-in layouts, by name, case-insensitive: "BODY_25", "BODY_25B",
// "COCO_17", "HALPE_26". Unknown -> Errc::notfound, the message lists the names.
Layout builtin_layout(const std::string& name);
const std::vector<std::string>& builtin_layout_names();

}  // namespace mvfit
