// Options of the fitter (docs/fitting.md, "Options"). Defaults are the paper's
// weights, which assume millimetres; stage_energy.cpp applies the unit scaling.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace mvfit::fit {

struct StageWeights {
  double pose_prior = 1.0;   // lambda_theta
  double bone = 100.0;       // lambda_bone (stage 1 only)
  double shape = 300.0;      // lambda_beta (stage 2 only)
  double keypoints = 1.0;    // lambda_J: per (mm)^2 of keypoint error (stage 2 only)
  double reprojection = 0.0; // per px^2 of 2D reprojection error and view (stage 2, 2D fits only)
};

struct FitOptions {
  StageWeights stage1{1.0, 100.0, 0.0, 0.0, 0.0};
  StageWeights stage2{5.0, 0.0, 300.0, 1.0, 0.0};
  // Scale of the reprojection term's Cauchy loss (pixels; 0: plain squares).
  double reprojection_sigma_px = 8.0;

  // Temporal term (sequences): lambda_t * |theta - theta_prev|^2 (rad^2) and
  // lambda_tt * |gamma - gamma_prev|^2 (mm^2). 0 disables.
  double temporal_pose = 0.0;
  double temporal_trans = 0.0;

  bool use_boc = true;              // run stage 1
  bool use_confidence = true;       // weight terms by keypoint confidences
  bool robust_triangulation = true;   // drop views that disagree (neutral on clean data)
  double robust_threshold_px = 15.0;
  double min_confidence = 0.05;     // below: a 2D keypoint is ignored

  double shape_bound = 3.0;         // |beta_i| <= shape_bound (and |expression_i|)
  int num_betas = 10;               // <= model.num_betas()

  // Face stage (docs/fitting.md, "Face"): the jaw and the expression against
  // the face keypoints, after the body (held). Runs when the model has a jaw
  // joint or expression directions and the layout attached face keypoints.
  bool fit_face = true;
  int num_expression = 10;          // expression coefficients fitted (<= the model's; 0: jaw only)
  double expression_prior = 3.0;    // lambda_psi: per unit psi^2 (psi ~ N(0, 1)), against lambda_J's mm^2
  bool fit_eyes = false;            // also free the eye joints (few detectors see the gaze)

  // Ipopt.
  int max_iter_stage1 = 60;
  int max_iter_stage2 = 60;
  double tol = 1e-6;                // Ipopt tol (scaled NLP error)
  double acceptable_tol = 1.0;      // scaled (stage 2: 1e-3 per mm^2), with acceptable_obj_change
  int acceptable_iter = 1;
  // Ipopt acceptable_obj_change_tol: also stop once the objective changes by
  // less than this (relative) for acceptable_iter iterations. The stage
  // objectives have long flat valleys (limb twists, spine splits the keypoints
  // do not see) where Gauss-Newton creeps on for tens of iterations without
  // changing the fit: docs/BENCHMARKS.md, "Fitting speed".
  double acceptable_obj_change = 1e-4;
  double max_cpu_time = 10.0;       // seconds per stage
  bool limited_memory = false;      // L-BFGS instead of Gauss-Newton + prior Hessians
  double gn_damping = 0.0;          // >0: Levenberg-Marquardt-style bound on GN's omitted curvature (bench: slower)
  bool dense_solver = true;         // dense Cholesky/Bunch-Kaufman instead of MUMPS (dense_solver.hpp)
  bool reuse_solver = false;        // ReOptimizeTNLP on the same application
  int print_level = 0;              // Ipopt print_level (0 = silent)
  // Extra Ipopt options "name" -> "value" (benchmark experiments; numeric
  // values are parsed as numbers, integers as integers).
  std::vector<std::pair<std::string, std::string>> ipopt_extra;

  // Sequences.
  bool warm_start = true;           // start from the previous frame's result
  bool boc_when_warm = false;       // run stage 1 on warm frames too
  int presolve_iter = 15;           // > 0: projected LM pre-solve of each stage before Ipopt (lm_presolve.hpp)
  double presolve_tol = 1e-4;       // the pre-solve stops when a step lowers f by less than this, relatively
  // A pre-solve that stopped on presolve_tol at a point whose scaled dual
  // infeasibility is <= acceptable_tol passes Ipopt's acceptable test already:
  // it is the stage's answer and Ipopt does not run (solve_stage).
  bool presolve_certify = true;
  bool warm_multipliers = true;     // warm frames also start from the last bound multipliers (Ipopt warm start)
  double warm_mu_init = 1e-6;       // Ipopt mu_init for such warm starts (cold: 0.1)
  double warm_restart_mpjpe = 0.05; // warm fit worse than this (m), or rewrapped past pi: also fit cold, keep the better (0: never)
  int shape_frames = 0;             // >0: average beta over the first N frames, then hold it

  // Returns an empty string if valid, else what is wrong.
  std::string check() const;
};

}  // namespace mvfit::fit
