// The solve shared by the part stages (hands, face), which free a few values of
// a large variable vector and hold the rest: a projected LM descent over the
// free values alone (part_energy.hpp), one small Cholesky per independent block
// of them, up to twice PRESOLVE_ITER steps; Ipopt over the whole vector, the
// held values pinned by equal bounds, only when it did not converge. Ipopt's
// fixed cost per solve is most of such a small stage's (bench_hands: the
// descent converges in ~5-6 steps from the previous frame's hands).
#pragma once

#include <memory>
#include <vector>

#include "core/fit/ipopt_stage.hpp"
#include "core/fit/lm_presolve.hpp"
#include "core/fit/options.hpp"
#include "core/fit/part_energy.hpp"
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

// The LM descent over the free values: lm_presolve's steps (bound-projected,
// Marquardt damping, the same stopping rules) with the normal equations
// solved block by block (PartEnergy::blocks). x0 inside [lower, upper] (n each).
// The result's multipliers and dual_inf are not estimated (left empty / 0).
PresolveResult part_descent(PartEnergy& energy, const std::vector<double>& x0, const std::vector<double>& lower,
                            const std::vector<double>& upper, int max_iter, double rel_tol);

// s: the stage's setup over the whole vector (energy's and part's); in: x0 and
// the bounds over it, the held values pinned (lower = upper); free: the indices
// that vary (ascending). part.setup is called here. ipopt (over the whole
// vector) is created on first use (with max_iter_stage2 and the keypoint
// stage's scale). x receives the answer (the whole vector).
StageReport solve_part_stage(PartEnergy& part, StageEnergy& energy, std::unique_ptr<IpoptStage>& ipopt,
                             const FitOptions& options, const StageSetup& s, const std::vector<int>& free,
                             StageSolveInput& in, bool warm, std::vector<double>& x);

}  // namespace mvfit::fit
