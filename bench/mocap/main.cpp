// bench_mocap: realistic-motion accuracy (docs/BENCHMARKS.md, "Realistic motion").
//   bench_mocap [--data FILE] [--max-frames N] [--fps F] [--quick] [--out FILE]
//               [--check-below MM] [--sweep] [--model PATH] [--diagnose]
// Held-out CMU takes (data/mocap/heldout.npz, 30 frames/s) resampled to --fps
// (default 30), at most --max-frames per take (default 240), played by three
// body shapes on the Human3.6M-like rig; two conditions (noise-free exact 2D;
// a detector with 2 px noise, z-buffer occlusion, 3 % outliers, 5 % swapped
// frames); eight variants fitted in sequence mode as the CLI does (--sweep:
// the new defaults + robust triangulation at six prior weights). Writes the
// Markdown tables to --out (default stdout). --check-below MM: exit 1 unless the
// new defaults' noise-free 24-joint MPJPE is below MM and below the old
// defaults' (the CTest smoke test).
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "diagnose.hpp"
#include "mocap_bench.hpp"
#include "report.hpp"

using namespace bench;

int main(int argc, char** argv) {
  std::string data = std::string(MVFIT_MOCAP_DATA) + "/heldout.npz", out_path, model_path;
  int max_frames = 240, fps = 30, max_takes = 0;
  double check_below = 0;
  bool sweep = false, only_take = false, diag = false;
  mvfit::take::TakeOptions take_opts;  // --take NAME=VALUE: the refinement's options for experiments
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "bench_mocap: %s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--data") data = next();
    else if (a == "--max-frames") max_frames = std::atoi(next().c_str());
    else if (a == "--fps") fps = std::atoi(next().c_str());
    else if (a == "--quick") { max_frames = 40; max_takes = 2; }
    else if (a == "--out") out_path = next();
    else if (a == "--check-below") check_below = std::atof(next().c_str());
    else if (a == "--sweep") sweep = true;
    else if (a == "--model") model_path = next();
    else if (a == "--only-take") only_take = true;  // just the refinement rows (I, J), for tuning
    else if (a == "--diagnose") diag = true;  // F and I, and where the detector's errors go (diagnose.hpp)
    else if (a == "--take") {
      const std::string kv = next();
      const size_t eq = kv.find('=');
      const std::string k = kv.substr(0, eq);
      const double v = eq == std::string::npos ? 0.0 : std::atof(kv.c_str() + eq + 1);
      if (k == "pose_acceleration") take_opts.pose_acceleration = v;
      else if (k == "pose_velocity") take_opts.pose_velocity = v;
      else if (k == "trans_acceleration") take_opts.trans_acceleration = v;
      else if (k == "trans_velocity") take_opts.trans_velocity = v;
      else if (k == "reprojection") take_opts.reprojection = v;
      else if (k == "keypoints") take_opts.keypoints = v;
      else if (k == "keypoints_with_2d") take_opts.keypoints_with_2d = v;
      else if (k == "shape") take_opts.shape = v;
      else if (k == "reprojection_sigma_px") take_opts.reprojection_sigma_px = v;
      else if (k == "keypoint_sigma_mm") take_opts.keypoint_sigma_mm = v;
      else if (k == "tol") take_opts.tol = v;
      else if (k == "max_iter") take_opts.max_iter = static_cast<int>(v);
      else if (k == "pose_prior") take_opts.pose_prior = v;
      else if (k == "irls_rounds") take_opts.irls_rounds = static_cast<int>(v);
      else if (k == "learn_offsets") take_opts.learn_offsets = v != 0.0;
      else if (k == "offset_sigma_mm") take_opts.offset_sigma_mm = v;
      else if (k == "offset_bound_mm") take_opts.offset_bound_mm = v;
      else {
        std::fprintf(stderr, "bench_mocap: unknown --take option %s\n", k.c_str());
        return 2;
      }
    } else {
      std::fprintf(stderr, "bench_mocap: unknown argument %s (see bench/mocap/main.cpp)\n", a.c_str());
      return 2;
    }
  }
  std::vector<Take> takes;
  try {
    takes = load_takes(data);
    if (!model_path.empty()) set_body_model(model_path);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_mocap: %s\n", e.what());
    return 1;
  }
  if (fps < 1 || takes.empty() || takes[0].fps % fps != 0) {
    std::fprintf(stderr, "bench_mocap: --fps must divide the takes' %d frames/s\n", takes.empty() ? 0 : takes[0].fps);
    return 2;
  }
  if (max_takes > 0 && static_cast<int>(takes.size()) > max_takes) takes.resize(static_cast<size_t>(max_takes));
  long frames = 0;
  for (Take& t : takes) {
    t = resample(t, t.fps / fps, max_frames);
    frames += static_cast<long>(t.pose.size());
  }
  bench::body_model();  // loaded before anything is timed
  const RigSpec rig = h36m_like_rig();
  // Three bodies (|beta| <= 1.5): the mean, a tall heavy one, a short slim one.
  const std::vector<std::vector<double>> shapes = {
      {0.0}, {1.2, 0.9, -0.4, 0.3, 0.0, -0.2}, {-1.1, -0.8, 0.5, -0.3, 0.2, 0.1}};

  using mvfit::fit::BuiltinPosePrior;
  const auto handtuned = std::make_shared<const BuiltinPosePrior>();
  std::vector<FitVariant> variants;
  auto add = [&](std::string name, bool robust, bool learned, bool new_limits, bool oracle = false,
                 double l1 = 1.0, double l2 = 5.0, bool refine = false) {
    FitVariant v;
    v.name = std::move(name);
    v.options = cli_options(robust);
    v.options.stage1.pose_prior = l1;
    v.options.stage2.pose_prior = l2;
    v.prior = learned ? mvfit::fit::learned_pose_prior() : handtuned;
    v.limits = new_limits ? mvfit::fit::default_joint_limits() : mvfit::fit::legacy_joint_limits();
    v.detector_layout = oracle;
    v.refine = refine;
    v.take = take_opts;
    v.take.fps = fps;
    variants.push_back(v);
  };
  std::vector<size_t> joint_cols;
  if (sweep) {  // lambda_theta (stage 1, stage 2) for the new defaults + robust triangulation
    for (const auto& [l1, l2] : std::vector<std::pair<double, double>>{
             {1, 5}, {1, 2}, {1, 10}, {1, 20}, {0.3, 5}, {3, 5}}) {
      char n[64];
      std::snprintf(n, sizeof n, "λθ %g / %g", l1, l2);
      add(n, true, true, true, false, l1, l2);
    }
  } else if (diag) {
    add("F: per-frame fits at the defaults", true, true, true);
    add("I: F + take refinement (`mvfit fit`'s defaults)", true, true, true, false, 1.0, 5.0, true);
  } else if (only_take) {
    add("F: per-frame fits at the defaults", true, true, true);
    add("I: F + take refinement (`mvfit fit`'s defaults)", true, true, true, false, 1.0, 5.0, true);
    add("J: H + take refinement", true, true, true, true, 1.0, 5.0, true);
    add("L: I + learned keypoint offsets (`--learn-offsets`)", true, true, true, false, 1.0, 5.0, true);
    variants.back().take.learn_offsets = true;
    joint_cols = {0, 1, 2, 3};
  } else {
    add("A: old defaults (hand-tuned prior, old limits)", false, false, false);
    add("B: A + robust triangulation", true, false, false);
    add("C: learned prior, old limits", false, true, false);
    add("D: hand-tuned prior, new limits", false, false, true);
    add("E: learned prior + new limits (new defaults)", false, true, true);
    add("F: E + robust triangulation", true, true, true);
    add("G: B + the detector's hips/neck in the layout (oracle)", true, false, false, true);
    add("H: F + the detector's hips/neck in the layout (oracle)", true, true, true, true);
    add("I: F + take refinement (`mvfit fit`'s defaults)", true, true, true, false, 1.0, 5.0, true);
    add("J: H + take refinement", true, true, true, true, 1.0, 5.0, true);
    add("K: F + the 2D reprojection term per frame (λ2D = 1)", true, true, true);
    variants.back().options.stage2.reprojection = 1.0;
    add("L: I + learned keypoint offsets (`--learn-offsets`)", true, true, true, false, 1.0, 5.0, true);
    variants.back().take.learn_offsets = true;
    joint_cols = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11};
  }

  std::string md;
  char b[512];
  std::snprintf(b, sizeof b, "Held-out takes: %zu (%ld frames at %d frames/s, at most %d per take), %s.\n\n",
                takes.size(), frames, fps, max_frames, rig.name.c_str());
  md += b;
  double noise_free_new = 0, noise_free_old = 0;
  struct Cond {
    const char* title;
    CaptureSpec spec;
  };
  CaptureSpec noisy;
  noisy.detector = {2.0, 0.03, 0.05};
  for (const Cond& c : {Cond{"noise-free (exact 2D, nothing hidden)", CaptureSpec{true, {}}},
                        Cond{"detector: σ = 2 px, z-buffer occlusion, 3 % outliers, 5 % swapped frames", noisy}}) {
    CaptureTotals tot;
    std::string notes;
    const std::vector<Capture> caps = make_captures(takes, shapes, rig, c.spec, 2027, &tot, &notes);
    if (md.find("Detector points") == std::string::npos) md += "Detector points (not the layout's):\n" + notes + "\n";
    md += std::string("#### ") + c.title + "\n\n";
    if (!c.spec.exact) {
      std::snprintf(b, sizeof b,
                    "Observations: %ld in view, %.1f %% occluded (low confidence), %.1f %% gross outliers, %ld "
                    "swapped views.\n\n",
                    tot.det.observed, 100.0 * tot.det.occluded / std::max(1L, tot.det.observed),
                    100.0 * tot.det.outliers / std::max(1L, tot.det.observed), tot.det.swapped_views);
      md += b;
    }
    std::vector<VariantRun> runs;
    for (const FitVariant& v : variants) {
      runs.push_back({v.name, run_fit(caps, rig, v)});
      std::fprintf(stderr, "%s / %s: %.1f mm\n", c.title, v.name.c_str(), summarize(runs.back()).joints_mean);
    }
    if (c.spec.exact && !sweep && !only_take && !diag) {
      noise_free_old = summarize(runs[5]).joints_mean;  // F: the per-frame fits at the defaults
      noise_free_new = summarize(runs[8]).joints_mean;  // I: + the take refinement (`mvfit fit`)
    }
    md += summary_table(runs) + "\n";
    if (!joint_cols.empty()) md += "Per joint (mean, mm):\n\n" + per_joint_table(runs, joint_cols) + "\n";
    if (diag) md += diagnose(caps, rig, runs) + "\n";
  }
  if (out_path.empty()) {
    std::fputs(md.c_str(), stdout);
  } else {
    std::ofstream o(out_path);
    o << md;
    if (!o) {
      std::fprintf(stderr, "bench_mocap: cannot write %s\n", out_path.c_str());
      return 1;
    }
  }
  if (check_below > 0) {
    const bool pass = noise_free_new < check_below && noise_free_new < noise_free_old;
    std::fprintf(stderr, "bench_mocap: noise-free MPJPE `mvfit fit` defaults %.2f mm, per-frame fits %.2f mm, bound %.2f: %s\n",
                 noise_free_new, noise_free_old, check_below, pass ? "pass" : "FAIL");
    return pass ? 0 : 1;
  }
  return 0;
}
