// mvfit fit | triangulate | demo
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>

#include "commands.hpp"
#include "offsets.hpp"
#include "pipeline.hpp"
#include "scene.hpp"
#include "writers.hpp"

namespace mvcli {
namespace {

void check_person(const std::string& p) {
  if (p == "auto" || p == "all") return;
  bool digits = !p.empty() && p.size() < 10 && p.find_first_not_of("0123456789") == std::string::npos;
  if (!digits) die(kUsage, "--person " + p + ": expected all, auto or a person id (0, 1, ...)");
}

int run(const FitArgs& a, bool fit) {
  check_person(a.in.person);
  LayoutPtr layout = load_layout(a.in.layout);
  OutputDir out(a.out.out, a.out.force);
  RigPtr rig = load_rig(a.in.calib);
  ModelPtr model = load_smpl_model(a.in.model);
  OffsetsPtr offsets;
  if (fit && !a.in.offsets.empty()) offsets = load_offsets(a.in.offsets, model.get(), layout.get());
  Capture cap = read_capture(a.in, rig.get(), layout.get());
  RunOptions ro;
  ro.offsets = offsets.get();
  ro.offsets_path = a.in.offsets;
  ro.fit = fit;
  ro.fps = a.out.fps;
  ro.images = a.in.images.empty() ? nullptr : a.in.images.c_str();
  Summary s = run_pipeline(cap, rig.get(), layout.get(), model.get(), a.in, a.out, ro, out, nullptr);
  out.commit();
  std::printf("cameras matched to keypoint folders by %s\n", cap.matched_by.c_str());
  print_summary(s, fit, out.final_path());
  return kOk;
}

struct Acc {
  double kp_sum = 0, joint_sum = 0;
  long kp_n = 0, joint_n = 0, frames = 0;
};

}  // namespace

int run_fit(const FitArgs& a) {
  check_person(a.in.person);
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
  OutputDir out(a.out.out, a.out.force);
  ModelPtr model = load_smpl_model(a.model);
  LayoutPtr layout = load_layout("BODY_25");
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
  in.layout = "BODY_25";
  write_scene_inputs(scene, in.calib, in.keypoints);
  RigPtr rig = load_rig(in.calib);
  Capture cap = read_capture(in, rig.get(), layout.get());
  for (auto& f : cap.folders)  // report paths as they will be after the commit
    f = "input/keypoints/" + f.substr(f.find_last_of('/') + 1);

  RunOptions ro;
  ro.fps = a.fps;
  std::vector<FrameResult> results;
  Summary s = run_pipeline(cap, rig.get(), layout.get(), model.get(), in, a.out, ro, out, &results);

  // Accuracy against the truth, per motion: layout keypoints and SMPL joints.
  std::vector<Acc> acc(scene.motions.size() + 1);
  for (size_t f = 0; f < results.size(); ++f) {
    const FrameResult& r = results[f];
    if (!r.fitted) continue;
    std::vector<double> tj, tk;
    body.evaluate(scene.truth[r.frame], nullptr, &tj, &tk);
    for (Acc* x : {&acc[scene.motion_of_frame[r.frame]], &acc.back()}) {
      x->frames++;
      for (size_t k = 0; k < tk.size() / 3; ++k) {
        if (!std::isfinite(tk[3 * k]) || !std::isfinite(r.model_kp[3 * k])) continue;
        x->kp_sum += std::sqrt(std::pow(tk[3 * k] - r.model_kp[3 * k], 2) + std::pow(tk[3 * k + 1] - r.model_kp[3 * k + 1], 2) +
                               std::pow(tk[3 * k + 2] - r.model_kp[3 * k + 2], 2));
        x->kp_n++;
      }
      for (int j = 0; j < 24; ++j) {
        x->joint_sum += std::sqrt(std::pow(tj[3 * j] - r.joints[3 * j], 2) + std::pow(tj[3 * j + 1] - r.joints[3 * j + 1], 2) +
                                  std::pow(tj[3 * j + 2] - r.joints[3 * j + 2], 2));
        x->joint_n++;
      }
    }
  }
  nlohmann::ordered_json accj = nlohmann::ordered_json::object();
  std::printf("\naccuracy against the known truth (MPJPE):\n");
  std::printf("  %-8s %7s %18s %16s\n", "motion", "frames", "BODY_25 keypoints", "SMPL joints");
  for (size_t m = 0; m <= scene.motions.size(); ++m) {
    const Acc& x = acc[m];
    std::string name = m < scene.motions.size() ? scene.motions[m] : "all";
    double kp = x.kp_n ? 1000 * x.kp_sum / x.kp_n : NAN, jt = x.joint_n ? 1000 * x.joint_sum / x.joint_n : NAN;
    std::printf("  %-8s %7ld %15.1f mm %13.1f mm\n", name.c_str(), x.frames, kp, jt);
    accj[name] = {{"frames", x.frames}, {"mpjpe_keypoints_mm", std::round(kp * 100) / 100},
                  {"mpjpe_joints_mm", std::round(jt * 100) / 100}};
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
