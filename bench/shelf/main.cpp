// bench_shelf: accuracy on real detections (issue 11; docs/BENCHMARKS.md,
// "Shelf (real detections)").
//   bench_shelf [--data DIR] [--quick] [--learn-frames N] [--out FILE] [--no-pose2sim] [--no-shelf] [--no-sweep]
//               [--multi-only] [--multi-speed] [--model PATH]
// DIR holds shelf/ and pose2sim-demo/ (default: ../shared/data next to the
// repository). --quick: the first 100 frames, offsets learned on the first 50,
// no temporal sweep. --learn-frames N: offsets learned on actor 0's frames
// 0..N-1 (default 150). --multi-only: only the multi-person sections (Shelf
// with every actor at once, the Pose2Sim bystander). Markdown goes to FILE
// (default: stdout), progress to stderr. --multi-speed: --multi-only without
// its oracle rows and take refinement (association and per-frame fits: speed).
// --model PATH: fit this SMPL-format body .npz instead of the embedded default
// (same layouts and options: compares bodies, docs/BENCHMARKS.md "The default body").
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>

#include "multi_report.hpp"
#include "pose2sim.hpp"
#include "shelf_report.hpp"

int main(int argc, char** argv) {
  std::string data = MVFIT_BENCH_SHARED_DATA, out, model;
  bool quick = false, pose2sim = true, shelf_on = true, sweep = true, multi_only = false, multi_speed = false;
  long learn = 0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "bench_shelf: %s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--data") data = next();
    else if (a == "--quick") quick = true;
    else if (a == "--out") out = next();
    else if (a == "--learn-frames") learn = std::atol(next().c_str());
    else if (a == "--model") model = next();
    else if (a == "--no-pose2sim") pose2sim = false;
    else if (a == "--no-shelf") shelf_on = false;
    else if (a == "--no-sweep") sweep = false;
    else if (a == "--multi-only") multi_only = true;
    else if (a == "--multi-speed") multi_only = multi_speed = true;
    else {
      std::fprintf(stderr, "bench_shelf: unknown argument %s (see bench/shelf/main.cpp)\n", a.c_str());
      return 2;
    }
  }
  std::string md;
  try {
    if (shelf_on) {
      shelf::ShelfArgs sa;
      sa.dir = data + "/shelf";
      sa.model = model;
      if (quick) {
        sa.max_frames = 100;
        sa.learn_frames = 50;
        sa.sweep = false;
      }
      if (learn > 0) sa.learn_frames = learn;
      if (!sweep) sa.sweep = false;
      if (std::filesystem::exists(sa.dir + "/ground_truth.json"))
        md += multi_only ? shelf::shelf_multi_only(sa.dir, sa.max_frames, multi_speed, model) : shelf::shelf_report(sa);
      else
        md += "_Skipped: " + sa.dir + " is absent (Shelf is not shipped with mvfit)._\n";
    }
    if (pose2sim && !multi_only) md += shelf::pose2sim_report(data + "/pose2sim-demo", model);
    if (pose2sim) md += shelf::pose2sim_multi_report(data + "/pose2sim-demo", model);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_shelf: %s\n", e.what());
    return 1;
  }
  if (out.empty()) {
    std::cout << md;
  } else {
    std::ofstream f(out);
    f << md;
    if (!f) {
      std::fprintf(stderr, "bench_shelf: cannot write %s\n", out.c_str());
      return 1;
    }
  }
  return 0;
}
