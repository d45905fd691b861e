// A projected Levenberg-Marquardt pre-solve of one stage, run before Ipopt.
//
// Why: Ipopt's interior-point method spends ~10 of a stage's ~20 iterations
// lowering its barrier parameter from a re-centred start, even with exact
// Hessians (docs/BENCHMARKS.md, "Fitting speed"). A bound-projected
// Gauss-Newton/LM descent on the same objective costs one Jacobian, one
// Hessian and one 85 x 85 Cholesky per iteration and no barrier; Ipopt then
// starts from its result with multipliers estimated from the gradient and a
// small barrier parameter and only has to certify and polish it. Ipopt's
// answer remains the stage's answer.
#pragma once

#include <vector>

#include "core/fit/stage_energy.hpp"

namespace mvfit::fit {

struct PresolveResult {
  std::vector<double> x;         // inside [lower, upper]
  std::vector<double> z_lower;   // estimated bound multipliers for Ipopt (>= 0)
  std::vector<double> z_upper;
  int iterations = 0;
  bool converged = false;        // stopped by rel_tol (not by max_iter or a failed step)
  double f0 = 0.0, f = 0.0;      // objective at the start and at x
  // Largest |gradient| at x over the variables a step may move (not pinned, not
  // on a bound the gradient pushes against): Ipopt's dual infeasibility there,
  // with the multipliers above, before its objective scaling.
  double dual_inf = 0.0;
  double seconds = 0.0;
};

// Minimizes energy over the box from x0 (clamped into it). Stops when the
// relative objective decrease of an accepted step is below rel_tol, after
// max_iter iterations, or when no damped step decreases the objective.
// A trial step's verdict under the descent's rules (lm_presolve and the part
// stages' part_descent share them): accepted when its objective ft is finite and
// below f (f := ft, lambda /= 3, floored at 1e-7; converged when the relative
// decrease is below rel_tol), else rejected (lambda *= 10).
bool lm_accept(double ft, double rel_tol, double& f, double& lambda, bool& converged);

PresolveResult lm_presolve(StageEnergy& energy, const std::vector<double>& x0,
                           const std::vector<double>& lower, const std::vector<double>& upper,
                           int max_iter, double rel_tol);

}  // namespace mvfit::fit
