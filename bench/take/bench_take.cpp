// Whole-take refinement: CPU and memory against the take's length.
//
// A smooth synthetic take of the embedded model (bench/fit's sequence: the test
// poses in turn, slowly turning and walking), BODY_25 projected into 4 cameras
// with 2 px noise, fitted frame by frame in sequence mode (not timed), then
// refined (a) as one problem and (b) in windows, as `mvfit fit` does. Each
// configuration runs in its own child process, so its peak memory is its own.
// Prints a Markdown table: CPU per frame (process CPU time, all threads, /
// frames), wall time, the solver's counts, peak RSS, errors before and after.
//
//   bench_take [--frames 100,1000,10000] [--window 500] [--threads 0] [--quick]
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "../fit/common.hpp"
#include "core/fit/fit_2d.hpp"
#include "core/model/mannequin.hpp"
#include "core/take/take.hpp"

using namespace mvfit;

namespace {

double process_cpu() {
  rusage u;
  getrusage(RUSAGE_SELF, &u);
  return u.ru_utime.tv_sec + 1e-6 * u.ru_utime.tv_usec + u.ru_stime.tv_sec + 1e-6 * u.ru_stime.tv_usec;
}

double peak_mb() {
  rusage u;
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024.0;  // kilobytes on Linux
}

struct Row {
  int frames = 0, window = 0, threads = 0;
  double cpu_ms_per_frame = 0, wall_s = 0, peak_mb = 0, base_mb = 0;
  int iterations = 0, factorizations = 0, cg = 0, windows = 0;
  double kp_before = 0, kp_after = 0, j_before = 0, j_after = 0;
};

// Runs one configuration (in the child): fits, then refines and measures.
Row run(int frames, int window, int threads) {
  Row row;
  row.frames = frames;
  row.window = window;
  row.threads = threads;
  const Model& m = default_model();
  auto model = std::shared_ptr<const Model>(&m, [](const Model*) {});
  const fit::FitLayout layout = fit::from_layout(builtin_layout("BODY_25"), m);
  const Rig rig = synth::make_rig(4);
  Triangulator tri(rig);
  fit::FitOptions fo;
  fo.shape_frames = 10;  // as the CLI
  fit::Fitter fitter(m, fo);
  fitter.set_layout(layout);
  fit::ModelKeypoints kp(m, layout, 10), joints(m, fit::joints_layout(m.parents), 10);
  take::TakeOptions to;
  to.fps = 30;
  to.threads = threads;
  if (std::getenv("TAKE_MAXIT")) to.max_iter = std::atoi(std::getenv("TAKE_MAXIT"));
  if (std::getenv("TAKE_TOL")) to.tol = std::atof(std::getenv("TAKE_TOL"));
  if (std::getenv("TAKE_PA")) to.pose_acceleration = std::atof(std::getenv("TAKE_PA"));
  if (std::getenv("TAKE_PV")) to.pose_velocity = std::atof(std::getenv("TAKE_PV"));
  if (std::getenv("TAKE_RP")) to.reprojection = std::atof(std::getenv("TAKE_RP"));
  take::Take tk(model, layout, std::make_shared<fit::BuiltinPosePrior>(), rig.cameras(), to, 10);
  const std::vector<synth::Truth> truth = bench_fit::make_sequence(frames);
  testing::TestRng rng(7);
  std::vector<fit::FitResult> per_frame;
  per_frame.reserve(static_cast<size_t>(frames));
  for (int f = 0; f < frames; ++f) {
    const std::vector<double> obs = synth::project(rig, synth::truth_keypoints(kp, truth[static_cast<size_t>(f)]), 2.0, rng);
    per_frame.push_back(fit::fit_2d(fitter, tri, obs.data(), layout.size()));
    tk.add_frame(&per_frame.back(), obs.data(), true);
  }
  auto err = [&](fit::ModelKeypoints& which, const fit::FitResult& r, const synth::Truth& t) {
    fit::KeypointEval a = which.make_eval(), b = which.make_eval();
    which.evaluate(r.betas.data(), r.pose, r.trans, false, a);
    which.evaluate(t.betas.data(), t.pose, t.trans, false, b);
    return (a.points - b.points).rowwise().norm().mean();
  };
  for (int f = 0; f < frames; ++f) {
    row.kp_before += err(kp, per_frame[static_cast<size_t>(f)], truth[static_cast<size_t>(f)]) / frames;
    row.j_before += err(joints, per_frame[static_cast<size_t>(f)], truth[static_cast<size_t>(f)]) / frames;
  }
  per_frame.clear();
  per_frame.shrink_to_fit();
  row.base_mb = peak_mb();

  const double c0 = process_cpu();
  const auto w0 = std::chrono::steady_clock::now();
  std::vector<fit::FitResult> refined(static_cast<size_t>(frames));
  auto take_results = [&](size_t a, size_t b) {
    for (size_t f = a; f < b; ++f) refined[f] = tk.result(f);
  };
  if (window <= 0 || window >= frames) {
    const take::RefineReport r = tk.refine(0, static_cast<size_t>(frames));
    row.iterations = r.iterations;
    row.factorizations = r.factorizations;
    row.cg = r.cg_steps;
    row.windows = 1;
    take_results(0, static_cast<size_t>(frames));
  } else {  // as the CLI: windows with a 30-frame overlap, shape from the first
    const size_t overlap = 30, W = static_cast<size_t>(window), n = static_cast<size_t>(frames);
    size_t done = 0;
    while (done < n) {
      const size_t from = done >= overlap ? done - overlap : 0;
      const size_t to = std::min(n, from + W);
      const take::RefineReport r = tk.refine(from, to);
      row.iterations += r.iterations;
      row.factorizations += r.factorizations;
      row.cg += r.cg_steps;
      ++row.windows;
      if (done == 0) tk.hold_shape();
      const size_t final_to = to == n ? n : to - overlap;
      take_results(done, final_to);
      done = final_to;
      tk.release(done);
    }
  }
  row.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
  row.cpu_ms_per_frame = 1e3 * (process_cpu() - c0) / frames;
  row.peak_mb = peak_mb();
  for (int f = 0; f < frames; ++f) {
    row.kp_after += err(kp, refined[static_cast<size_t>(f)], truth[static_cast<size_t>(f)]) / frames;
    row.j_after += err(joints, refined[static_cast<size_t>(f)], truth[static_cast<size_t>(f)]) / frames;
  }
  return row;
}

std::vector<int> parse_list(const char* s) {
  std::vector<int> v;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) v.push_back(std::atoi(item.c_str()));
  return v;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<int> frames = {100, 1000, 10000};
  int window = 500, threads = 0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--frames" && i + 1 < argc) frames = parse_list(argv[++i]);
    else if (a == "--window" && i + 1 < argc) window = std::atoi(argv[++i]);
    else if (a == "--threads" && i + 1 < argc) threads = std::atoi(argv[++i]);
    else if (a == "--quick") frames = {100, 300};
    else {
      std::fprintf(stderr, "usage: bench_take [--frames 100,1000,10000] [--window 500] [--threads 0] [--quick]\n");
      return 2;
    }
  }
  std::printf("bench_take: BODY_25 x 4 views, 2 px noise, refinement at the defaults; CPU = process CPU time "
              "(all threads) / frames\n\n");
  std::printf("| frames | windows | threads | CPU ms/frame | wall s | LM it | factorizations | CG steps | peak MB "
              "(before refining) | keypoints mm (per-frame -> refined) | 24 joints mm |\n");
  std::printf("|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  std::fflush(stdout);
  for (int n : frames)
    for (int w : {0, window}) {
      if (w == window && (window <= 0 || window >= n)) continue;
      if (w == 0 && n > 2000) continue;  // one 10 000-frame problem needs GBs: windows only
      int fd[2];
      if (pipe(fd) != 0) return 1;
      const pid_t pid = fork();
      if (pid == 0) {
        close(fd[0]);
        const Row r = run(n, w, threads);
        if (write(fd[1], &r, sizeof r) != static_cast<ssize_t>(sizeof r)) _exit(1);
        _exit(0);
      }
      close(fd[1]);
      Row r;
      const ssize_t got = read(fd[0], &r, sizeof r);
      close(fd[0]);
      int status = 0;
      waitpid(pid, &status, 0);
      if (got != static_cast<ssize_t>(sizeof r) || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        std::printf("| %d | %s | failed |\n", n, w ? std::to_string(w).c_str() : "one");
        continue;
      }
      std::printf("| %d | %d (%s) | %s | %.2f | %.2f | %d | %d | %d | %.0f (%.0f) | %.2f -> %.2f | %.2f -> %.2f |\n",
                  r.frames, r.windows, w ? ("of " + std::to_string(w)).c_str() : "whole take",
                  threads ? std::to_string(threads).c_str() : "auto", r.cpu_ms_per_frame, r.wall_s, r.iterations,
                  r.factorizations, r.cg, r.peak_mb, r.base_mb, 1e3 * r.kp_before, 1e3 * r.kp_after, 1e3 * r.j_before,
                  1e3 * r.j_after);
      std::fflush(stdout);
    }
  return 0;
}
