// One stage solved: the LM pre-solve, then Ipopt unless the pre-solve's point
// already passes Ipopt's acceptable test (ipopt_stage.hpp); again from the
// principal angle when a joint ended beyond pi.
#include <IpReturnCodes.hpp>

#include "core/fit/ipopt_stage.hpp"
#include "core/fit/lm_presolve.hpp"
#include "core/fit/pose_wrap.hpp"

namespace mvfit::fit {

StageReport presolve_report(const PresolveResult& pre, const TermValues& terms, int status) {
  StageReport rep;
  rep.ran = true;
  rep.status = status;
  rep.status_name = ipopt_status_name(status);
  rep.presolve_iterations = pre.iterations;
  rep.presolve_seconds = pre.seconds;
  rep.seconds = 0.0;  // Ipopt's: it did not run
  rep.objective = terms.total();  // StageEnergy::value's
  rep.terms = terms;
  return rep;
}

StageReport presolve_report(const PresolveResult& pre, StageEnergy& energy, int status, const std::vector<double>& x) {
  return presolve_report(pre, energy.terms(x.data()), status);
}

StageReport solve_stage(IpoptStage& solver, StageEnergy& energy, StageSolveInput& in,
                        int presolve_iter, double presolve_tol, double certify_tol, std::vector<double>& x) {
  PresolveResult pre;  // outlives the solve: in points into it
  if (presolve_iter > 0) {
    pre = lm_presolve(energy, in.x0, in.lower, in.upper, presolve_iter, presolve_tol);
    if (certify_tol > 0.0 && pre.converged && pre.dual_inf * solver.objective_scale() <= certify_tol) {
      x = pre.x;
      return presolve_report(pre, energy, Ipopt::Solved_To_Acceptable_Level, x);
    }
    in.x0 = pre.x;
    in.z_lower = &pre.z_lower;
    in.z_upper = &pre.z_upper;
  }
  StageReport rep = solver.solve(in, x);
  rep.presolve_iterations = pre.iterations;
  rep.presolve_seconds = pre.seconds;
  rep.objective = energy.value(x.data());
  rep.terms = energy.terms(x.data());
  return rep;
}

StageReport solve_stage_principal(IpoptStage& solver, StageEnergy& energy, StageSolveInput& in,
                                  const JointLimits& limits, int presolve_iter, double presolve_tol,
                                  double certify_tol, std::vector<double>& x) {
  const StageReport first = solve_stage(solver, energy, in, presolve_iter, presolve_tol, certify_tol, x);
  if (!first.usable() || rewrap_beyond_pi(limits, x.data()) == 0) return first;
  // Once: the principal point is the same rotation (clamped where it leaves the
  // limits); the multipliers of the aliased optimum would mislead Ipopt.
  in.x0 = x;
  in.warm_multipliers = false;
  in.z_lower = in.z_upper = nullptr;  // they pointed into the first solve's pre-solve
  StageReport rep = solve_stage(solver, energy, in, presolve_iter, presolve_tol, certify_tol, x);
  rep.rewrapped = true;
  rep.iterations += first.iterations;
  rep.seconds += first.seconds;
  rep.eval_seconds += first.eval_seconds;
  rep.presolve_iterations += first.presolve_iterations;
  rep.presolve_seconds += first.presolve_seconds;
  return rep;
}

}  // namespace mvfit::fit
