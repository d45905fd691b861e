// bench_accuracy: the accuracy benchmark of issue 6 (docs/BENCHMARKS.md).
//   bench_accuracy [--frames N] [--quick] [--rig all|he3|h36m4] [--real-frames N]
//                  [--no-real] [--no-synthetic] [--data DIR] [--out DIR]
// Synthetic captures of the embedded default body (8 motions, 2 rigs, 4 detector
// conditions) fitted with the 5 variants of the paper's Table 1, then the
// Pose2Sim demo. Writes, into --out (default: the current folder),
// accuracy-<rig>.md, speed-<rig>.md (table rows), info-<rig>.txt (peak RSS in
// MB, seconds) and real.md: Markdown that scripts/bench assembles into
// docs/BENCHMARKS.md. One process per rig lets scripts/bench use both cores
// (fits within a process share one Ipopt/MUMPS lock). Progress goes to stderr.
#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "io/npz/default_model.hpp"
#include "real_data.hpp"
#include "report.hpp"

using namespace bench;

namespace {

void write(const std::string& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
  if (!out) {
    std::fprintf(stderr, "bench_accuracy: cannot write %s\n", path.c_str());
    std::exit(1);
  }
}

}  // namespace

int main(int argc, char** argv) {
  int frames = 10, real_frames = 100;
  bool synthetic = true, real = true;
  std::string out_dir = ".", rig_key = "all", data = MVFIT_BENCH_SHARED_DATA;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "bench_accuracy: %s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--frames") frames = std::atoi(next().c_str());
    else if (a == "--quick") { frames = 3; real_frames = 20; }
    else if (a == "--real-frames") real_frames = std::atoi(next().c_str());
    else if (a == "--rig") rig_key = next();
    else if (a == "--no-real") real = false;
    else if (a == "--no-synthetic") synthetic = false;
    else if (a == "--data") data = next();
    else if (a == "--out") out_dir = next();
    else {
      std::fprintf(stderr, "bench_accuracy: unknown argument %s (see bench/accuracy/main.cpp)\n", a.c_str());
      return 2;
    }
  }
  if (frames < 2 || real_frames < 1 || (rig_key != "all" && rig_key != "he3" && rig_key != "h36m4")) {
    std::fprintf(stderr, "bench_accuracy: --frames must be >= 2, --real-frames >= 1, --rig all|he3|h36m4\n");
    return 2;
  }
  mvfit::io::default_model();  // load the default body before anything is timed

  const std::vector<Variant> variants = table1_variants(std::max(2, std::min(10, frames / 2)));
  // sigma 0 / 2 / 5 px with the full detector (occlusion, 3 % gross outliers,
  // a swapped view in 8 % of the frames), and sigma 2 px without gross errors.
  const std::vector<Condition> conds = {
      {"s0g", {0.0, 0.03, 0.08}}, {"s2g", {2.0, 0.03, 0.08}}, {"s5g", {5.0, 0.03, 0.08}}, {"s2c", {2.0, 0.0, 0.0}}};
  uint64_t seed = 2026;
  for (const RigSpec& rig : {humaneva_like_rig(), h36m_like_rig()}) {
    const uint64_t rig_seed = seed;
    seed += 100;
    if (!synthetic || (rig_key != "all" && rig_key != rig.key)) continue;
    const auto t0 = std::chrono::steady_clock::now();
    RunSet s{rig, conds, {}, {}};
    for (size_t c = 0; c < conds.size(); ++c) {
      CaptureStats st;
      s.results.push_back(run_condition(rig, conds[c], variants, frames, rig_seed + c, &st));
      s.stats.push_back(st);
    }
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    write(out_dir + "/accuracy-" + rig.key + ".md", accuracy_tables({s}, variants));
    write(out_dir + "/speed-" + rig.key + ".md", speed_table({s}, variants, "s2g"));
    rusage ru{};
    getrusage(RUSAGE_SELF, &ru);
    char info[128];
    std::snprintf(info, sizeof info, "%s %.1f %.0f\n", rig.key.c_str(), ru.ru_maxrss / 1024.0, secs);
    write(out_dir + "/info-" + rig.key + ".txt", info);
  }
  if (synthetic) write(out_dir + "/speed-head.md", speed_header());
  if (real) write(out_dir + "/real.md", real_data_report(data + "/pose2sim-demo", real_frames));
  std::fprintf(stderr, "bench_accuracy: results in %s\n", out_dir.c_str());
  return 0;
}
