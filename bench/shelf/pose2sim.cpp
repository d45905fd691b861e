#include "pose2sim.hpp"

#include <cstdio>
#include <filesystem>
#include <sstream>

#include "keypoint_offsets.hpp"

namespace shelf {

bool load_pose2sim(const std::string& dir, Pose2SimDemo& d, std::string* skipped, const std::string& model_path) {
  const std::string calib = dir + "/calibration/Calib_qualisys.toml";
  const std::string pose = dir + "/S00_P00_T01_BalancingTrial/pose";
  if (!std::filesystem::exists(calib) || !std::filesystem::is_directory(pose)) {
    *skipped = "\n_Skipped: " + dir + " is absent (the Pose2Sim demo data is not shipped with mvfit)._\n";
    return false;
  }
  d.model = open_model(model_path);
  mvfit_rig* rp = nullptr;
  check(mvfit_rig_load(&rp, calib.c_str()), calib);
  d.rig.reset(rp);
  mvfit_layout* lp = nullptr;
  check(mvfit_layout_builtin(&lp, "BODY_25B"), "layout");
  d.layout.reset(lp);
  mvfit_keypoint_read_options ro = MVFIT_KEYPOINT_READ_OPTIONS_INIT;
  ro.layout = lp;
  mvfit_keypoint_sequence* sp = nullptr;
  check(mvfit_keypoint_sequence_read_root(&sp, pose.c_str(), &ro), pose);
  d.seq.reset(sp);
  check(mvfit_keypoint_sequence_num_views(&d.views, sp), "views");
  check(mvfit_keypoint_sequence_num_frames(&d.frames, sp), "frames");
  d.person.assign(d.frames * d.views, 0);
  check(mvfit_keypoint_sequence_select_all(d.person.data(), d.person.size(), nullptr, sp, rp, nullptr), "select");
  return true;
}

std::vector<FrameOut> fit_selected(const Pose2SimDemo& d, TakeRunner& runner,
                                   std::vector<std::vector<double>>* kp2d) {
  std::vector<FrameOut> frames;
  for (size_t f = 0; f < d.frames; ++f) {
    std::vector<double> buf(d.views * 25 * 3);
    check(mvfit_keypoint_sequence_frame(buf.data(), buf.size(), d.seq.get(), f, &d.person[f * d.views]), "frame");
    frames.push_back(runner.run(buf));
    kp2d->push_back(std::move(buf));
  }
  runner.finish(frames);  // the take refinement, as `mvfit fit`
  return frames;
}

std::string pose2sim_report(const std::string& dir, const std::string& model_path) {
  Pose2SimDemo d;
  std::string skipped;
  if (!load_pose2sim(dir, d, &skipped, model_path)) return skipped;
  mvfit_model* mp = d.model.get();
  mvfit_layout* lp = d.layout.get();
  mvfit_rig* rp = d.rig.get();
  const size_t V = d.views, F = d.frames;
  PipelineOptions o;
  o.name = "fit, defaults";
  TakeRunner runner(mp, lp, rp, o);
  std::vector<std::vector<double>> kp2d;
  const std::vector<FrameOut> frames = fit_selected(d, runner, &kp2d);
  long fitted = 0;
  for (const auto& fo : frames) fitted += fo.fitted;
  std::ostringstream md;
  md << "\n### Pose2Sim demo: per keypoint (BODY_25B, " << fitted << " of " << F
     << " frames fitted at the defaults)\n\nThe fitted keypoints projected into the " << V
     << " cameras against the detections of confidence >= 0.3 (median over views x frames), the triangulated "
        "keypoints' reprojection as the floor, and the mean offset of the triangulated detections from the "
        "fitted keypoints: in the body frame (the fit's global orientation: x = the person's left, y = up, z = "
        "forward) and, as a component-wise median over frames, in the axes of the joint the keypoint rides on "
        "(what a layout keypoint offset would be), with the median 3D distance between detection and fitted "
        "keypoint without and with that offset.\n\n"
     << keypoint_offset_table(mp, lp, rp, frames, kp2d);
  std::fprintf(stderr, "bench_shelf: Pose2Sim done\n");
  return md.str();
}

}  // namespace shelf
