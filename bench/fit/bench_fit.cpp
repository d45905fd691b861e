// bench_fit: fitting speed on synthetic BODY_25 frames (25 keypoints x 4 views,
// 2 px noise) from the embedded mannequin. Single thread = per core.
//   bench_fit [--frames N] [--repeat R] [--noise PX] [--no-reuse] [--lbfgs]
//             [--tol X] [--acc-tol X] [--acc-iter N] [--obj-change X] [--max-iter N]
//             [--no-boc] [--boc-warm] [--shape-frames N] [--no-warm] [--temporal X] [--mumps] [--ipopt name=value]...
// Prints cold and warm frames per second, the time per stage (and how much of
// it is our callbacks vs Ipopt/MUMPS), iterations per stage and accuracy.
#include <chrono>
#include <ctime>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "core/fit/fit_2d.hpp"
#include "core/layout/layout.hpp"
#include "core/model/mannequin.hpp"
#include "fit/synth.hpp"

using namespace mvfit;
using namespace mvfit::fit;

namespace {

// CPU time of this thread: the machine may be shared, so per-core speed is
// frames / thread CPU seconds; wall time is printed too.
double cpu_now() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

struct Acc {
  int frames = 0;
  double tri = 0, s1 = 0, s1e = 0, s2 = 0, s2e = 0, total = 0, err = 0;
  int it1 = 0, it2 = 0, ran1 = 0, not_ok = 0;
  void add(const FitResult& r, double err_m) {
    ++frames;
    tri += r.triangulation_seconds;
    s1 += r.stage[0].seconds;
    s1e += r.stage[0].eval_seconds;
    s2 += r.stage[1].seconds;
    s2e += r.stage[1].eval_seconds;
    it1 += r.stage[0].iterations;
    it2 += r.stage[1].iterations;
    ran1 += r.stage[0].ran;
    total += r.total_seconds;
    err += err_m;
    not_ok += !r.ok();
  }
  void print(const char* name, double wall, double cpu) const {
    const double n = frames;
    std::printf("%s: %.0f frames/s per core (CPU %.3f s for %d frames = %.3f ms/frame; wall %.3f s)\n",
                name, n / cpu, cpu, frames, 1e3 * cpu / n, wall);
    std::printf("  triangulation %.3f ms | stage 1 %.3f ms (callbacks %.3f) %.2f it (ran %d/%d) | "
                "stage 2 %.3f ms (callbacks %.3f) %.2f it\n",
                1e3 * tri / n, 1e3 * s1 / n, 1e3 * s1e / n, ran1 ? double(it1) / ran1 : 0.0, ran1,
                frames, 1e3 * s2 / n, 1e3 * s2e / n, double(it2) / n);
    const double per_it = (s1 - s1e + s2 - s2e) / std::max(1, it1 + it2);
    std::printf("  Ipopt+MUMPS outside callbacks: %.3f ms per iteration; keypoint error %.2f mm; "
                "failed frames %d\n", 1e3 * per_it, 1e3 * err / n, not_ok);
  }
};

// A smooth take: interpolate between consecutive base poses, 30 frames each.
std::vector<synth::Truth> make_sequence(int frames) {
  const std::vector<synth::Truth> keys = synth::make_truths(static_cast<int>(synth::bases().size()), 5);
  std::vector<synth::Truth> out;
  for (int f = 0; f < frames; ++f) {
    const int seg = (f / 30) % static_cast<int>(keys.size() - 1);
    const double a = (f % 30) / 30.0;
    synth::Truth t = keys[static_cast<size_t>(seg)];
    const synth::Truth& b = keys[static_cast<size_t>(seg + 1)];
    for (int i = 3; i < 72; ++i) t.pose[i] = (1 - a) * t.pose[i] + a * b.pose[i];
    t.pose[0] = 0;
    t.pose[1] = 0.02 * f;  // slowly turning
    t.pose[2] = 0;
    t.betas = keys[0].betas;  // one person
    t.trans[0] = 0.3 * std::sin(0.01 * f);
    t.trans[1] = 0.0;
    t.trans[2] = 0.3 * std::cos(0.01 * f);
    out.push_back(t);
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  FitOptions o;
  int frames = 300, repeat = 2;
  double noise = 2.0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "%s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--frames") frames = std::atoi(next().c_str());
    else if (a == "--repeat") repeat = std::atoi(next().c_str());
    else if (a == "--noise") noise = std::atof(next().c_str());
    else if (a == "--no-reuse") o.reuse_solver = false;
    else if (a == "--lbfgs") o.limited_memory = true;
    else if (a == "--mumps") o.dense_solver = false;
    else if (a == "--tol") o.tol = std::atof(next().c_str());
    else if (a == "--acc-tol") o.acceptable_tol = std::atof(next().c_str());
    else if (a == "--acc-iter") o.acceptable_iter = std::atoi(next().c_str());
    else if (a == "--obj-change") o.acceptable_obj_change = std::atof(next().c_str());
    else if (a == "--max-iter") o.max_iter_stage1 = o.max_iter_stage2 = std::atoi(next().c_str());
    else if (a == "--damping") o.gn_damping = std::atof(next().c_str());
    else if (a == "--no-boc") o.use_boc = false;
    else if (a == "--boc-warm") o.boc_when_warm = true;
    else if (a == "--no-warm") o.warm_start = false;
    else if (a == "--temporal") o.temporal_pose = std::atof(next().c_str());
    else if (a == "--shape-frames") o.shape_frames = std::atoi(next().c_str());
    else if (a == "--ipopt") {
      const std::string kv = next();
      const size_t eq = kv.find('=');
      if (eq == std::string::npos) return 2;
      o.ipopt_extra.push_back({kv.substr(0, eq), kv.substr(eq + 1)});
    } else {
      std::fprintf(stderr, "unknown argument %s\n", a.c_str());
      return 2;
    }
  }
  const Model& m = default_model();
  const FitLayout layout = from_layout(builtin_layout("BODY_25"), m);
  ModelKeypoints kp(m, layout, 10);
  const Rig rig = synth::make_rig(4);
  Triangulator tri(rig);
  testing::TestRng rng(7);

  // Inputs prepared up front so only fitting is timed.
  const std::vector<synth::Truth> cold = synth::make_truths(54, 17);
  std::vector<std::vector<double>> cold_obs;
  std::vector<MatX3> cold_pts;
  for (const auto& t : cold) {
    cold_pts.push_back(synth::truth_keypoints(kp, t));
    cold_obs.push_back(synth::project(rig, cold_pts.back(), noise, rng));
  }
  const std::vector<synth::Truth> seq = make_sequence(frames);
  std::vector<std::vector<double>> seq_obs;
  std::vector<MatX3> seq_pts;
  for (const auto& t : seq) {
    seq_pts.push_back(synth::truth_keypoints(kp, t));
    seq_obs.push_back(synth::project(rig, seq_pts.back(), noise, rng));
  }

  Fitter fitter(m, o);
  fitter.set_layout(layout);
  fitter.fit(cold_pts[0], std::vector<double>(25, 1.0));  // create the Ipopt applications

  Acc ca;
  double c0 = cpu_now();
  auto t0 = std::chrono::steady_clock::now();
  for (int r = 0; r < repeat; ++r)
    for (size_t i = 0; i < cold.size(); ++i) {
      fitter.reset();
      const FitResult res = fit_2d(fitter, tri, cold_obs[i].data(), layout.size());
      ca.add(res, (res.keypoints - cold_pts[i]).rowwise().norm().mean());
    }
  const double cold_wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double cold_cpu = cpu_now() - c0;

  Acc wa;
  fitter.reset();
  c0 = cpu_now();
  t0 = std::chrono::steady_clock::now();
  for (size_t i = 0; i < seq.size(); ++i) {
    const FitResult res = fit_2d(fitter, tri, seq_obs[i].data(), layout.size());
    const double e = (res.keypoints - seq_pts[i]).rowwise().norm().mean();
    if (std::getenv("BENCH_FIT_VERBOSE"))
      std::printf("frame %zu: error %.2f mm, mpjpe %.2f mm, it %d+%d %s%s\n", i, 1e3 * e, 1e3 * res.mpjpe,
                  res.stage[0].iterations, res.stage[1].iterations, res.stage[1].status_name.c_str(),
                  res.restarted ? " (restarted cold)" : "");
    if (i > 0) wa.add(res, e);
  }
  const double warm_wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double warm_cpu = cpu_now() - c0;

  std::printf("bench_fit: BODY_25 (25 keypoints) x 4 views, %.1f px noise, 1 thread\n", noise);
  ca.print("cold (reset before every frame)", cold_wall, cold_cpu);
  wa.print("warm (sequence, warm start)", warm_wall, warm_cpu);
  std::printf("  (stage times below are wall-clock; divide by wall/CPU when the machine is loaded)\n");
  return 0;
}
