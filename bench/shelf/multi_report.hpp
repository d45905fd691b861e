// The multi-person section of the Shelf benchmark (docs/BENCHMARKS.md,
// "Shelf, every actor at once"): PCP, mean error, identity switches and speed
// of the tracker on all detections, beside the oracle-assignment rows.
#pragma once

#include <string>
#include <vector>

#include "evaluate.hpp"

namespace shelf {

// An oracle-assignment variant to show beside the tracker's rows.
struct OracleRow {
  std::string name;
  const std::vector<ActorRun>* runs;  // per actor
  Predictor pcp, mean;                // the predictors of its PCP and mean-error cells
};

// speed_only: without the take refinement's row (and its run).
std::string multi_report(const ShelfData& d, const mvfit_model* model, const std::vector<OracleRow>& oracle,
                         bool speed_only = false);

// Only this section (bench_shelf --multi-only), with its three oracle rows;
// speed_only (--multi-speed): without the oracle rows and the take refinement.
std::string shelf_multi_only(const std::string& dir, long max_frames, bool speed_only = false,
                             const std::string& model_path = "");

// The Pose2Sim demo's bystander (dir: the pose2sim-demo folder).
std::string pose2sim_multi_report(const std::string& dir, const std::string& model_path = "");

}  // namespace shelf
