// One stage as an Ipopt problem: a TNLP over a StageEnergy with box bounds and
// no constraints, plus a solver that keeps its IpoptApplication and TNLP alive
// so that later solves of the same structure use ReOptimizeTNLP (no option
// parsing, no re-allocation of Ipopt's structures per frame).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/fit/joint_limits.hpp"
#include "core/fit/options.hpp"
#include "core/fit/result.hpp"
#include "core/fit/lm_presolve.hpp"
#include "core/fit/stage_energy.hpp"

namespace mvfit::fit {

struct StageSolveInput {
  std::vector<double> x0, lower, upper;  // n each
  int max_iter = 100;
  // Start Ipopt from the bound multipliers of this stage's last solve (same
  // structure, previous frame) with a small barrier parameter instead of
  // re-centering: docs/BENCHMARKS.md, "Fitting speed".
  bool warm_multipliers = false;
  // Or start from these multipliers (n each), e.g. a pre-solve's estimate.
  const std::vector<double>* z_lower = nullptr;
  const std::vector<double>* z_upper = nullptr;
};

class IpoptStage {
 public:
  // energy must outlive this object. obj_scale: Ipopt's objective scaling,
  // chosen per stage so a converged objective is of order 1.
  IpoptStage(StageEnergy& energy, const FitOptions& options, int max_iter, double obj_scale);
  ~IpoptStage();
  IpoptStage(const IpoptStage&) = delete;
  IpoptStage& operator=(const IpoptStage&) = delete;

  // Solves from in.x0; x receives the final iterate (clamped into the bounds).
  // Never throws for solver outcomes: they are reported in the StageReport.
  StageReport solve(const StageSolveInput& in, std::vector<double>& x);
  double objective_scale() const { return obj_scale_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  double obj_scale_;
};

// Objective scales: stage 1 ends near 0.5 (bone terms of unit vectors x 100),
// the keypoint stages near 25 keypoints x (5 mm)^2 ~ 600 mm^2.
constexpr double kBoneStageScale = 1.0;
constexpr double kKeypointStageScale = 1e-3;

// One stage: the LM pre-solve (presolve_iter > 0), Ipopt from its point with
// its multiplier estimates, and the report with the final objective and terms
// (stage_solve.cpp). x receives the stage's answer. certify_tol > 0: when the
// pre-solve stopped on presolve_tol (its objective-change test, as Ipopt's
// acceptable_obj_change_tol) and its dual infeasibility, scaled as Ipopt scales
// the objective, is at most certify_tol (Ipopt's acceptable_tol), its point
// already passes Ipopt's acceptable test and is the answer without Ipopt
// (status Solved_To_Acceptable_Level, 0 Ipopt iterations): Ipopt's fixed cost
// per solve is most of a polished stage's (docs/BENCHMARKS.md, "Fitting speed").
StageReport solve_stage(IpoptStage& solver, StageEnergy& energy, StageSolveInput& in, int presolve_iter,
                        double presolve_tol, double certify_tol, std::vector<double>& x);

// solve_stage, and if its answer has a joint beyond pi (pose values 0..limits.size()
// at the front of x; pose_wrap.hpp), that joint rewrapped to its principal angle
// and clamped into the limits, and the stage solved once more from there without
// warm multipliers (report: rewrapped, iterations and times of both solves).
// A stage that ends within pi is solve_stage's, bit for bit.
StageReport solve_stage_principal(IpoptStage& solver, StageEnergy& energy, StageSolveInput& in,
                                  const JointLimits& limits, int presolve_iter, double presolve_tol,
                                  double certify_tol, std::vector<double>& x);

// The report of a stage whose answer is the pre-solve's point x (no Ipopt).
StageReport presolve_report(const PresolveResult& pre, StageEnergy& energy, int status, const std::vector<double>& x);
// The same from the terms' values at the pre-solve's point (a part stage's, PartEnergy::terms).
StageReport presolve_report(const PresolveResult& pre, const TermValues& terms, int status);

// The clock Ipopt times itself with in this process (ipopt_clock.cpp: why).
double ipopt_clock_now();

// Ipopt's ApplicationReturnStatus as text ("Solve_Succeeded", ...).
std::string ipopt_status_name(int status);

}  // namespace mvfit::fit
