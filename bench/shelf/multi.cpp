#include "multi.hpp"

#include <time.h>

#include <cmath>
#include <limits>

namespace shelf {

namespace {

using TrackerH = Handle<mvfit_tracker, mvfit_tracker_free>;

double cpu_now(clockid_t clock) {
  timespec t;
  clock_gettime(clock, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

// 13-joint mean distance (metres) between a prediction and the truth; +inf if none.
double distance13(const std::vector<double>& pred, const std::vector<double>& gt) {
  double s = 0;
  int n = 0;
  for (int j : kMeanJoints) {
    const double* p = &pred[3 * j];
    const double* g = &gt[3 * j];
    if (!std::isfinite(p[0]) || !std::isfinite(g[0])) continue;
    s += std::hypot(p[0] - g[0], p[1] - g[1], p[2] - g[2]);
    ++n;
  }
  return n ? s / n : std::numeric_limits<double>::infinity();
}

}  // namespace

MultiRun run_multi(const ShelfData& d, const mvfit_model* model, const MultiOptions& o) {
  MultiRun r;
  const size_t K = 25, F = d.frames.size();
  Fitter fitter;
  if (o.fit) {  // as `mvfit fit` configures its fitter (src/cli/fit_frame.cpp)
    mvfit_fitter* f = nullptr;
    check(mvfit_fitter_new(&f, model, nullptr), "fitter");
    fitter.reset(f);
    check(mvfit_fitter_set_layout(f, d.layout.get()), "fitter layout");
    if (!o.certify) check(mvfit_fitter_set_param(f, MVFIT_PARAM_EXP_PRESOLVE_CERTIFY, 0), "certify");
  }
  mvfit_tracker_options to = MVFIT_TRACKER_OPTIONS_INIT;
  to.fps = o.fps;
  to.fit = o.fit ? 1 : 0;
  to.num_keypoints = K;
  to.take = o.refine ? 1 : 0;
  mvfit_tracker* tp = nullptr;
  check(mvfit_tracker_new(&tp, d.rig.get(), fitter.get(), &to), "tracker");
  TrackerH tracker(tp);
  const double c0 = cpu_now(CLOCK_THREAD_CPUTIME_ID);
  for (size_t f = 0; f < F; ++f) {
    mvfit_tracker_frame_summary s;
    s.version = MVFIT_TRACKER_FRAME_SUMMARY_VERSION;
    check(mvfit_tracker_add_frame(&s, tp, d.all_kp[f].data(), d.all_counts[f].data(), d.views, K), "tracker frame");
    r.people += static_cast<long>(s.people);
    r.detections += static_cast<long>(s.detections);
    r.association_seconds += s.association_seconds;
    r.tracking_seconds += s.tracking_seconds;
    r.fit_seconds += s.fit_seconds;
  }
  r.cpu_seconds = cpu_now(CLOCK_THREAD_CPUTIME_ID) - c0;
  r.frames = static_cast<long>(F);
  size_t n = 0;
  check(mvfit_tracker_ids(nullptr, 0, &n, tp), "ids");
  std::vector<int32_t> ids(n);
  check(mvfit_tracker_ids(ids.data(), n, &n, tp), "ids");
  if (o.fit && o.refine) {
    const double p0 = cpu_now(CLOCK_PROCESS_CPUTIME_ID);
    for (int32_t id : ids) {
      const int rc = mvfit_tracker_refine(nullptr, tp, id, 0, F);
      if (rc != MVFIT_ENODATA) check(rc, "refine track " + std::to_string(id));
    }
    r.refine_cpu_seconds = cpu_now(CLOCK_PROCESS_CPUTIME_ID) - p0;
  }
  for (int32_t id : ids) {
    mvfit_track_info info;
    info.version = MVFIT_TRACK_INFO_VERSION;
    check(mvfit_tracker_track(&info, tp, id), "track");
    ActorRun& run = r.tracks[id];
    run.frames.resize(F);
    run.ran.assign(F, false);
    for (size_t f = info.first_frame; f <= info.last_seen && f < F; ++f) {
      FrameOut& fo = run.frames[f];
      fo.tri.resize(3 * K);
      std::vector<mvfit_triangulated_info> ti(K);
      check(mvfit_tracker_track_points(fo.tri.data(), ti.data(), K, &n, tp, id, f), "track points");
      bool observed = false;
      for (const auto& t : ti) observed |= t.status == MVFIT_TRI_OK;
      if (!observed) continue;
      run.ran[f] = true;
      if (!o.fit) continue;
      mvfit_fit_result* res = nullptr;
      const int rc = mvfit_tracker_track_result(&res, tp, id, f);
      if (rc == MVFIT_ENODATA) continue;  // not fitted in this frame
      check(rc, "track result");
      Handle<mvfit_fit_result, mvfit_fit_result_free> h(res);
      fo.points.resize(3 * (24 + K));
      check(mvfit_fit_result_params(res, nullptr, 0, nullptr, fo.pose, nullptr), "params");
      check(mvfit_fit_result_joints(res, fo.points.data(), 72), "joints");
      check(mvfit_fit_result_keypoints(res, fo.points.data() + 72, 3 * K, &n), "keypoints");
      fo.fitted = true;
      if (o.refine) continue;  // the summary of a refined frame is the take's
      mvfit_fit_summary sum;
      check(mvfit_fit_result_summary(&sum, res), "summary");
      FitStats& st = r.fits;
      st.fits++;
      st.warm += sum.warm;
      st.stage1_ran += sum.stage[0].ran;
      st.stage1_it += sum.stage[0].iterations;
      st.stage2_it += sum.stage[1].iterations;
      st.stage1_ipopt += sum.stage[0].ran && sum.stage[0].seconds > 0;  // 0: certified, Ipopt not run
      st.stage2_ipopt += sum.stage[1].ran && sum.stage[1].seconds > 0;
      st.presolve1_it += sum.stage[0].presolve_iterations;
      st.presolve2_it += sum.stage[1].presolve_iterations;
      st.stage1_s += sum.stage[0].seconds;
      st.stage2_s += sum.stage[1].seconds;
      st.total_s += sum.total_seconds;
      st.mpjpe_sum += sum.mpjpe;
    }
  }
  return r;
}

MultiScore score_multi(const ShelfData& d, size_t actor, const MultiRun& r, const Predictor& p) {
  MultiScore m;
  int last = -1;
  for (size_t f = 0; f < d.frames.size(); ++f) {
    const std::vector<double>& gt = d.gt[actor][f];
    if (!std::isfinite(gt[0])) continue;
    std::vector<double> best;
    double bd = std::numeric_limits<double>::infinity();
    int bid = -1;
    for (const auto& [id, run] : r.tracks) {
      if (!run.ran[f]) continue;
      std::vector<double> pred = p(run.frames[f]);
      if (pred.empty()) continue;
      const double dd = distance13(pred, gt);
      if (dd < bd) bd = dd, best = std::move(pred), bid = id;
    }
    m.score.add(gt.data(), best.empty() ? nullptr : best.data());
    if (bid < 0 || !(bd < 0.5)) continue;
    m.matched++;
    if (last >= 0 && bid != last) m.switches++;
    last = bid;
  }
  return m;
}

}  // namespace shelf
