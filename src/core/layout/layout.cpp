// Layout invariants and the standard landmark table.
#include "core/layout/layout.hpp"

#include <cmath>
#include <set>

#include "core/common/error.hpp"
#include "core/model/model.hpp"

namespace mvfit {

namespace {

struct StdLandmark {
  const char* name;
  int smpl_vertex;   // SMPL / SMPL-H topology (6890 vertices)
  int smplx_vertex;  // SMPL-X topology (10475 vertices), -1 if none
};

// smplx's vertex ids (smplx/vertex_ids.py 'smplh' and 'smplx', design.md section
// 3); the finger tips are its 'lthumb', 'lindex', ... head_top has no smplx id:
// 411 is the SMPL template's top-of-skull vertex, mvfit's own choice (documented
// in docs/layouts.md), with none chosen for SMPL-X yet.
constexpr StdLandmark kStd[] = {
    {"nose", 332, 9120},           {"right_eye", 6260, 9929},       {"left_eye", 2800, 9448},
    {"right_ear", 4071, 616},      {"left_ear", 583, 6},            {"left_big_toe", 3216, 5770},
    {"left_small_toe", 3226, 5780}, {"left_heel", 3387, 8846},      {"right_big_toe", 6617, 8463},
    {"right_small_toe", 6624, 8474}, {"right_heel", 6787, 8635},    {"head_top", 411, -1},
    {"left_thumb_tip", 2746, 5361}, {"left_index_tip", 2319, 4933}, {"left_middle_tip", 2445, 5058},
    {"left_ring_tip", 2556, 5169},  {"left_pinky_tip", 2673, 5286}, {"right_thumb_tip", 6191, 8079},
    {"right_index_tip", 5782, 7669}, {"right_middle_tip", 5905, 7794}, {"right_ring_tip", 6016, 7905},
    {"right_pinky_tip", 6133, 8022},
};

std::string kp_label(const Layout& l, int k) {
  std::string s = "keypoint " + std::to_string(k);
  if (k >= 0 && k < static_cast<int>(l.keypoints.size()) && !l.keypoints[k].empty())
    s += " '" + l.keypoints[k] + "'";
  return s;
}

}  // namespace

int Layout::find(const std::string& keypoint_name) const {
  for (size_t i = 0; i < keypoints.size(); ++i)
    if (keypoints[i] == keypoint_name) return static_cast<int>(i);
  return -1;
}

const std::vector<std::string>& standard_landmark_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (const auto& s : kStd) v.emplace_back(s.name);
    return v;
  }();
  return names;
}

int smpl_landmark_vertex(const std::string& landmark_name) {
  for (const auto& s : kStd)
    if (landmark_name == s.name) return s.smpl_vertex;
  return -1;
}

int smplx_landmark_vertex(const std::string& landmark_name) {
  for (const auto& s : kStd)
    if (landmark_name == s.name) return s.smplx_vertex;
  return -1;
}

void validate(const Layout& l) {
  const int k = l.size();
  if (k == 0) fail(Errc::inval, "layout '" + l.name + "' has no keypoints");
  if (static_cast<int>(l.weights.size()) != k)
    fail(Errc::inval, "layout '" + l.name + "': " + std::to_string(l.weights.size()) +
                          " weights for " + std::to_string(k) + " keypoints");
  if (static_cast<int>(l.attachments.size()) != k)
    fail(Errc::inval, "layout '" + l.name + "': " + std::to_string(l.attachments.size()) +
                          " attachments for " + std::to_string(k) + " keypoints");
  if (!l.parts.empty() && static_cast<int>(l.parts.size()) != k)
    fail(Errc::inval, "layout '" + l.name + "': " + std::to_string(l.parts.size()) + " parts for " +
                          std::to_string(k) + " keypoints");
  std::set<std::string> seen;
  for (int i = 0; i < k; ++i) {
    if (l.keypoints[i].empty()) fail(Errc::inval, kp_label(l, i) + " has an empty name");
    if (!seen.insert(l.keypoints[i]).second)
      fail(Errc::inval, kp_label(l, i) + ": duplicate keypoint name");
    const double w = l.weights[i];
    if (!std::isfinite(w) || w < 0)
      fail(Errc::inval, kp_label(l, i) + ": weight must be finite and >= 0");
    const auto& terms = l.attachments[i].terms;
    if (terms.empty()) fail(Errc::inval, kp_label(l, i) + ": attachment has no terms");
    double sum = 0;
    for (size_t t = 0; t < terms.size(); ++t) {
      const AttachTerm& a = terms[t];
      const std::string where = kp_label(l, i) + " term " + std::to_string(t);
      const bool is_joint = a.joint >= 0;
      if (is_joint && !a.landmark.empty())
        fail(Errc::inval, where + ": both a joint and a landmark given");
      if (!is_joint && a.landmark.empty()) {
        if (a.joint != -1)
          fail(Errc::inval, where + ": joint index " + std::to_string(a.joint) + " is negative");
        fail(Errc::inval, where + ": neither a joint nor a landmark given");
      }
      if (is_joint && a.joint >= kMaxJoints)
        fail(Errc::inval, where + ": joint index " + std::to_string(a.joint) + " outside 0.." +
                              std::to_string(kMaxJoints - 1));
      if (!std::isfinite(a.coef)) fail(Errc::inval, where + ": coefficient is not finite");
      for (double o : a.offset)
        if (!std::isfinite(o)) fail(Errc::inval, where + ": offset is not finite");
      if (!is_joint && (a.has_offset() || a.frame != -1))
        fail(Errc::inval, where + ": a landmark term cannot carry an offset or a frame");
      if (a.frame < -1 || a.frame >= kMaxJoints)
        fail(Errc::inval, where + ": offset frame joint " + std::to_string(a.frame) +
                              " outside 0.." + std::to_string(kMaxJoints - 1) + " (or -1)");
      sum += a.coef;
    }
    if (std::fabs(sum - 1.0) > 1e-6)
      fail(Errc::inval, kp_label(l, i) + ": blend coefficients sum to " + std::to_string(sum) +
                            ", not 1");
  }
  // Forest: every keypoint has at most one parent and following parents never
  // loops. That also rules out duplicate edges (a child listed twice).
  std::vector<int> parent(k, -1);
  for (size_t e = 0; e < l.edges.size(); ++e) {
    const Edge& ed = l.edges[e];
    const std::string where = "layout '" + l.name + "' edge " + std::to_string(e) + " (" +
                              std::to_string(ed.parent) + " -> " + std::to_string(ed.child) + ")";
    if (ed.parent < 0 || ed.parent >= k || ed.child < 0 || ed.child >= k)
      fail(Errc::inval, where + ": keypoint index outside 0.." + std::to_string(k - 1));
    if (ed.parent == ed.child) fail(Errc::inval, where + ": joins a keypoint to itself");
    if (parent[ed.child] >= 0)
      fail(Errc::tree, where + ": " + kp_label(l, ed.child) + " already has parent " +
                           std::to_string(parent[ed.child]) + "; edges must form a forest");
    parent[ed.child] = ed.parent;
  }
  for (int i = 0; i < k; ++i) {
    int steps = 0;
    for (int j = parent[i]; j >= 0; j = parent[j])
      if (++steps > k)
        fail(Errc::tree, "layout '" + l.name + "': edges form a cycle through " +
                             kp_label(l, i) + "; edges must form a forest");
  }
}

}  // namespace mvfit
