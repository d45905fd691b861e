#include "core/offsets/point_ref.hpp"

#include <cmath>

#include "core/common/error.hpp"
#include "core/layout/layout.hpp"
#include "core/layout/resolve.hpp"
#include "core/model/model.hpp"

namespace mvfit::offsets {

namespace {

std::string smpl_joint_list() {
  std::string s;
  for (int j = 0; j < kNumJoints; ++j) s += std::string(j ? ", " : "") + joint_name(j);
  return s;
}

int smpl_joint_index(const std::string& name) {
  for (int j = 0; j < kNumJoints; ++j)
    if (name == joint_name(j)) return j;
  return -1;
}

}  // namespace

PointRef parse_point(const std::string& text, const std::string& where) {
  const size_t colon = text.find(':');
  const std::string prefix = colon == std::string::npos ? "" : text.substr(0, colon);
  PointRef p;
  if (prefix == "joint")
    p.kind = PointRef::Kind::joint;
  else if (prefix == "keypoint")
    p.kind = PointRef::Kind::keypoint;
  else
    fail(Errc::inval, where + ": point '" + text +
                          "' must be \"joint:<SMPL joint name>\" or \"keypoint:<layout keypoint name>\"");
  p.name = text.substr(colon + 1);
  if (p.name.empty()) fail(Errc::inval, where + ": point '" + text + "' has no name after the colon");
  if (p.kind == PointRef::Kind::joint && smpl_joint_index(p.name) < 0)
    fail(Errc::notfound, where + ": '" + p.name + "' is not an SMPL joint (" + smpl_joint_list() + ")");
  return p;
}

std::string format_point(const PointRef& p) {
  return (p.kind == PointRef::Kind::joint ? "joint:" : "keypoint:") + p.name;
}

int point_row(const PointRef& p, const Layout* layout, const std::string& where) {
  if (p.kind == PointRef::Kind::joint) {
    const int j = smpl_joint_index(p.name);
    if (j < 0) fail(Errc::notfound, where + ": '" + p.name + "' is not an SMPL joint (" + smpl_joint_list() + ")");
    return j;
  }
  if (!layout) fail(Errc::inval, where + ": " + format_point(p) + " names a keypoint but no layout was given");
  const int k = layout->find(p.name);
  if (k < 0) {
    std::string names;
    for (const auto& n : layout->keypoints) names += (names.empty() ? "" : ", ") + n;
    fail(Errc::notfound, where + ": layout " + layout->name + " has no keypoint '" + p.name + "' (" + names + ")");
  }
  return kNumJoints + k;
}

int carrier_joint(const PointRef& p, const Model& model, const Layout* layout) {
  const int row = point_row(p, layout, "carrier joint");
  if (row < kNumJoints) return row == 0 ? 0 : model.parents[row];
  const ResolvedLayout r = resolve(*layout, model);
  const KeypointTarget& t = r.targets[row - kNumJoints];
  const TargetTerm* best = nullptr;
  for (const TargetTerm& term : t.terms)
    if (!best || std::abs(term.coef) > std::abs(best->coef)) best = &term;
  if (!best) return 0;
  if (best->kind == TargetTerm::Kind::joint) return best->index == 0 ? 0 : model.parents[best->index];
  int arg = 0;
  model.weights.row(best->index).maxCoeff(&arg);
  return arg;
}

}  // namespace mvfit::offsets
