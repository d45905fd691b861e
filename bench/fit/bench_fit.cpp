// bench_fit: fitting speed on synthetic BODY_25 frames (25 keypoints x 4 views,
// 2 px noise) from the embedded default body, one thread (= per core). Every
// configuration below runs in the same process, one after the other, so their
// ratios are measured in one run:
//   cold            54 independent frames (the accuracy test's poses), reset before each
//   warm            a smooth 30 frames/s take through those poses, sequence mode
// each at the defaults, with the shape held / the temporal term, and with the
// solver set-up this library had before (MUMPS and Ipopt's default
// algorithm options; docs/BENCHMARKS.md, "Fitting speed").
//   bench_fit [--frames N] [--repeat R] [--noise PX] [--quick] [--only NAME-PART | =NAME] [--parts]
//             [--tol X] [--acc-tol X] [--acc-iter N] [--obj-change X] [--presolve N] [--presolve-tol X] [--warm-mu X] [--max-iter N]
//             [--lbfgs] [--no-boc] [--mumps] [--reuse] [--ipopt name=value]... [--prior learned|builtin]
// The options after --quick change the base options of every configuration.
// Then the throughput of one process with 1 and 2 threads, dense vs MUMPS.
// Prints a Markdown table: median thread-CPU time per frame, frames/s per core
// (1 / median), mean Ipopt iterations per stage, Ipopt's own time per iteration
// (outside our callbacks), the callbacks' share and the mean keypoint error.
#include <algorithm>
#include <chrono>
#include <ctime>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "common.hpp"
#include "core/fit/fit_2d.hpp"
#include "core/layout/layout.hpp"
#include "io/npz/default_model.hpp"
#include "fit/synth.hpp"

using namespace mvfit;
using namespace mvfit::fit;
using mvfit::bench_fit::cpu_now;
using mvfit::bench_fit::make_sequence;
using mvfit::bench_fit::median;

namespace {

struct Acc {
  std::vector<double> cpu;  // per frame, seconds
  double stage_s = 0, eval_s = 0, err = 0, lm_s = 0;
  int it1 = 0, it2 = 0, lm1 = 0, lm2 = 0, ran1 = 0, not_ok = 0, restarts = 0;
  void add(const FitResult& r, double cpu_s, double err_m) {
    cpu.push_back(cpu_s);
    stage_s += r.stage[0].seconds + r.stage[1].seconds;
    eval_s += r.stage[0].eval_seconds + r.stage[1].eval_seconds;
    it1 += r.stage[0].iterations;
    it2 += r.stage[1].iterations;
    lm1 += r.stage[0].presolve_iterations;
    lm2 += r.stage[1].presolve_iterations;
    lm_s += r.stage[0].presolve_seconds + r.stage[1].presolve_seconds;
    ran1 += r.stage[0].ran;
    err += err_m;
    not_ok += !r.ok();
    restarts += r.restarted;
  }
  void row(const std::string& name) const {
    const double n = static_cast<double>(cpu.size()), med = median(cpu);
    const double per_it = (stage_s - eval_s) / std::max(1, it1 + it2);
    std::printf("| %s | %zu | %.2f | %.0f | %.1f + %.1f (%.2f ms) | %.1f (%d/%zu) | %.1f | %.3f | %.0f %% | %.2f | %d |\n",
                name.c_str(), cpu.size(), 1e3 * med, 1.0 / med, ran1 ? double(lm1) / ran1 : 0.0, lm2 / n,
                1e3 * lm_s / n, ran1 ? double(it1) / ran1 : 0.0, ran1, cpu.size(), it2 / n, 1e3 * per_it,
                100.0 * eval_s / std::max(1e-12, stage_s), 1e3 * err / n, not_ok + restarts);
  }
};

// The set-up before the speed work: no pre-solve, MUMPS, Ipopt's quality-function mu oracle,
// second-order corrections, gradient-based scaling, no stop on objective
// change, primal-only warm starts. (Ipopt's clocks stay interposed: that part
// cannot be switched off inside one process.)
void legacy(FitOptions& o) {
  o.presolve_iter = 0;
  o.dense_solver = false;
  o.warm_multipliers = false;
  o.acceptable_tol = 1e-4;
  o.acceptable_iter = 3;
  o.ipopt_extra.push_back({"mu_oracle", "quality-function"});
  o.ipopt_extra.push_back({"max_soc", "4"});
  o.ipopt_extra.push_back({"nlp_scaling_method", "gradient-based"});
  o.ipopt_extra.push_back({"obj_scaling_factor", "1.0"});
  o.ipopt_extra.push_back({"acceptable_obj_change_tol", "1e20"});
}

struct Config {
  std::string name;
  bool warm;
  std::function<void(FitOptions&)> tweak;
};

}  // namespace

int main(int argc, char** argv) {
  FitOptions base;
  std::string only;  // run only the configurations whose name contains this
  bool run_parts = false;
  int frames = 120, repeat = 1;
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
    else if (a == "--quick") frames = 40;
    else if (a == "--only") only = next();
    else if (a == "--parts") run_parts = true;
    else if (a == "--prior") {
      const std::string v = next();
      if (v != "learned" && v != "builtin") {
        std::fprintf(stderr, "bench_fit: --prior learned|builtin\n");
        return 2;
      }
      if (v == "builtin") bench_fit::bench_prior() = std::make_shared<const fit::BuiltinPosePrior>();
    }
    else if (a == "--lbfgs") base.limited_memory = true;
    else if (a == "--mumps") base.dense_solver = false;
    else if (a == "--reuse") base.reuse_solver = true;
    else if (a == "--presolve") base.presolve_iter = std::atoi(next().c_str());
    else if (a == "--presolve-tol") base.presolve_tol = std::atof(next().c_str());
    else if (a == "--warm-mu") base.warm_mu_init = std::atof(next().c_str());
    else if (a == "--tol") base.tol = std::atof(next().c_str());
    else if (a == "--acc-tol") base.acceptable_tol = std::atof(next().c_str());
    else if (a == "--acc-iter") base.acceptable_iter = std::atoi(next().c_str());
    else if (a == "--obj-change") base.acceptable_obj_change = std::atof(next().c_str());
    else if (a == "--max-iter") base.max_iter_stage1 = base.max_iter_stage2 = std::atoi(next().c_str());
    else if (a == "--no-boc") base.use_boc = false;
    else if (a == "--ipopt") {
      const std::string kv = next();
      const size_t eq = kv.find('=');
      if (eq == std::string::npos) return 2;
      base.ipopt_extra.push_back({kv.substr(0, eq), kv.substr(eq + 1)});
    } else {
      std::fprintf(stderr, "unknown argument %s (see the comment at the top of bench_fit.cpp)\n", a.c_str());
      return 2;
    }
  }
  const Model& m = io::default_model();
  const FitLayout layout = from_layout(builtin_layout("BODY_25"), m);
  if (run_parts) return bench_fit::run_parts(m, layout, base);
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

  const std::vector<Config> configs = {
      {"cold", false, [](FitOptions&) {}},
      {"cold, no BOC", false, [](FitOptions& o) { o.use_boc = false; }},
      {"cold, no pre-solve", false, [](FitOptions& o) { o.presolve_iter = 0; }},
      {"cold, Ipopt after every pre-solve", false, [](FitOptions& o) { o.presolve_certify = false; }},
      {"cold, before (MUMPS, Ipopt defaults)", false, legacy},
      {"warm", true, [](FitOptions&) {}},
      {"warm, no pre-solve", true, [](FitOptions& o) { o.presolve_iter = 0; }},
      {"warm, Ipopt after every pre-solve", true, [](FitOptions& o) { o.presolve_certify = false; }},
      {"warm, shape held after 10 frames", true, [](FitOptions& o) { o.shape_frames = 10; }},
      {"warm, shape held, temporal 1000", true,
       [](FitOptions& o) { o.shape_frames = 10; o.temporal_pose = 1000.0; }},
      {"warm, before (MUMPS, Ipopt defaults)", true, legacy},
  };

  std::printf("bench_fit: BODY_25 (25 keypoints) x 4 views, %.1f px noise, one thread; cold: %zu frames x %d, "
              "warm: %d-frame take (first frame excluded)\n\n", noise, cold.size(), repeat, frames);
  std::printf("| configuration | frames | CPU ms/frame (median) | frames/s per core | LM pre-solve it 1 + 2 (time) | "
              "Ipopt stage 1 it (ran) | Ipopt stage 2 it | Ipopt ms/it | callbacks | keypoint error mm | "
              "failed + cold restarts |\n");
  std::printf("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const Config& c : configs) {
    // "--only =NAME" selects one configuration by its exact name.
    if (!only.empty() && (only[0] == '=' ? c.name != only.substr(1) : c.name.find(only) == std::string::npos))
      continue;
    FitOptions o = base;
    c.tweak(o);
    Fitter fitter(m, o);
    fitter.set_layout(layout);
    fitter.set_pose_prior(bench_fit::bench_prior());
    fitter.fit(cold_pts[0], std::vector<double>(25, 1.0));  // create the Ipopt applications
    Acc acc;
    if (!c.warm) {
      for (int r = 0; r < repeat; ++r)
        for (size_t i = 0; i < cold.size(); ++i) {
          fitter.reset();
          const double c0 = cpu_now();
          const FitResult res = fit_2d(fitter, tri, cold_obs[i].data(), layout.size());
          acc.add(res, cpu_now() - c0, (res.keypoints - cold_pts[i]).rowwise().norm().mean());
        }
    } else {
      fitter.reset();
      for (size_t i = 0; i < seq.size(); ++i) {
        const double c0 = cpu_now();
        const FitResult res = fit_2d(fitter, tri, seq_obs[i].data(), layout.size());
        const double dt = cpu_now() - c0;
        if (std::getenv("BENCH_FIT_VERBOSE"))
          std::fprintf(stderr, "%s frame %zu: it %d+%d %s%s\n", c.name.c_str(), i, res.stage[0].iterations,
                       res.stage[1].iterations, res.stage[1].status_name.c_str(),
                       res.restarted ? " (restarted cold)" : "");
        if (i > 0) acc.add(res, dt, (res.keypoints - seq_pts[i]).rowwise().norm().mean());
      }
    }
    acc.row(c.name);
    std::fflush(stdout);
  }

  // Throughput of one process with 1 and 2 threads (a fitter each, the cold
  // frames split between them), dense solver vs MUMPS (whose solves hold a
  // process-wide lock). Wall time: this needs idle cores to mean anything.
  if (!only.empty()) return 0;
  std::printf("\n| threads | linear solver | frames | wall s | frames/s (process) |\n|---:|---|---:|---:|---:|\n");
  for (bool dense : {true, false})
    for (int threads : {1, 2}) {
      FitOptions o = base;
      o.dense_solver = dense;
      std::vector<std::unique_ptr<Fitter>> fitters;
      for (int t = 0; t < threads; ++t) {
        fitters.push_back(std::make_unique<Fitter>(m, o));
        fitters.back()->set_layout(layout);
        fitters.back()->set_pose_prior(bench_fit::bench_prior());
        fitters.back()->fit(cold_pts[0], std::vector<double>(25, 1.0));
      }
      const int total = 2 * static_cast<int>(cold.size());
      const auto t0 = std::chrono::steady_clock::now();
      std::vector<std::thread> pool;
      for (int t = 0; t < threads; ++t)
        pool.emplace_back([&, t] {
          Triangulator tr(rig);
          for (int i = t; i < total; i += threads) {
            fitters[t]->reset();
            fit_2d(*fitters[t], tr, cold_obs[i % cold.size()].data(), layout.size());
          }
        });
      for (auto& th : pool) th.join();
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::printf("| %d | %s | %d | %.3f | %.0f |\n", threads, dense ? "dense" : "MUMPS", total, wall, total / wall);
    }
  return 0;
}
