// The fitter's view of a keypoint layout: for each keypoint, where it sits on
// the model (a weighted sum of model joints and/or mesh vertices; empty = not
// attached, ignored), and the skeleton edges used by the bone term.
// Built from a resolved mvfit layout (core/layout) or directly by tests.
#pragma once

#include <array>
#include <string>
#include <utility>
#include <vector>

namespace mvfit::fit {

struct KeypointSource {
  int joint = -1;     // model joint (0..J-1), or -1
  int vertex = -1;    // mesh vertex, or -1 (exactly one of joint/vertex is set)
  double weight = 1;  // the keypoint is sum(weight * source)
  // Joint sources: the point p_joint + Q_frame offset (metres, in the posed frame
  // of joint `frame`; -1 = `joint`'s own), as core/layout's offset terms.
  std::array<double, 3> offset{0.0, 0.0, 0.0};
  int frame = -1;
};

struct FitKeypoint {
  std::string name;
  std::vector<KeypointSource> sources;  // empty: not attached to the model
  double weight = 1.0;                   // layout fitting weight (multiplies confidence)
  // core/layout's KeypointPart: 0 body, 1 left hand, 2 right hand, 3 face. Hand
  // keypoints are fitted in the hand stage only (fitter.cpp), the rest in the body stages.
  int part = 0;
  bool attached() const { return !sources.empty(); }
  bool hand() const { return part == 1 || part == 2; }
};

struct FitLayout {
  std::string name;
  std::vector<FitKeypoint> keypoints;
  std::vector<std::pair<int, int>> edges;  // (parent keypoint, child keypoint)
  int size() const { return static_cast<int>(keypoints.size()); }
};

}  // namespace mvfit::fit

namespace mvfit {
struct Layout;
struct Model;
}  // namespace mvfit

namespace mvfit::fit {

// The model's J joints as a layout (keypoint k = joint k, named as the joint,
// edges = the model's kinematic tree): used by tests and as the default before
// set_layout.
FitLayout joints_layout(const Model& model);

}  // namespace mvfit::fit

namespace mvfit::fit {

// Resolves a layout against a model (core/layout/resolve.hpp): joints, landmark
// vertices and blends become sources; unattached keypoints have none.
FitLayout from_layout(const Layout& layout, const Model& model, bool quiet = false);

}  // namespace mvfit::fit
