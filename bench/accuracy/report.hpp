// Markdown tables from the benchmark's results.
#pragma once

#include <string>
#include <vector>

#include "runner.hpp"

namespace bench {

struct RunSet {
  RigSpec rig;
  std::vector<Condition> conditions;
  std::vector<Results> results;  // per condition
  std::vector<CaptureStats> stats;
};

// Table 1 per rig and condition (MPJPE of the model joints per motion and the
// mean), then one table per rig with every metric averaged over the motions,
// then the headline ratios.
std::string accuracy_tables(const std::vector<RunSet>& sets, const std::vector<Variant>& variants);

// Timing of every variant in one condition (per rig), from the same runs:
// table rows only; speed_header() is the table's head.
std::string speed_header();
std::string speed_table(const std::vector<RunSet>& sets, const std::vector<Variant>& variants,
                        const std::string& condition_key);

}  // namespace bench
