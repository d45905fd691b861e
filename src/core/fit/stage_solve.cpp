// One stage solved: the LM pre-solve, then Ipopt (ipopt_stage.hpp).
#include "core/fit/ipopt_stage.hpp"
#include "core/fit/lm_presolve.hpp"

namespace mvfit::fit {

StageReport solve_stage(IpoptStage& solver, StageEnergy& energy, StageSolveInput& in,
                        int presolve_iter, double presolve_tol, std::vector<double>& x) {
  PresolveResult pre;  // outlives the solve: in points into it
  if (presolve_iter > 0) {
    pre = lm_presolve(energy, in.x0, in.lower, in.upper, presolve_iter, presolve_tol);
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

}  // namespace mvfit::fit
