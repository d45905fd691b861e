// Binding a Layout to a Model: the per-keypoint fitting targets.
//
// A target is a short affine combination of posed model joints and posed mesh
// vertices. The distinct vertices are collected once so the fitter can hand
// them to mvfit::Kinematics (whose PoseEval::points rows follow vertex_ids), and
// the fit's cost never depends on the mesh size.
#pragma once

#include <array>
#include <vector>

#include "core/layout/layout.hpp"
#include "core/model/model.hpp"

namespace mvfit {

struct TargetTerm {
  enum class Kind : int { joint = 0, vertex = 1 };
  Kind kind = Kind::joint;
  int index = -1;   // joint: model joint 0..J-1; vertex: mesh vertex id (< N)
  int slot = -1;    // vertex: row in ResolvedLayout::vertex_ids / PoseEval::points
  double coef = 1.0;
  std::array<double, 3> offset{0.0, 0.0, 0.0};  // joint: in the frame of joint `frame`
  int frame = -1;   // joint: whose rotation carries the offset (resolved: never -1)
};

struct KeypointTarget {
  bool attached = false;           // false: ignore this keypoint in the fit
  std::vector<TargetTerm> terms;   // empty when unattached
};

struct ResolvedLayout {
  std::vector<KeypointTarget> targets;  // one per layout keypoint
  std::vector<int> vertex_ids;          // distinct mesh vertices, for Kinematics
  std::vector<int> unattached;          // keypoint indices left out, ascending
};

// Resolves every keypoint of `layout` (validated first) against `model`.
// A landmark is looked up in model.landmark_names first (a triangle landmark,
// SMPL-X's face, becomes one vertex term per triangle vertex, coefficients
// times its barycentric weights); a name the model lacks, on a 6890-vertex
// (SMPL) or 10475-vertex (SMPL-X) model, in the smplx vertex ids
// (smpl_landmark_vertex). A keypoint needing a landmark the model lacks (or
// whose vertex id is out of range) is unattached, and mvfit::warn names it;
// never is an out-of-range vertex returned. A joint index (or offset frame) the
// model does not have (>= J) throws Errc::inval naming the keypoint. quiet:
// no warnings (for evaluations repeated per call, which would repeat them).
ResolvedLayout resolve(const Layout& layout, const Model& model, bool quiet = false);

// Evaluates a target from posed joints (J x 3, row-major), the posed points of
// vertex_ids (P x 3) and the joints' posed world rotations (J x 3 x 3,
// row-major; may be null when no term carries an offset): out[3] = sum coef *
// position. Unattached -> NaN.
void eval_target(const KeypointTarget& target, const double* joints, const double* points,
                 const double* rotations, double out[3]);

}  // namespace mvfit
