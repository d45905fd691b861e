// mvfit fit | triangulate | demo
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>

#include "commands.hpp"
#include "frame_source.hpp"
#include "offsets.hpp"
#include "pipeline.hpp"
#include "scene.hpp"
#include "take_outputs.hpp"
#include "writers.hpp"

namespace mvcli {
namespace {

void check_person(const std::string& p) {
  if (p == "auto" || p == "all") return;
  bool digits = !p.empty() && p.size() < 10 && p.find_first_not_of("0123456789") == std::string::npos;
  if (!digits) die(kUsage, "--person " + p + ": expected all, auto or a person id (0, 1, ...)");
}

double since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

int run(const FitArgs& a, bool fit) {
  const auto t0 = std::chrono::steady_clock::now();
  check_person(a.in.person);
  check_take_outputs(a.out);
  LayoutPtr layout = load_layout(a.in.layout);
  OutputDir out(a.out.out, a.out.force);
  RigPtr rig = load_rig(a.in.calib);
  ModelPtr model = load_model(a.in.model);
  OffsetsPtr offsets;
  if (fit && !a.in.offsets.empty()) offsets = load_offsets(a.in.offsets, model.get(), layout.get());
  MarkersPtr markers = fit ? load_markers(a.out.markers, model.get(), layout.get()) : nullptr;
  Capture cap = open_capture(a.in, rig.get(), layout.get());
  RunOptions ro;
  ro.offsets = offsets.get();
  ro.offsets_path = a.in.offsets;
  ro.markers = markers.get();
  ro.fit = fit;
  ro.command = fit ? "fit" : "triangulate";
  ro.fps = a.out.fps;
  ro.images = a.in.images.empty() ? nullptr : a.in.images.c_str();
  ro.read_seconds = since(t0);
  Summary s = run_pipeline(cap, rig.get(), layout.get(), model.get(), a.in, a.out, ro, out, nullptr);
  out.commit();
  std::printf("cameras matched to keypoint folders by %s\n", cap.matched_by.c_str());
  print_summary(s, fit, out.final_path());
  return kOk;
}

struct Acc {
  double kp_sum = 0, joint_sum = 0;
  long kp_n = 0, joint_n = 0, frames = 0;
  double part_sum[4] = {0, 0, 0, 0};  // per mvfit_keypoint_part
  long part_n[4] = {0, 0, 0, 0};
};

// The part of every keypoint when the layout has hands or a face (else empty).
std::vector<int32_t> whole_body_parts(const mvfit_layout* layout) {
  size_t k = 0;
  check(mvfit_layout_parts(nullptr, 0, &k, layout), kInternal, "layout parts");
  std::vector<int32_t> p(k);
  check(mvfit_layout_parts(p.data(), k, &k, layout), kInternal, "layout parts");
  for (int32_t x : p)
    if (x != MVFIT_PART_BODY) return p;
  return {};
}

double dist(const double* a, const double* b) {
  return std::sqrt(std::pow(a[0] - b[0], 2) + std::pow(a[1] - b[1], 2) + std::pow(a[2] - b[2], 2));
}

}  // namespace

int run_fit(const FitArgs& a) {
  check_person(a.in.person);
  // The single-person path has no tracker to cap: say so rather than ignore it.
  if (a.in.person == "auto" && a.in.max_people > 0)
    die(kUsage, "--max-people applies when people are tracked (--person all or an id), not with --person auto");
  return a.in.person == "auto" ? run(a, true) : run_fit_people(a);
}
int run_triangulate(const FitArgs& a) { return run(a, false); }

int run_demo(const DemoArgs& args) {
  DemoArgs a = args;
  if (a.rate > 0) {
    if (a.fps > 0 && a.fps != a.rate) die(kUsage, "--rate is the old name of --fps: give one of them");
    std::fprintf(stderr, "mvfit: note: demo --rate is deprecated: write --fps %g\n", a.rate);
    a.fps = a.rate;
  }
  if (a.fps <= 0) a.fps = 30;
  check_take_outputs(a.out);
  OutputDir out(a.out.out, a.out.force);
  ModelPtr model = load_model(a.model);
  LayoutPtr layout = load_layout(a.layout);
  MarkersPtr markers = load_markers(a.out.markers, model.get(), layout.get());
  BodyEval body(model.get(), layout.get());
  Scene scene = make_scene(model.get(), layout.get(), body, a);
  std::printf("demo: %zu frames (%s) at %.0f fps, 4 cameras, %.1f px noise, %.0f%% misses\n",
              scene.truth.size(), "walk, reach, squat", a.fps, a.noise_px, 100 * a.miss_rate);

  // The generated capture goes to disk as `mvfit fit` reads it, and is read back
  // through the same readers, so the demo runs exactly the `fit` pipeline.
  InputArgs in;
  in.calib = out.file("input/calibration.toml");
  in.keypoints = out.file("input/keypoints/.keep");
  in.keypoints.resize(in.keypoints.size() - 6);
  in.layout = mvfit_layout_name(layout.get());
  in.refine = a.refine;
  write_scene_inputs(scene, in.calib, in.keypoints);
  if (a.capture_only) {
    out.commit();
    std::printf("capture: %s/input (calibration.toml, keypoints/): run `mvfit fit` on it\n", out.final_path().c_str());
    return kOk;
  }
  RigPtr rig = load_rig(in.calib);
  const auto t1 = std::chrono::steady_clock::now();
  Capture cap = open_capture(in, rig.get(), layout.get());
  for (auto& f : cap.folders)  // report paths as they will be after the commit
    f = "input/keypoints/" + f.substr(f.find_last_of('/') + 1);

  // Accuracy against the truth, per motion: layout keypoints and SMPL joints.
  std::vector<Acc> acc(scene.motions.size() + 1);
  const std::vector<int32_t> parts = whole_body_parts(layout.get());
  RunOptions ro;
  ro.fps = a.fps;
  ro.command = "demo";
  ro.markers = markers.get();
  ro.read_seconds = since(t1);
  ro.observe = [&](const FrameResult& r) {
    if (!r.fitted) return;
    std::vector<double> tj, tk;
    body.evaluate(scene.truth[static_cast<size_t>(r.frame)], nullptr, &tj, &tk);
    for (Acc* x : {&acc[static_cast<size_t>(scene.motion_of_frame[static_cast<size_t>(r.frame)])], &acc.back()}) {
      x->frames++;
      for (size_t k = 0; k < tk.size() / 3; ++k) {
        if (!std::isfinite(tk[3 * k]) || !std::isfinite(r.model_kp[3 * k])) continue;
        const double d = dist(&tk[3 * k], &r.model_kp[3 * k]);
        x->kp_sum += d;
        x->kp_n++;
        if (k < parts.size() && parts[k] >= 0 && parts[k] < 4) x->part_sum[parts[k]] += d, x->part_n[parts[k]]++;
      }
      for (size_t j = 0; j < tj.size() / 3; ++j) {
        x->joint_sum += dist(&tj[3 * j], &r.joints[3 * j]);
        x->joint_n++;
      }
    }
  };
  Summary s = run_pipeline(cap, rig.get(), layout.get(), model.get(), in, a.out, ro, out, nullptr);

  nlohmann::ordered_json accj = nlohmann::ordered_json::object();
  std::printf("\naccuracy against the known truth (MPJPE):\n");
  const std::string kp_head = std::string(mvfit_layout_name(layout.get())) + " keypoints";
  const std::string joint_head = std::to_string(body.num_joints()) + " joints";
  const int kw = std::max(18, static_cast<int>(kp_head.size()));  // the keypoints column's width
  std::printf("  %-8s %7s %*s %16s\n", "motion", "frames", kw, kp_head.c_str(), joint_head.c_str());
  for (size_t m = 0; m <= scene.motions.size(); ++m) {
    const Acc& x = acc[m];
    std::string name = m < scene.motions.size() ? scene.motions[m] : "all";
    double kp = x.kp_n ? 1000 * x.kp_sum / x.kp_n : NAN, jt = x.joint_n ? 1000 * x.joint_sum / x.joint_n : NAN;
    std::printf("  %-8s %7ld %*.1f mm %13.1f mm\n", name.c_str(), x.frames, kw - 3, kp, jt);
    accj[name] = {{"frames", x.frames}, {"mpjpe_keypoints_mm", std::round(kp * 100) / 100},
                  {"mpjpe_joints_mm", std::round(jt * 100) / 100}};
    if (parts.empty()) continue;
    // A whole-body layout: the keypoint error per part (null: nothing attached).
    static const char* const part_names[4] = {"body", "left hand", "right hand", "face"};
    nlohmann::ordered_json pj = nlohmann::ordered_json::object();
    std::string line;
    for (int p = 0; p < 4; ++p) {
      const double e = x.part_n[p] ? 1000 * x.part_sum[p] / x.part_n[p] : NAN;
      pj[part_names[p]] = std::isfinite(e) ? nlohmann::ordered_json(std::round(e * 100) / 100) : nullptr;
      char b[64];
      std::snprintf(b, sizeof b, "%s%s %.1f mm", line.empty() ? "" : ", ", part_names[p], e);
      if (std::isfinite(e)) line += b;
    }
    accj[name]["parts_keypoints_mm"] = pj;
    std::printf("  %-8s %s\n", "", line.c_str());
  }
  {
    std::ofstream f(out.file("accuracy.json"));
    f << accj.dump(2) << "\n";
    if (!f) die(kOutput, out.file("accuracy.json") + ": cannot write");
  }
  out.commit();
  std::printf("\n");
  print_summary(s, true, out.final_path());
  return kOk;
}

}  // namespace mvcli
