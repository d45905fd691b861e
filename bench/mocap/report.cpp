#include "report.hpp"

#include <cmath>
#include <cstdio>

#include "metrics.hpp"

namespace bench {

const char* const kJointNames[24] = {
    "pelvis", "left_hip", "right_hip", "spine1", "left_knee", "right_knee", "spine2", "left_ankle",
    "right_ankle", "spine3", "left_foot", "right_foot", "neck", "left_collar", "right_collar", "head",
    "left_shoulder", "right_shoulder", "left_elbow", "right_elbow", "left_wrist", "right_wrist",
    "left_hand", "right_hand"};

Summary summarize(const VariantRun& r) {
  Summary s;
  std::vector<double> j, pa, tri, cpu, pj[24];
  for (const auto& cap : r.scores)
    for (const FrameScore& f : cap) {
      ++s.frames;
      cpu.push_back(1e3 * f.cpu_s);
      if (std::isfinite(f.tri_mm)) tri.push_back(f.tri_mm);
      if (!f.ok) {
        ++s.failed;
        continue;
      }
      j.push_back(f.joints_mm);
      pa.push_back(f.pa_mm);
      for (int k = 0; k < 24; ++k) pj[k].push_back(f.per_joint_mm[k]);
    }
  s.joints_mean = mean(j);
  s.joints_median = median(j);
  s.pa_mean = mean(pa);
  s.tri_mean = mean(tri);
  s.cpu_ms_median = median(cpu);
  s.cpu_ms_mean = mean(cpu);
  for (int k = 0; k < 24; ++k) s.per_joint[k] = mean(pj[k]);
  for (int k = 0; k < 22; ++k) s.no_hands_mean += s.per_joint[k] / 22;  // joints 22, 23: the hands
  return s;
}

std::string summary_table(const std::vector<VariantRun>& runs) {
  std::string t =
      "| variant | MPJPE 24 joints (mm) | median (mm) | without the hands (22 joints) | PA-MPJPE (mm) | "
      "triangulation (mm) | CPU ms/frame (median / mean) | failed |\n|---|---|---|---|---|---|---|---|\n";
  for (const VariantRun& r : runs) {
    const Summary s = summarize(r);
    char b[300];
    std::snprintf(b, sizeof b, "| %s | %.1f | %.1f | %.1f | %.1f | %.1f | %.2f / %.2f | %ld / %ld |\n",
                  r.name.c_str(), s.joints_mean, s.joints_median, s.no_hands_mean, s.pa_mean, s.tri_mean,
                  s.cpu_ms_median, s.cpu_ms_mean, s.failed,
                  s.frames);
    t += b;
  }
  return t;
}

std::string per_joint_table(const std::vector<VariantRun>& runs, const std::vector<size_t>& cols) {
  std::string t = "| joint |";
  std::string sep = "|---|";
  std::vector<Summary> s;
  for (size_t c : cols) {
    t += " " + runs[c].name.substr(0, runs[c].name.find(':')) + " |";
    sep += "---|";
    s.push_back(summarize(runs[c]));
  }
  t += "\n" + sep + "\n";
  for (int k = 0; k < 24; ++k) {
    t += std::string("| ") + kJointNames[k] + " |";
    for (const Summary& x : s) {
      char b[32];
      std::snprintf(b, sizeof b, " %.1f |", x.per_joint[k]);
      t += b;
    }
    t += "\n";
  }
  return t;
}

}  // namespace bench
