// Layout -> per-keypoint fitting targets for one model.
#include "core/layout/resolve.hpp"

#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <string>

#include "core/common/error.hpp"
#include "core/common/log.hpp"

namespace mvfit {

namespace {

// One vertex of a landmark and its weight (a triangle landmark has up to three).
struct LandmarkVertex {
  int vertex;
  double weight;
};

// The vertices of a landmark on this model: the model's own landmark (its
// triangle when it has one), else, for SMPL / SMPL-H and SMPL-X topology, the
// smplx vertex id of a standard name. Empty with `why` filled when none.
std::vector<LandmarkVertex> landmark_vertices(const Model& m, const std::string& name, std::string& why) {
  // Linear search rather than Model::find_landmark keeps this area free of a
  // link dependency on mvfit_model (a handful of names).
  int li = -1;
  for (int i = 0; i < m.num_landmarks(); ++i)
    if (li < 0 && m.landmark_names[i] == name) li = i;
  if (li >= 0 && li < static_cast<int>(m.landmark_vertices.size())) {
    std::array<int, 3> tri;
    std::array<double, 3> w;
    m.landmark_triangle(li, tri, w);
    std::vector<LandmarkVertex> out;
    for (size_t c = 0; c < 3; ++c) {
      if (w[c] == 0.0) continue;
      if (tri[c] < 0 || tri[c] >= m.num_vertices()) {
        why = "the model's landmark '" + name + "' names vertex " + std::to_string(tri[c]) +
              " outside 0.." + std::to_string(m.num_vertices() - 1);
        return {};
      }
      out.push_back({tri[c], w[c]});
    }
    if (out.empty()) why = "the model's landmark '" + name + "' has no vertex";
    return out;
  }
  if (m.num_vertices() == 6890 || m.num_vertices() == 10475) {  // SMPL / SMPL-H, SMPL-X
    const bool x = m.num_vertices() == 10475;
    const int v = x ? smplx_landmark_vertex(name) : smpl_landmark_vertex(name);
    if (v >= 0) return {{v, 1.0}};
    why = "'" + name + "' is not a standard " + (x ? "SMPL-X" : "SMPL") + " landmark and the model " +
          (m.num_landmarks() > 0 ? "has no landmark of that name" : "names none");
    return {};
  }
  why = m.num_landmarks() > 0 ? "the model has no landmark '" + name + "'"
                              : "the model (" + std::to_string(m.num_vertices()) +
                                    " vertices, not SMPL or SMPL-X topology) defines no landmarks";
  return {};
}

// Index of a joint by name, or -1 (linear, as above).
int joint_named(const Model& m, const std::string& name) {
  for (int j = 0; j < static_cast<int>(m.joint_names.size()); ++j)
    if (m.joint_names[j] == name) return j;
  return -1;
}

const char* part_name(KeypointPart p) {
  switch (p) {
    case KeypointPart::left_hand: return "left-hand";
    case KeypointPart::right_hand: return "right-hand";
    case KeypointPart::face: return "face";
    default: return "body";
  }
}

}  // namespace

ResolvedLayout resolve(const Layout& layout, const Model& model, bool quiet) {
  validate(layout);
  ResolvedLayout r;
  r.targets.resize(layout.keypoints.size());
  std::map<int, int> slot_of;  // vertex id -> slot
  // Hand and face keypoints a model lacks (all of them on a body without
  // fingers) get one warning per part, body keypoints one each.
  std::map<KeypointPart, std::vector<int>> missing;
  for (int k = 0; k < layout.size(); ++k) {
    KeypointTarget t;
    std::string why;
    for (const AttachTerm& a : layout.attachments[k].terms) {
      TargetTerm tt;
      tt.coef = a.coef;
      if (a.joint >= 0) {
        // Joint indices are the model's: one it lacks is a mistake in the layout.
        for (int j : {a.joint, a.frame_joint()})
          if (j >= model.num_joints())
            fail(Errc::inval, "layout '" + layout.name + "': keypoint " + std::to_string(k) + " '" +
                                  layout.keypoints[k] + "' names joint " + std::to_string(j) +
                                  " but model '" + model.name + "' has " +
                                  std::to_string(model.num_joints()) + " joints (0.." +
                                  std::to_string(model.num_joints() - 1) + ")");
        tt.kind = TargetTerm::Kind::joint;
        tt.index = a.joint;
        tt.offset = a.offset;
        tt.frame = a.frame_joint();
      } else {
        const std::vector<LandmarkVertex> vs = landmark_vertices(model, a.landmark, why);
        // A name that is no landmark of the model but one of its joints
        // (left_index1 on SMPL-H) is that joint: how the whole-body layouts
        // attach hands to any model that has them.
        const int j = vs.empty() ? joint_named(model, a.landmark) : -1;
        if (vs.empty() && j < 0) {
          why += " (and no joint has that name)";
          break;
        }
        why.clear();
        if (j >= 0) {
          tt.kind = TargetTerm::Kind::joint;
          tt.index = j;
          tt.frame = j;
          t.terms.push_back(tt);
        }
        // A triangle landmark is its vertices' blend: one term per vertex.
        for (const LandmarkVertex& lv : vs) {
          tt.kind = TargetTerm::Kind::vertex;
          tt.index = lv.vertex;
          tt.coef = a.coef * lv.weight;
          t.terms.push_back(tt);
        }
        continue;
      }
      t.terms.push_back(tt);
    }
    if (!why.empty()) {
      // A blend missing one term would sit somewhere else: drop the keypoint whole.
      t.terms.clear();
      r.unattached.push_back(k);
      if (layout.part(k) != KeypointPart::body) {
        missing[layout.part(k)].push_back(k);
        r.targets[k] = std::move(t);
        continue;
      }
      if (!quiet)
        warn("layout '" + layout.name + "': keypoint " + std::to_string(k) + " '" +
           layout.keypoints[k] + "' left unattached on model '" + model.name + "': " + why);
    } else {
      t.attached = true;
      for (TargetTerm& tt : t.terms) {
        if (tt.kind != TargetTerm::Kind::vertex) continue;
        auto it = slot_of.find(tt.index);
        if (it == slot_of.end()) {
          it = slot_of.emplace(tt.index, static_cast<int>(r.vertex_ids.size())).first;
          r.vertex_ids.push_back(tt.index);
        }
        tt.slot = it->second;
      }
    }
    r.targets[k] = std::move(t);
  }
  for (const auto& [part, ks] : missing)
    if (!quiet)
      warn("layout '" + layout.name + "': " + std::to_string(ks.size()) + " " + part_name(part) +
         " keypoints left unattached on model '" + model.name + "' (it has neither the landmarks nor the joints they name), e.g. keypoint " +
         std::to_string(ks[0]) + " '" + layout.keypoints[ks[0]] + "'");
  return r;
}

void eval_target(const KeypointTarget& target, const double* joints, const double* points,
                 const double* rotations, double out[3]) {
  if (!target.attached) {
    out[0] = out[1] = out[2] = std::numeric_limits<double>::quiet_NaN();
    return;
  }
  out[0] = out[1] = out[2] = 0;
  for (const TargetTerm& t : target.terms) {
    const double* p = t.kind == TargetTerm::Kind::joint ? joints + 3 * t.index : points + 3 * t.slot;
    for (int c = 0; c < 3; ++c) out[c] += t.coef * p[c];
    if (t.kind != TargetTerm::Kind::joint || (t.offset[0] == 0 && t.offset[1] == 0 && t.offset[2] == 0))
      continue;
    if (!rotations) fail(Errc::inval, "eval_target: an offset term needs the joint rotations");
    const double* q = rotations + 9 * t.frame;
    for (int c = 0; c < 3; ++c)
      out[c] += t.coef * (q[3 * c] * t.offset[0] + q[3 * c + 1] * t.offset[1] + q[3 * c + 2] * t.offset[2]);
  }
}

}  // namespace mvfit
