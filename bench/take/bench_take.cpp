// Whole-take refinement: CPU and memory against the take's length.
//
// Real motion: a held-out CMU take (data/mocap/heldout.npz, 30 frames/s)
// played back and forth on the embedded model as one long take, seen by
// bench/mocap's Human3.6M-like
// rig and detector (2 px noise, z-buffer occlusion, 3 % outliers, 5 % swapped
// frames; the detector's own hips and neck), fitted frame by frame in sequence
// mode as the CLI does (not timed), then refined (a) as one problem and (b) in
// windows, as `mvfit fit` does. Each
// configuration runs in its own child process, so its peak memory is its own.
// Prints a Markdown table: CPU per frame (process CPU time, all threads, /
// frames), wall time, the solver's counts, peak RSS, errors before and after.
//
//   bench_take [--frames 100,1000,10000] [--window 500] [--threads 0] [--quick] [--cholmod] [--no-cuts]
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "core/cholmod/sparse_cholesky.hpp"
#include "core/common/error.hpp"
#include "core/fit/fit_2d.hpp"
#include "core/layout/layout.hpp"
#include "io/npz/default_model.hpp"
#include "core/take/take.hpp"
#include "mocap_bench.hpp"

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

// With BENCH_PERF_CTL naming `perf record --control fifo:CTL -D -1`'s control
// fifo, only the refinement is profiled, not the simulated capture and the
// per-frame fits (most of the run); with BENCH_PERF_CTL=-, the refinement's
// start and end on CLOCK_MONOTONIC go to stderr instead (for `perf record -k
// CLOCK_MONOTONIC` and `perf report --time START,END`, which keeps the
// libraries' symbols that a disabled start loses).
void perf_control(const char* cmd) {
  const char* ctl = std::getenv("BENCH_PERF_CTL");
  if (!ctl) return;
  if (std::strcmp(ctl, "-") == 0) {
    timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    std::fprintf(stderr, "perf %s %ld.%09ld\n", cmd, static_cast<long>(ts.tv_sec), ts.tv_nsec);
    return;
  }
  if (FILE* f = std::fopen(ctl, "w")) {
    std::fprintf(f, "%s\n", cmd);
    std::fclose(f);
  }
}

struct Row {
  int frames = 0, window = 0, threads = 0;
  double cpu_ms_per_frame = 0, wall_s = 0, peak_mb = 0, base_mb = 0;
  int iterations = 0, factorizations = 0, windows = 0;
  double factor_s = 0, eval_s = 0;  // factorizations include their solves (factorize_solve)
  double j_before = 0, j_after = 0;
};

// A continuous take `frames` long: the first held-out take played forwards,
// then backwards, and so on (joining different takes end to end would put a
// jump in the motion at every join, which no real take has).
bench::Take long_take(int frames) {
  const std::vector<bench::Take> takes = bench::load_takes(std::string(MVFIT_MOCAP_DATA) + "/heldout.npz");
  const bench::Take t = bench::resample(takes.at(0), takes.at(0).fps / 30, 0);
  bench::Take out;
  out.name = t.name + " back and forth";
  out.fps = 30;
  const int n = static_cast<int>(t.pose.size());
  for (int f = 0, i = 0, dir = 1; f < frames; ++f) {
    out.pose.push_back(t.pose[static_cast<size_t>(i)]);
    out.trans.push_back(t.trans[static_cast<size_t>(i)]);
    if (i + dir < 0 || i + dir >= n) dir = -dir;
    i += dir;
  }
  return out;
}

bool g_cholmod = false;  // --cholmod: factor with CHOLMOD instead of the block-banded Cholesky
bool g_no_cuts = false;  // --no-cuts: smoothness across every frame pair (TakeOptions::cut_speed = cut_turn = 0)

// Runs one configuration (in the child): fits, then refines and measures.
Row run(int frames, int window, int threads) {
  Row row;
  row.frames = frames;
  row.window = window;
  row.threads = threads;
  const Model& m = io::default_model();
  auto model = std::shared_ptr<const Model>(&m, [](const Model*) {});
  const fit::FitLayout layout = fit::from_layout(builtin_layout("BODY_25"), m);
  const bench::RigSpec rig = bench::h36m_like_rig();
  bench::CaptureSpec spec;
  spec.detector = {2.0, 0.03, 0.05};
  const std::vector<bench::Capture> caps =
      bench::make_captures({long_take(frames)}, {{0.4, -0.3, 0.2}}, rig, spec, 2027, nullptr);
  const bench::Capture& cap = caps[0];
  Triangulator tri(rig.rig);
  fit::Fitter fitter(m, bench::cli_options(true));
  fitter.set_layout(layout);
  take::TakeOptions to;
  to.fps = 30;
  to.threads = threads;
  if (std::getenv("TAKE_MAXIT")) to.max_iter = std::atoi(std::getenv("TAKE_MAXIT"));
  if (std::getenv("TAKE_TOL")) to.tol = std::atof(std::getenv("TAKE_TOL"));
  if (std::getenv("TAKE_PA")) to.pose_acceleration = std::atof(std::getenv("TAKE_PA"));
  if (std::getenv("TAKE_IRLS")) to.irls_rounds = std::atoi(std::getenv("TAKE_IRLS"));
  if (std::getenv("TAKE_LATER")) to.later_max_iter = std::atoi(std::getenv("TAKE_LATER"));
  if (g_cholmod) to.factor = [] { return std::make_unique<mvfit::take::SparseCholesky>(); };
  if (g_no_cuts) to.cut_speed = to.cut_turn = 0.0;
  take::Take tk(model, layout, fitter.shared_pose_prior(), rig.rig.cameras(), to, fitter.num_betas());
  std::vector<fit::FitResult> per_frame;
  per_frame.reserve(static_cast<size_t>(frames));
  for (int f = 0; f < frames; ++f) {
    const std::vector<double>& obs = cap.frames[static_cast<size_t>(f)].obs;
    try {
      per_frame.push_back(fit::fit_2d(fitter, tri, obs.data(), layout.size()));
      tk.add_frame(&per_frame.back(), obs.data(), true);
    } catch (const Error&) {  // a frame the CLI would skip
      per_frame.emplace_back();
      per_frame.back().failure = "skipped";
      tk.add_frame(nullptr, nullptr, true);
    }
  }
  fit::ModelKeypoints joints(m, fit::joints_layout(m), 10);
  auto err = [&](const fit::FitResult& r, int f) {
    fit::KeypointEval a = joints.make_eval();
    joints.evaluate(r.betas.data(), r.pose.data(), r.trans, false, a);
    return (a.points - cap.frames[static_cast<size_t>(f)].joints).rowwise().norm().mean();
  };
  int scored = 0;
  for (int f = 0; f < frames; ++f)
    if (per_frame[static_cast<size_t>(f)].ok()) {
      row.j_before += err(per_frame[static_cast<size_t>(f)], f);
      ++scored;
    }
  row.j_before /= std::max(1, scored);
  std::vector<bool> per_frame_ok(static_cast<size_t>(frames));
  for (int f = 0; f < frames; ++f) per_frame_ok[static_cast<size_t>(f)] = per_frame[static_cast<size_t>(f)].ok();
  per_frame.clear();
  per_frame.shrink_to_fit();
  row.base_mb = peak_mb();

  perf_control("enable");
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
    row.factor_s = r.factor_seconds;
    row.eval_s = r.eval_seconds;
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
      row.factor_s += r.factor_seconds;
      row.eval_s += r.eval_seconds;
      ++row.windows;
      if (done == 0) tk.hold_shape();
      const size_t final_to = to == n ? n : to - overlap;
      take_results(done, final_to);
      done = final_to;
      tk.release(done >= overlap ? done - overlap : 0);  // the next window re-refines the overlap
    }
  }
  row.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
  row.cpu_ms_per_frame = 1e3 * (process_cpu() - c0) / frames;
  perf_control("disable");
  row.peak_mb = peak_mb();
  for (int f = 0; f < frames; ++f)
    if (per_frame_ok[static_cast<size_t>(f)]) row.j_after += err(refined[static_cast<size_t>(f)], f);
  row.j_after /= std::max(1, scored);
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
    else if (a == "--cholmod") g_cholmod = true;
    else if (a == "--no-cuts") g_no_cuts = true;
    else {
      std::fprintf(stderr, "usage: bench_take [--frames 100,1000,10000] [--window 500] [--threads 0] [--quick] [--cholmod] [--no-cuts]\n");
      return 2;
    }
  }
  std::printf("bench_take: a held-out CMU take back and forth on the embedded model, BODY_25 x 4 views (bench/mocap's "
              "detector: 2 px, occlusion, 3 %% outliers, 5 %% swaps), refinement at the defaults%s; CPU = process CPU "
              "time (all threads) / frames; MPJPE over the 24 joints of the frames fitted per frame\n\n",
              g_cholmod ? " but factored with CHOLMOD" : "");
  std::printf("| frames | windows | threads | CPU ms/frame | wall s (factorizations with their solves, evaluations) | LM it | factorizations | peak MB "
              "(before refining) | 24 joints mm (per-frame -> refined) |\n");
  std::printf("|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  std::fflush(stdout);
  for (int n : frames)
    for (int w : {0, window}) {
      const bool whole = w == 0;
      if (!whole && (window <= 0 || window >= n)) continue;  // no windowed run for short takes
      if (whole && w == window && window > 0) continue;
      if (whole && n > 2000) continue;  // one 10 000-frame problem needs GBs: windows only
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
      std::printf("| %d | %d (%s) | %s | %.2f | %.2f (%.2f, %.2f) | %d | %d | %.0f (%.0f) | %.2f -> %.2f |\n",
                  r.frames, r.windows, w ? ("of " + std::to_string(w)).c_str() : "whole take",
                  threads ? std::to_string(threads).c_str() : "auto", r.cpu_ms_per_frame, r.wall_s, r.factor_s, r.eval_s, r.iterations,
                  r.factorizations, r.peak_mb, r.base_mb, 1e3 * r.j_before, 1e3 * r.j_after);
      std::fflush(stdout);
    }
  return 0;
}
