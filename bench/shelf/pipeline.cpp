#include "pipeline.hpp"

#include <cmath>
#include <limits>

namespace shelf {

TakeRunner::TakeRunner(const mvfit_model* model, const mvfit_layout* layout, const mvfit_rig* rig,
                       const PipelineOptions& o)
    : o_(o) {
  check(mvfit_rig_camera_count(&views_, rig), "rig");
  uint32_t k = 0;
  check(mvfit_layout_num_keypoints(&k, layout), "layout");
  k_ = k;
  mvfit_triangulate_options topt = MVFIT_TRIANGULATE_OPTIONS_INIT;
  topt.min_confidence = o.min_confidence;
  topt.robust = o.robust ? 1 : 0;
  mvfit_triangulator* t = nullptr;
  check(mvfit_triangulator_new(&t, rig, &topt), "triangulator");
  tri_.reset(t);
  if (!o.fit) return;
  mvfit_fitter_options fo = MVFIT_FITTER_OPTIONS_INIT;
  fo.robust_triangulation = o.robust ? 1 : 0;
  fo.shape_frames = 10;
  mvfit_fitter* f = nullptr;
  check(mvfit_fitter_new(&f, model, &fo), "fitter");
  fitter_.reset(f);
  layout_ = o.layout ? o.layout : layout;
  check(mvfit_fitter_set_layout(f, layout_), "fitter layout");
  check(mvfit_fitter_set_param(f, MVFIT_PARAM_MIN_CONFIDENCE, o.min_confidence), "min confidence");
  check(mvfit_fitter_set_param(f, MVFIT_PARAM_TEMPORAL_POSE, o.temporal_pose), "temporal pose");
  check(mvfit_fitter_set_param(f, MVFIT_PARAM_TEMPORAL_TRANS, o.temporal_trans), "temporal trans");
  if (!o.refine) return;
  mvfit_take_options to = MVFIT_TAKE_OPTIONS_INIT;
  to.fps = o.fps;
  mvfit_take* tk = nullptr;
  check(mvfit_take_new(&tk, f, rig, &to), "take");
  take_.reset(tk);
  if (o.learn_offsets) check(mvfit_take_set_param(tk, MVFIT_TAKE_PARAM_LEARN_OFFSETS, 1), "learn offsets");
  for (const auto& [param, value] : o.take_params)
    check(mvfit_take_set_param(tk, param, value), "take parameter");
}

void TakeRunner::skip() {
  if (take_) check(mvfit_take_add_frame(take_.get(), nullptr, nullptr, 0, 0), "take gap");
}

void TakeRunner::finish(std::vector<FrameOut>& frames) {
  if (!take_) return;
  size_t first = 0, end = 0;
  check(mvfit_take_frames(&first, &end, take_.get()), "take");
  if (end == 0) return;
  const int rc = mvfit_take_refine(nullptr, take_.get(), 0, end);
  if (rc == MVFIT_ENODATA) return;  // nothing fitted at all
  check(rc, "take refine");
  for (size_t i = 0; i < end && i < frames.size(); ++i) {
    FrameOut& out = frames[i];
    if (!out.fitted) continue;
    mvfit_fit_result* r = nullptr;
    check(mvfit_take_result(&r, take_.get(), i), "take result");
    Handle<mvfit_fit_result, mvfit_fit_result_free> res(r);
    check(mvfit_fit_result_params(r, nullptr, 0, nullptr, out.pose, nullptr), "params");
    check(mvfit_fit_result_joints(r, out.points.data(), 72), "joints");
    size_t n = 0;
    check(mvfit_fit_result_keypoints(r, out.points.data() + 72, 3 * k_, &n), "keypoints");
  }
}

FrameOut TakeRunner::run(const std::vector<double>& kp2d) {
  FrameOut out;
  out.tri.assign(3 * k_, std::numeric_limits<double>::quiet_NaN());
  std::vector<mvfit_triangulated_info> info(k_);
  check(mvfit_triangulator_run(out.tri.data(), info.data(), k_, tri_.get(), kp2d.data(), views_, k_), "triangulate");
  if (!o_.fit) return out;
  std::vector<double> pts(3 * k_, 0.0), conf(k_, 0.0);
  int ok = 0;
  for (size_t i = 0; i < k_; ++i)
    if (info[i].status == MVFIT_TRI_OK) {
      for (int c = 0; c < 3; ++c) pts[3 * i + c] = out.tri[3 * i + c];
      conf[i] = info[i].confidence;
      ++ok;
    }
  if (ok < kMinKeypoints) {
    skip();
    return out;
  }
  const int rc = mvfit_fitter_fit_3d(nullptr, fitter_.get(), pts.data(), conf.data(), k_);
  if (rc != MVFIT_OK) {  // the CLI skips the frame (ENODATA, ESOLVER, ...)
    skip();
    return out;
  }
  const mvfit_fit_result* res = nullptr;
  check(mvfit_fitter_last_result(&res, fitter_.get()), "result");
  check(mvfit_fit_result_params(res, nullptr, 0, nullptr, out.pose, nullptr), "params");
  out.points.resize(3 * (24 + k_));
  check(mvfit_fit_result_joints(res, out.points.data(), 72), "joints");
  size_t n = 0;
  check(mvfit_fit_result_keypoints(res, out.points.data() + 72, 3 * k_, &n), "keypoints");
  out.fitted = true;
  if (take_) {  // the 2D detections the triangulation used, as the CLI passes them
    std::vector<double> masked = kp2d;
    for (size_t v = 0; v < views_; ++v)
      for (size_t i = 0; i < k_; ++i)
        if (info[i].status != MVFIT_TRI_OK || !(info[i].view_mask >> v & 1u)) masked[(v * k_ + i) * 3 + 2] = 0.0;
    check(mvfit_take_add_frame(take_.get(), res, masked.data(), views_, k_), "take frame");
  }
  return out;
}

Offsets learn_from(const mvfit_model* model, const mvfit_layout* layout, const mvfit_joint_map* map,
                   const std::vector<const FrameOut*>& frames, const std::vector<const double*>& truth,
                   const std::vector<std::string>& truth_names, bool median, const std::string& note) {
  const size_t J = truth_names.size();
  std::vector<double> poses, points, gt;
  for (size_t i = 0; i < frames.size(); ++i) {
    poses.insert(poses.end(), frames[i]->pose, frames[i]->pose + 72);
    points.insert(points.end(), frames[i]->points.begin(), frames[i]->points.end());
    gt.insert(gt.end(), truth[i], truth[i] + 3 * J);
  }
  std::vector<const char*> names;
  for (const auto& n : truth_names) names.push_back(n.c_str());
  mvfit_offset_samples s = MVFIT_OFFSET_SAMPLES_INIT;
  s.num_frames = frames.size();
  s.num_points = frames.empty() ? 0 : frames[0]->points.size() / 3;
  s.poses = poses.data();
  s.points = points.data();
  s.num_truth_joints = J;
  s.truth_joint_names = names.data();
  s.truth = gt.data();
  mvfit_offsets_learn_options lo = MVFIT_OFFSETS_LEARN_OPTIONS_INIT;
  lo.median = median ? 1 : 0;
  lo.note = note.c_str();
  mvfit_offsets* o = nullptr;
  check(mvfit_offsets_learn(&o, model, layout, map, &s, &lo), "learn offsets");
  return Offsets(o);
}

}  // namespace shelf
