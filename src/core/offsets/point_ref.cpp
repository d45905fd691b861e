#include "core/offsets/point_ref.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/common/error.hpp"
#include "core/layout/layout.hpp"
#include "core/layout/resolve.hpp"
#include "core/model/model.hpp"

namespace mvfit::offsets {

namespace {

std::string joint_list(const std::vector<std::string>& names) {
  std::string s;
  for (size_t j = 0; j < names.size(); ++j) s += std::string(j ? ", " : "") + names[j];
  return s;
}

int index_of(const std::vector<std::string>& names, const std::string& name) {
  for (size_t j = 0; j < names.size(); ++j)
    if (name == names[j]) return static_cast<int>(j);
  return -1;
}

const std::vector<std::string>& smpl_names() {
  static const std::vector<std::string> n = default_joint_names(kSmplJoints);
  return n;
}

// The SMPL family's joint names (SMPL-X's cover SMPL-H's), for early checks of
// names read before any model is known.
bool known_joint(const std::string& name) {
  static const std::vector<std::string> x = default_joint_names(55);
  return index_of(smpl_names(), name) >= 0 || index_of(x, name) >= 0;
}

bool smpl_joint_of_model(const Model& m, int j) {
  return j >= 0 && j < kSmplJoints && j < m.num_joints() && m.joint_names[j] == joint_name(j);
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
  if (p.kind == PointRef::Kind::joint && !known_joint(p.name))
    fail(Errc::notfound, where + ": '" + p.name + "' is not a joint of the SMPL family (SMPL's: " +
                             joint_list(smpl_names()) + "; SMPL-H/SMPL-X add jaw, eyes and fingers)");
  return p;
}

std::string format_point(const PointRef& p) {
  return (p.kind == PointRef::Kind::joint ? "joint:" : "keypoint:") + p.name;
}

int point_row(const PointRef& p, const Layout* layout, const std::string& where, const Model* model) {
  const std::vector<std::string>& names = model ? model->joint_names : smpl_names();
  if (p.kind == PointRef::Kind::joint) {
    const int j = index_of(names, p.name);
    if (j < 0)
      fail(Errc::notfound, where + ": '" + p.name + "' is not a joint of " +
                               (model ? "model '" + model->name + "'" : std::string("SMPL")) + " (" +
                               joint_list(names) + ")");
    return j;
  }
  if (!layout) fail(Errc::inval, where + ": " + format_point(p) + " names a keypoint but no layout was given");
  const int k = layout->find(p.name);
  if (k < 0) {
    std::string names;
    for (const auto& n : layout->keypoints) names += (names.empty() ? "" : ", ") + n;
    fail(Errc::notfound, where + ": layout " + layout->name + " has no keypoint '" + p.name + "' (" + names + ")");
  }
  return static_cast<int>(names.size()) + k;
}

namespace {

// The deepest joint that is an ancestor of both a and b (or one of them).
int common_ancestor(const Model& model, int a, int b) {
  std::vector<char> up(model.parents.size(), 0);
  for (int x = a; x >= 0; x = x == 0 ? -1 : model.parents[x]) up[static_cast<size_t>(x)] = 1;
  for (int x = b; x >= 0; x = x == 0 ? -1 : model.parents[x])
    if (up[static_cast<size_t>(x)]) return x;
  return 0;
}

}  // namespace

int carrier_joint(const PointRef& p, const Model& model, const Layout* layout) {
  const int nj = model.num_joints();
  const int row = point_row(p, layout, "carrier joint", &model);
  int j = 0;
  if (row < nj) {
    j = row == 0 ? 0 : model.parents[row];
  } else {
    const ResolvedLayout r = resolve(*layout, model);
    const KeypointTarget& t = r.targets[row - nj];
    double top = 0;
    for (const TargetTerm& term : t.terms) top = std::max(top, std::abs(term.coef));
    if (t.terms.empty()) return 0;
    // The largest term's carrier; terms tied for largest (BODY_25's neck: the
    // midpoint of the two shoulders) ride on what carries them all, their
    // deepest common ancestor (the collars' spine3), not on one side's.
    bool first = true;
    for (const TargetTerm& term : t.terms) {
      if (std::abs(term.coef) < top - 1e-12) continue;
      int c = 0;
      if (term.kind == TargetTerm::Kind::joint) {
        c = term.index == 0 ? 0 : model.parents[term.index];
      } else {
        model.weights.row(term.index).maxCoeff(&c);
      }
      j = first ? c : common_ancestor(model, j, c);
      first = false;
    }
  }
  // Offsets ride on SMPL's body joints (offsets files name them): a finger's
  // point rides on the nearest such ancestor.
  while (j > 0 && !smpl_joint_of_model(model, j)) j = model.parents[j];
  return j;
}

}  // namespace mvfit::offsets
