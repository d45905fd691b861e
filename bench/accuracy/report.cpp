#include "report.hpp"

#include <cmath>
#include <cstdio>
#include <functional>
#include <sstream>

#include "metrics.hpp"
#include "motions.hpp"

namespace bench {
namespace {

std::string num(double x, const char* f = "%.1f") {
  if (!std::isfinite(x)) return "–";
  char b[64];
  std::snprintf(b, sizeof b, f, x);
  return b;
}

using Getter = std::function<double(const FrameOut&)>;

// Mean over fitted frames of one motion.
double motion_mean(const std::vector<FrameOut>& fr, const Getter& g) {
  std::vector<double> v;
  for (const FrameOut& o : fr)
    if (o.ok) v.push_back(g(o));
  return mean(v);
}

// Mean over motions of the per-motion means (each motion counts the same).
double overall(const std::vector<std::vector<FrameOut>>& per_motion, const Getter& g) {
  std::vector<double> v;
  for (const auto& fr : per_motion) v.push_back(motion_mean(fr, g));
  return mean(v);
}

int failures(const std::vector<std::vector<FrameOut>>& per_motion) {
  int n = 0;
  for (const auto& fr : per_motion)
    for (const FrameOut& o : fr) n += !o.ok;
  return n;
}

std::vector<double> all_of(const std::vector<std::vector<FrameOut>>& per_motion, const Getter& g,
                           bool only_ran1 = false) {
  std::vector<double> v;
  for (const auto& fr : per_motion)
    for (const FrameOut& o : fr)
      if (!only_ran1 || o.ran1) v.push_back(g(o));
  return v;
}

const Getter kJoints = [](const FrameOut& o) { return o.joints_mm; };

}  // namespace

std::string accuracy_tables(const std::vector<RunSet>& sets, const std::vector<Variant>& variants) {
  std::ostringstream md;
  const auto& names = motion_names();
  for (const RunSet& s : sets) {
    md << "### " << s.rig.name << "\n\n";
    for (size_t c = 0; c < s.conditions.size(); ++c) {
      const Results& R = s.results[c];
      const CaptureStats& st = s.stats[c];
      md << "**" << s.conditions[c].detector.label() << "** — MPJPE (mm) of the 24 model joints. "
         << "Detector: " << num(100.0 * st.det.occluded / std::max(1L, st.det.observed), "%.0f")
         << " % of the observations occluded (low confidence), "
         << num(100.0 * st.det.outside / std::max(1L, st.det.observed + st.det.outside), "%.1f")
         << " % outside the image, " << st.det.outliers << " gross outliers, " << st.det.swapped_views
         << " left/right-swapped views in " << st.frames << " frames.\n\n| variant |";
      for (const auto& n : names) md << " " << n << " |";
      md << " **mean** |\n|---|";
      for (size_t i = 0; i <= names.size(); ++i) md << "---:|";
      md << "\n";
      for (size_t vi = 0; vi < variants.size(); ++vi) {
        md << "| " << variants[vi].name << " |";
        for (size_t m = 0; m < names.size(); ++m) md << " " << num(motion_mean(R[vi][m], kJoints)) << " |";
        md << " **" << num(overall(R[vi], kJoints)) << "** |\n";
      }
      md << "\n";
    }
    // Every metric, averaged over the motions.
    md << "All metrics on this rig (mean over the motions; mm; failed = frames not fitted):\n\n"
          "| condition | variant | joints | layout keypoints | PA-MPJPE | vertices | triangulation | "
          "keypoints triangulated | failed | CPU ms/frame (median) |\n"
          "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|\n";
    for (size_t c = 0; c < s.conditions.size(); ++c) {
      const Results& R = s.results[c];
      for (size_t vi = 0; vi < variants.size(); ++vi) {
        md << "| " << (vi == 0 ? s.conditions[c].detector.label() : "") << " | " << variants[vi].name << " | "
           << num(overall(R[vi], kJoints)) << " | "
           << num(overall(R[vi], [](const FrameOut& o) { return o.keypoints_mm; })) << " | "
           << num(overall(R[vi], [](const FrameOut& o) { return o.pa_mm; })) << " | "
           << num(overall(R[vi], [](const FrameOut& o) { return o.vertex_mm; })) << " | "
           << num(overall(R[vi], [](const FrameOut& o) { return o.tri_mm; })) << " | "
           << num(100 * overall(R[vi], [](const FrameOut& o) { return o.tri_share; }), "%.0f") << " % | "
           << failures(R[vi]) << " | "
           << num(1e3 * median(all_of(R[vi], [](const FrameOut& o) { return o.cpu_s; })), "%.2f") << " |\n";
      }
    }
    md << "\n";
  }
  // Headline ratios (same run): mean joint MPJPE of one variant over another.
  md << "Ratios of the mean joint MPJPE (same run; < 1 means the second variant is better):\n\n"
        "| rig | condition | weighted / unweighted | BOC / no BOC | robust / plain | sequence / per-frame |\n"
        "|---|---|---:|---:|---:|---:|\n";
  for (const RunSet& s : sets)
    for (size_t c = 0; c < s.conditions.size(); ++c) {
      const Results& R = s.results[c];
      auto o = [&](size_t vi) { return overall(R[vi], kJoints); };
      md << "| " << s.rig.key << " | " << s.conditions[c].detector.label() << " | " << num(o(1) / o(0), "%.2f")
         << " | " << num(o(2) / o(1), "%.2f") << " | " << num(o(3) / o(2), "%.2f") << " | "
         << num(o(4) / o(3), "%.2f") << " |\n";
    }
  md << "\n";
  return md.str();
}

std::string speed_header() {
  return "| rig | variant | triangulation µs/frame | stage 1 ms | stage 2 ms | CPU ms/frame | frames/s per core "
         "| Ipopt iterations stage 1 | stage 2 | warm frames | cold restarts |\n"
         "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
}

std::string speed_table(const std::vector<RunSet>& sets, const std::vector<Variant>& variants,
                        const std::string& key) {
  std::ostringstream md;
  for (const RunSet& s : sets)
    for (size_t c = 0; c < s.conditions.size(); ++c) {
      if (s.conditions[c].key != key) continue;
      for (size_t vi = 0; vi < variants.size(); ++vi) {
        const auto& R = s.results[c][vi];
        const std::vector<double> cpu = all_of(R, [](const FrameOut& o) { return o.cpu_s; });
        double total = 0;
        for (double x : cpu) total += x;
        int warm = 0, restarts = 0;
        for (const auto& fr : R)
          for (const FrameOut& o : fr) {
            warm += o.warm;
            restarts += o.restarted;
          }
        const std::vector<double> s1 = all_of(R, [](const FrameOut& o) { return o.s1_s; }, true);
        md << "| " << s.rig.key << " | " << variants[vi].name << " | "
           << num(1e6 * median(all_of(R, [](const FrameOut& o) { return o.tri_s; })), "%.0f") << " | "
           << (s1.empty() ? std::string("–") : num(1e3 * median(s1), "%.2f")) << " | "
           << num(1e3 * median(all_of(R, [](const FrameOut& o) { return o.s2_s; })), "%.2f") << " | "
           << num(1e3 * median(cpu), "%.2f") << " | " << num(cpu.size() / total, "%.0f") << " | "
           << (s1.empty() ? std::string("–")
                          : num(mean(all_of(R, [](const FrameOut& o) { return double(o.it1); }, true))))
           << " | " << num(mean(all_of(R, [](const FrameOut& o) { return double(o.it2); }))) << " | " << warm
           << " / " << cpu.size() << " | " << restarts << " |\n";
      }
    }
  return md.str();
}

}  // namespace bench
