// What a fit returns: parameters, per-stage diagnostics and fit quality.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/model/model.hpp"

namespace mvfit::fit {

// Each term's final value (weighted, as in the objective).
struct TermValues {
  double prior = 0.0, bone = 0.0, shape = 0.0, keypoints = 0.0, temporal = 0.0, reprojection = 0.0;
  double total() const { return prior + bone + shape + keypoints + temporal + reprojection; }
};

struct StageReport {
  bool ran = false;
  int status = 0;              // Ipopt ApplicationReturnStatus
  std::string status_name;     // e.g. "Solve_Succeeded"
  int iterations = 0;
  double seconds = 0.0;
  double eval_seconds = 0.0;   // inside our callbacks (the rest is Ipopt and its linear solver)
  bool warm_multipliers = false;  // started from given or the previous solve's multipliers
  int presolve_iterations = 0;    // LM pre-solve before Ipopt (lm_presolve.hpp)
  double presolve_seconds = 0.0;
  double objective = 0.0;
  TermValues terms;
  bool rewrapped = false;      // a joint ended beyond pi: solved again from its principal angle (pose_wrap.hpp)
  bool usable() const;         // converged, acceptable or stopped by a limit
};

struct FitResult {
  std::vector<double> betas;   // num_betas
  std::vector<double> pose;    // 3J axis-angle values, joint by joint (joint 0 = global orientation)
  double trans[3] = {0};       // gamma (metres)
  StageReport stage[2];
  StageReport hand_stage;      // fingers and wrists, body held (ran = false: no hands to fit)
  StageReport face_stage;      // jaw (eyes) and expression, body held (ran = false: no face to fit)
  std::vector<double> expression;  // the fitter's num_expression values (zeros unless the face stage ran)
  double triangulation_seconds = 0.0;
  double total_seconds = 0.0;
  MatX3 keypoints;             // fitted model keypoints (K x 3, with trans)
  MatX3 target;                // the 3D keypoints fitted against (K x 3)
  std::vector<double> target_conf;  // their weights: confidence x layout weight (0 = missing)
  std::vector<uint64_t> view_mask;  // 2D fits: per keypoint, the views its triangulation used
  double mpjpe = 0.0;          // metres, mean over keypoints present in the target
  int keypoints_used = 0;
  // Per part (0 body, 1 left hand, 2 right hand, 3 face): mean error (m) over the
  // keypoints used, -1 where none were.
  double part_error[4] = {-1, -1, -1, -1};
  int part_used[4] = {0, 0, 0, 0};
  bool warm = false;           // started from the previous frame
  bool restarted = false;      // the warm fit was poor and a cold fit replaced it
  bool shape_fixed = false;    // beta was held (sequence mode)
  std::string failure;         // empty, or why a stage failed (Ipopt status)
  bool ok() const { return failure.empty(); }
};

}  // namespace mvfit::fit
