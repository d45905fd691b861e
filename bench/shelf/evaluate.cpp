#include "evaluate.hpp"

#include <cmath>
#include <limits>
#include <memory>

namespace shelf {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// BODY_25 indices used for the head (COCO's subset of BODY_25).
constexpr int kNose = 0, kRShoulder = 2, kLShoulder = 5, kMidHip = 8, kREar = 17, kLEar = 18;

void head_from_coco(const double* kp, double* out) {
  // VoxelPose lib/dataset/shelf.py coco2shelf3D, on BODY_25's COCO keypoints
  // (world z up, as Shelf's): a blend of a shoulders-nose rule and an ears rule.
  double mid_sho[3], head_center[3], head_bottom[3], head_top[3], s12[3], s13[3];
  const double* nose = kp + 3 * kNose;
  for (int c = 0; c < 3; ++c) {
    mid_sho[c] = 0.5 * (kp[3 * kLShoulder + c] + kp[3 * kRShoulder + c]);
    head_center[c] = 0.5 * (kp[3 * kLEar + c] + kp[3 * kREar + c]);
    head_bottom[c] = 0.5 * (mid_sho[c] + head_center[c]);
    head_top[c] = head_bottom[c] + 2.0 * (head_center[c] - head_bottom[c]);
    const double scale13 = c == 2 ? 1.5 : 0.75;
    s13[c] = mid_sho[c] + (nose[c] - mid_sho[c]) * scale13;
    s12[c] = mid_sho[c] + (nose[c] - mid_sho[c]) * 0.5;
    out[3 * 13 + c] = 0.75 * s13[c] + 0.25 * head_top[c];
    out[3 * 12 + c] = 0.75 * s12[c] + 0.25 * head_bottom[c];
  }
}

}  // namespace

ActorRun run_actor(const ShelfData& d, const mvfit_model* model, size_t actor, const PipelineOptions& o) {
  ActorRun r;
  r.frames.resize(d.frames.size());
  r.ran.assign(d.frames.size(), false);
  TakeRunner runner(model, d.layout.get(), d.rig.get(), o);
  std::vector<size_t> index;  // take frame -> Shelf frame
  for (size_t f = 0; f < d.frames.size(); ++f) {
    if (d.kp2d[actor][f].empty()) {
      runner.skip();
      index.push_back(f);
      continue;
    }
    r.frames[f] = runner.run(d.kp2d[actor][f]);
    r.ran[f] = true;
    index.push_back(f);
  }
  if (o.refine && o.fit) {
    std::vector<FrameOut> taken;
    for (size_t f : index) taken.push_back(r.frames[f]);
    runner.finish(taken);
    for (size_t i = 0; i < index.size(); ++i) r.frames[index[i]] = taken[i];
  }
  return r;
}

Predictor triangulation_predictor(bool pelvis_midpoint) {
  return [pelvis_midpoint](const FrameOut& fo) {
    if (fo.tri.empty()) return std::vector<double>();
    std::vector<double> out(3 * 15, kNaN);
    const double* kp = fo.tri.data();
    for (int s = 0; s < 12; ++s)
      for (int c = 0; c < 3; ++c) out[3 * s + c] = kp[3 * kBody25OfShelf[s] + c];
    for (int c = 0; c < 3; ++c) out[3 * 14 + c] = pelvis_midpoint ? 0.5 * (out[6 + c] + out[9 + c]) : kp[3 * kMidHip + c];
    head_from_coco(kp, out.data());
    return out;
  };
}

Predictor fit_predictor(const mvfit_model* model, const mvfit_layout* layout, const std::string& map_name,
                        const std::vector<std::string>& truth_joints, const mvfit_offsets* offsets,
                        bool head_rule) {
  mvfit_joint_map* m = nullptr;
  check(mvfit_joint_map_builtin(&m, map_name.c_str()), "joint map " + map_name);
  auto map = std::shared_ptr<mvfit_joint_map>(m, mvfit_joint_map_free);
  size_t n = 0;
  check(mvfit_joint_map_num_entries(&n, m), "map");
  std::vector<int> row_of(n, -1);  // map entry -> Shelf joint
  for (size_t i = 0; i < n; ++i) {
    const char* t = nullptr;
    check(mvfit_joint_map_truth_name(&t, m, i), "map");
    for (size_t j = 0; j < truth_joints.size(); ++j)
      if (truth_joints[j] == t) row_of[i] = static_cast<int>(j);
  }
  return [=](const FrameOut& fo) {
    if (!fo.fitted) return std::vector<double>();
    std::vector<double> pts = fo.points;
    const size_t np = pts.size() / 3;
    if (offsets) check(mvfit_offsets_apply(pts.data(), np, nullptr, offsets, model, layout, fo.pose, pts.data(), np),
                       "apply offsets");
    std::vector<double> mapped(3 * n), out(3 * 15, kNaN);
    check(mvfit_joint_map_points(mapped.data(), n, nullptr, map.get(), layout, pts.data(), np), "map points");
    for (size_t i = 0; i < n; ++i)
      if (row_of[i] >= 0)
        for (int c = 0; c < 3; ++c) out[3 * row_of[i] + c] = mapped[3 * i + c];
    if (head_rule) head_from_coco(pts.data() + 72, out.data());
    return out;
  };
}

ActorScore score(const ShelfData& d, size_t actor, const ActorRun& run, const Predictor& p, const FrameFilter& keep) {
  ActorScore s;
  for (size_t f = 0; f < d.frames.size(); ++f) {
    const std::vector<double>& gt = d.gt[actor][f];
    if (!keep(f) || !std::isfinite(gt[0])) continue;
    const std::vector<double> pred = run.ran[f] ? p(run.frames[f]) : std::vector<double>();
    s.add(gt.data(), pred.empty() ? nullptr : pred.data());
  }
  return s;
}

Map builtin_map(const std::string& name) {
  mvfit_joint_map* m = nullptr;
  check(mvfit_joint_map_builtin(&m, name.c_str()), "joint map " + name);
  return Map(m);
}

Map shelf_torso_map() {
  const char* truth[4] = {"right_hip", "left_hip", "bottom_head", "top_head"};
  const char* points[4] = {"joint:right_hip", "joint:left_hip", "joint:neck", "joint:head"};
  mvfit_joint_map* m = nullptr;
  check(mvfit_joint_map_new(&m, "shelf hips and head", truth, points, nullptr, 4), "joint map");
  return Map(m);
}

Offsets learn_offsets(const ShelfData& d, const mvfit_model* model, size_t actor, const ActorRun& run,
                      const mvfit_joint_map* map, const FrameFilter& keep, bool median, const std::string& note) {
  std::vector<const FrameOut*> frames;
  std::vector<const double*> truth;
  for (size_t f = 0; f < d.frames.size(); ++f)
    if (keep(f) && run.ran[f] && run.frames[f].fitted && std::isfinite(d.gt[actor][f][0])) {
      frames.push_back(&run.frames[f]);
      truth.push_back(d.gt[actor][f].data());
    }
  return learn_from(model, d.layout.get(), map, frames, truth, d.truth_joints, median, note);
}

}  // namespace shelf
