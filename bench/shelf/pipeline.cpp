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
  check(mvfit_fitter_set_layout(f, layout), "fitter layout");
  check(mvfit_fitter_set_param(f, MVFIT_PARAM_MIN_CONFIDENCE, o.min_confidence), "min confidence");
  check(mvfit_fitter_set_param(f, MVFIT_PARAM_TEMPORAL_POSE, o.temporal_pose), "temporal pose");
  check(mvfit_fitter_set_param(f, MVFIT_PARAM_TEMPORAL_TRANS, o.temporal_trans), "temporal trans");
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
  if (ok < kMinKeypoints) return out;
  const int rc = mvfit_fitter_fit_3d(nullptr, fitter_.get(), pts.data(), conf.data(), k_);
  if (rc != MVFIT_OK) return out;  // the CLI skips the frame (ENODATA, ESOLVER, ...)
  const mvfit_fit_result* res = nullptr;
  check(mvfit_fitter_last_result(&res, fitter_.get()), "result");
  check(mvfit_fit_result_params(res, nullptr, 0, nullptr, out.pose, nullptr), "params");
  out.points.resize(3 * (24 + k_));
  check(mvfit_fit_result_joints(res, out.points.data(), 72), "joints");
  size_t n = 0;
  check(mvfit_fit_result_keypoints(res, out.points.data() + 72, 3 * k_, &n), "keypoints");
  out.fitted = true;
  return out;
}

}  // namespace shelf
