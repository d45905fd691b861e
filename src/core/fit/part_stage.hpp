// The solve shared by the part stages (hands, face), which free a few values of
// a large variable vector and pin the rest by equal bounds: the LM descent of
// lm_presolve first (up to twice PRESOLVE_ITER steps), Ipopt only when it did
// not converge. Ipopt's fixed cost per solve is most of such a small stage's
// (bench_hands: the descent converges in ~7 steps).
#pragma once

#include <memory>
#include <vector>

#include "core/fit/ipopt_stage.hpp"
#include "core/fit/options.hpp"
#include "core/fit/stage_energy.hpp"

namespace mvfit::fit {

// The rows `keys` of target and conf (a part's keypoints); returns how many are present (conf > 0).
int gather_part(const std::vector<int>& keys, const MatX3& target, const std::vector<double>& conf, MatX3& part_target,
                std::vector<double>& part_conf);

// A part stage's setup: stage 2's (common: prior, temporal terms) keypoint
// objective against the part's rows, without the reprojection term, the
// translation held at trans. The caller sets vars (and what they hold).
StageSetup part_setup(const StageSetup& common, const FitOptions& options, const MatX3* target,
                      const std::vector<double>* conf, const double* trans);

// energy is set up; in holds x0 and the bounds; ipopt is created on first use
// (with max_iter_stage2 and the keypoint stage's scale). x receives the answer.
StageReport solve_part_stage(StageEnergy& energy, std::unique_ptr<IpoptStage>& ipopt, const FitOptions& options,
                             StageSolveInput& in, bool warm, std::vector<double>& x);

}  // namespace mvfit::fit
