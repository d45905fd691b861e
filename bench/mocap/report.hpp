// Markdown tables of the realistic-motion benchmark.
#pragma once

#include <string>
#include <vector>

#include "mocap_bench.hpp"

namespace bench {

extern const char* const kJointNames[24];  // SMPL's joint order

struct VariantRun {
  std::string name;
  std::vector<std::vector<FrameScore>> scores;  // [capture][frame]
};

struct Summary {
  double joints_mean = 0, no_hands_mean = 0, joints_median = 0, pa_mean = 0, tri_mean = 0, cpu_ms_median = 0, cpu_ms_mean = 0;
  double per_joint[24] = {0};
  long frames = 0, failed = 0;
};
Summary summarize(const VariantRun& r);

// One row per variant: 24-joint MPJPE mean / median, PA-MPJPE, triangulation, CPU.
std::string summary_table(const std::vector<VariantRun>& runs);
// One row per joint, one column per chosen variant.
std::string per_joint_table(const std::vector<VariantRun>& runs, const std::vector<size_t>& columns);

}  // namespace bench
