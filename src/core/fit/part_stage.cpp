#include "core/fit/part_stage.hpp"

#include "core/fit/lm_presolve.hpp"

namespace mvfit::fit {

int gather_part(const std::vector<int>& keys, const MatX3& target, const std::vector<double>& conf, MatX3& part_target,
                std::vector<double>& part_conf) {
  const int n = static_cast<int>(keys.size());
  part_target.resize(n, 3);
  part_conf.assign(static_cast<size_t>(n), 0.0);
  int present = 0;
  for (int i = 0; i < n; ++i) {
    part_target.row(i) = target.row(keys[i]);
    part_conf[i] = conf[keys[i]];
    present += part_conf[i] > 0.0;
  }
  return present;
}

StageSetup part_setup(const StageSetup& common, const FitOptions& options, const MatX3* target,
                      const std::vector<double>* conf, const double* trans) {
  StageSetup s = common;
  s.kind = StageKind::keypoints;
  s.weights = options.stage2;
  s.weights.reprojection = 0.0;
  s.target = target;
  s.conf = conf;
  s.fixed_trans = trans;
  s.prev_trans = nullptr;  // the translation is held: no temporal term on it
  return s;
}

StageReport solve_part_stage(StageEnergy& energy, std::unique_ptr<IpoptStage>& ipopt, const FitOptions& options,
                             StageSolveInput& in, bool warm, std::vector<double>& x) {
  if (!ipopt) ipopt = std::make_unique<IpoptStage>(energy, options, options.max_iter_stage2, kKeypointStageScale);
  in.warm_multipliers = warm && options.warm_multipliers;
  PresolveResult pre;
  if (options.presolve_iter > 0)
    pre = lm_presolve(energy, in.x0, in.lower, in.upper, 2 * options.presolve_iter, options.presolve_tol);
  if (pre.converged) {
    x = pre.x;
    StageReport rep = presolve_report(pre, energy, 0, x);
    rep.status_name = "Presolve_Converged";
    return rep;
  }
  if (options.presolve_iter > 0) in.x0 = pre.x;
  return solve_stage(*ipopt, energy, in, options.presolve_iter, options.presolve_tol, 0.0, x);
}

}  // namespace mvfit::fit
