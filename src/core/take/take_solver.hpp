// Bound-projected Levenberg-Marquardt over a TakeProblem with CHOLMOD: one
// symbolic analysis per pattern, one numeric factorization per damping trial.
// Variables on a bound with the gradient pushing outwards are held (their rows
// and columns become the identity, so the pattern never changes); steps are
// projected into the bounds (joint limits, shape bounds) and accepted when they
// lower the objective.
#pragma once

#include <string>

#include "core/take/sparse_cholesky.hpp"
#include "core/take/take_problem.hpp"

namespace mvfit::take {

struct RefineReport {
  int iterations = 0;       // accepted steps
  int factorizations = 0;
  int cg_steps = 0;          // steps solved by conjugate gradients on an earlier factorization
  double f0 = 0.0, f = 0.0;  // objective before and after
  double seconds = 0.0;      // wall clock of the whole refinement, of which:
  double analyze_seconds = 0.0;   // CHOLMOD's symbolic analysis (when the pattern changed)
  double factor_seconds = 0.0;    // numeric factorizations
  double eval_seconds = 0.0;      // objective, gradient and Hessian evaluations (all threads)
  double solve_seconds = 0.0;     // solves with the factor and conjugate gradients (less factorizations)
  std::string stop;          // "converged", "iteration limit", "no decrease"
};

// Minimizes p's objective from its initial point and stores the result in its
// frames (and shape). chol is re-analysed when p's pattern changed.
RefineReport refine(TakeProblem& p, SpdFactor& chol, const TakeOptions& options);

}  // namespace mvfit::take
