// Bound-projected Levenberg-Marquardt over a TakeProblem with a sparse
// Cholesky factorization (block-banded or CHOLMOD): one analysis per pattern,
// one numeric factorization per damping trial.
// Variables on a bound with the gradient pushing outwards are held (their rows
// and columns become the identity, so the pattern never changes); steps are
// projected into the bounds (joint limits, shape bounds) and accepted when they
// lower the objective.
#pragma once

#include <string>
#include <vector>

#include "core/common/big_array.hpp"
#include "core/take/spd_factor.hpp"
#include "core/take/take_problem.hpp"

namespace mvfit::take {

struct RefineReport {
  int iterations = 0;       // accepted steps
  int factorizations = 0;
  double f0 = 0.0, f = 0.0;  // objective before and after
  double seconds = 0.0;      // wall clock of the whole refinement, of which:
  double analyze_seconds = 0.0;   // the factorization's analysis (when the pattern changed)
  double factor_seconds = 0.0;    // numeric factorizations with their solves (SpdFactor::factorize_solve)
  double eval_seconds = 0.0;      // objective, gradient and Hessian evaluations (all threads)
  std::string stop;          // "converged", "iteration limit", "no decrease"
};

// The solver's vectors (a few of the pattern's size), kept from one call to
// the next: a take is refined in rounds and windows of the same size, and
// fresh buffers of tens of MB cost their page faults every time.
struct RefineWorkspace {
  std::vector<double> x, lo, hi, g, gt, rhs, step, xt, d, q;
  BigArray<double> h;  // the Hessian's values: the pattern's size
  std::vector<char> held;
};

// Minimizes p's objective from its initial point and stores the result in its
// frames (and shape). chol is re-analysed when p's pattern changed.
RefineReport refine(TakeProblem& p, SpdFactor& chol, const TakeOptions& options, RefineWorkspace& workspace);

}  // namespace mvfit::take
