// The Pose2Sim demo through the multi-person tracker: its bystander (seen by
// cam01 and cam02 only) found and tracked, and the main person's fit compared
// with the single-person pipeline's (`mvfit fit`'s person selection).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>

#include "multi_report.hpp"
#include "pose2sim.hpp"
#include "report.hpp"

namespace shelf {

namespace {

using TrackerH = Handle<mvfit_tracker, mvfit_tracker_free>;

// Median reprojection error (px) of fitted keypoints against detections of confidence >= 0.3.
double reprojection_px(const mvfit_rig* rig, const std::vector<double>& kp3, const std::vector<double>& kp2d, size_t V,
                       std::vector<double>* all) {
  const size_t K = kp3.size() / 3;
  std::vector<double> px(2 * K), e;
  for (size_t v = 0; v < V; ++v) {
    check(mvfit_rig_project(px.data(), nullptr, rig, v, kp3.data(), K), "project");
    for (size_t k = 0; k < K; ++k) {
      const double* o = &kp2d[(v * K + k) * 3];
      if (!(o[2] >= 0.3) || !std::isfinite(px[2 * k])) continue;
      e.push_back(std::hypot(px[2 * k] - o[0], px[2 * k + 1] - o[1]));
    }
  }
  if (all) all->insert(all->end(), e.begin(), e.end());
  return e.empty() ? std::nan("") : median(e);
}

}  // namespace

std::string pose2sim_multi_report(const std::string& dir, const std::string& model_path) {
  Pose2SimDemo d;
  std::string skipped;
  if (!load_pose2sim(dir, d, &skipped, model_path)) return skipped;
  mvfit_model* mp = d.model.get();
  mvfit_layout* lp = d.layout.get();
  mvfit_rig* rp = d.rig.get();
  mvfit_keypoint_sequence* sp = d.seq.get();
  const size_t V = d.views, F = d.frames;
  const std::vector<int32_t>& person = d.person;
  const size_t K = 25;
  const double fps = 60;

  // Single person: `mvfit fit`'s selection, then the fit and the take refinement.
  PipelineOptions o;
  o.fps = fps;
  TakeRunner runner(mp, lp, rp, o);
  std::vector<std::vector<double>> selected;
  std::vector<FrameOut> single = fit_selected(d, runner, &selected);
  runner.finish(single);
  std::string sel_cams;  // views the selection used, per camera
  for (size_t v = 0; v < V; ++v) {
    long c = 0;
    for (size_t f = 0; f < F; ++f) c += person[f * V + v] >= 0;
    const char* name = nullptr;
    check(mvfit_keypoint_sequence_camera_name(&name, sp, v), "camera");
    sel_cams += (v ? ", " : "") + std::string(name) + " " + std::to_string(c);
  }

  // Everyone: the tracker on every detection.
  mvfit_fitter* fp = nullptr;
  check(mvfit_fitter_new(&fp, mp, nullptr), "fitter");
  Fitter fitter(fp);
  check(mvfit_fitter_set_layout(fp, lp), "layout");
  mvfit_tracker_options to = MVFIT_TRACKER_OPTIONS_INIT;
  to.fps = fps;
  mvfit_tracker* tp = nullptr;
  check(mvfit_tracker_new(&tp, rp, fp, &to), "tracker");
  TrackerH tracker(tp);
  std::map<int32_t, std::vector<int>> views_of;  // id -> views each observed frame had
  std::map<int32_t, std::vector<long>> cams_of;  // id -> detections per camera
  for (size_t f = 0; f < F; ++f) {
    std::vector<double> kp;
    std::vector<size_t> counts(V);
    for (size_t v = 0; v < V; ++v) {
      uint32_t n = 0;
      check(mvfit_keypoint_sequence_num_people(&n, sp, f, v), "people");
      counts[v] = n;
      for (uint32_t p = 0; p < n; ++p) {
        std::vector<double> b(K * 3);
        check(mvfit_keypoint_sequence_person(b.data(), b.size(), sp, f, v, p), "person");
        kp.insert(kp.end(), b.begin(), b.end());
      }
    }
    check(mvfit_tracker_add_frame(nullptr, tp, kp.data(), counts.data(), V, K), "tracker frame");
  }
  size_t n = 0;
  check(mvfit_tracker_ids(nullptr, 0, &n, tp), "ids");
  std::vector<int32_t> ids(n);
  check(mvfit_tracker_ids(ids.data(), n, &n, tp), "ids");
  Table tracks({"id", "frames observed", "first - last frame", "views per frame (mean)", "detections per camera"});
  int32_t main_id = -1;
  size_t main_frames = 0;
  for (int32_t id : ids) {
    mvfit_track_info info;
    info.version = MVFIT_TRACK_INFO_VERSION;
    check(mvfit_tracker_track(&info, tp, id), "track");
    std::vector<long> cams(V, 0);
    long views = 0;
    for (size_t f = info.first_frame; f <= info.last_seen; ++f) {
      std::vector<int32_t> det(V);
      check(mvfit_tracker_track_detections(det.data(), V, &n, tp, id, f), "detections");
      for (size_t v = 0; v < V; ++v) cams[v] += det[v] >= 0, views += det[v] >= 0;
    }
    std::string c;
    for (size_t v = 0; v < V; ++v) {
      const char* name = nullptr;
      check(mvfit_keypoint_sequence_camera_name(&name, sp, v), "camera");
      c += (v ? ", " : "") + std::string(name) + " " + std::to_string(cams[v]);
    }
    tracks.row({std::to_string(id), std::to_string(info.frames_observed),
                std::to_string(info.first_frame) + " - " + std::to_string(info.last_seen),
                fmt("%.2f", static_cast<double>(views) / static_cast<double>(info.frames_observed)), c});
    if (info.frames_observed > main_frames) main_frames = info.frames_observed, main_id = id;
    const int rc = mvfit_tracker_refine(nullptr, tp, id, 0, F);
    if (rc != MVFIT_ENODATA) check(rc, "refine");
  }
  // The main person: tracked fit against the single-person fit, frame by frame.
  std::vector<double> dist, rep_single, rep_multi;
  long both = 0;
  for (size_t f = 0; f < F && main_id >= 0; ++f) {
    mvfit_fit_result* r = nullptr;
    if (!single[f].fitted || mvfit_tracker_track_result(&r, tp, main_id, f) != MVFIT_OK) continue;
    Handle<mvfit_fit_result, mvfit_fit_result_free> h(r);
    std::vector<double> kp(3 * K);
    check(mvfit_fit_result_keypoints(r, kp.data(), kp.size(), &n), "keypoints");
    const double* s = single[f].points.data() + 72;
    for (size_t k = 0; k < K; ++k) dist.push_back(std::hypot(kp[3 * k] - s[3 * k], kp[3 * k + 1] - s[3 * k + 1], kp[3 * k + 2] - s[3 * k + 2]));
    reprojection_px(rp, std::vector<double>(s, s + 3 * K), selected[f], V, &rep_single);
    reprojection_px(rp, kp, selected[f], V, &rep_multi);
    ++both;
  }
  double mean = 0;
  for (double x : dist) mean += x / static_cast<double>(dist.size());
  std::ostringstream md;
  md << "\n### Pose2Sim demo: the bystander (multi-person tracker)\n\nEvery detection of the " << F
     << " frames (" << V << " cameras, BODY_25B) through `mvfit_tracker` at the defaults (60 frames/s), each "
        "track's take refined. Tracks:\n\n" << tracks.str()
     << "\nThe main person (id " << main_id << ") against the single-person pipeline (`mvfit fit`'s person "
        "selection, the fit and the take refinement) in the " << both << " frames both fitted: fitted keypoints "
     << fmt("%.1f", 1000 * mean) << " mm apart on average (median " << fmt("%.1f", 1000 * median(dist))
     << " mm); median reprojection error against the selected detections (confidence >= 0.3) "
     << fmt("%.2f", median(rep_multi)) << " px tracked, " << fmt("%.2f", median(rep_single))
     << " px single-person (whose selection used " << sel_cams << ").\n";
  std::fprintf(stderr, "bench_shelf: Pose2Sim multi-person done\n");
  return md.str();
}

}  // namespace shelf
