// The take problem's gradient at its initial point against central
// differences of its value (shared by the take test suites).
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/take/take_problem.hpp"

namespace take_test {

// The largest |analytic - finite difference| over the variables; *scale gets
// the largest |finite difference| (at least 1).
inline double gradient_error(mvfit::take::TakeProblem& p, double* scale) {
  std::vector<double> x, g(static_cast<size_t>(p.n())), h(static_cast<size_t>(p.pattern().nnz()));
  p.initial_point(x);
  p.derivatives(x.data(), g.data(), h.data());
  double worst = 0;
  *scale = 1;
  for (int i = 0; i < p.n(); ++i) {
    std::vector<double> xp = x, xm = x;
    const double e = 1e-6;
    xp[static_cast<size_t>(i)] += e;
    xm[static_cast<size_t>(i)] -= e;
    const double fd = (p.value(xp.data()) - p.value(xm.data())) / (2 * e);
    worst = std::max(worst, std::abs(fd - g[static_cast<size_t>(i)]));
    *scale = std::max(*scale, std::abs(fd));
  }
  return worst;
}

}  // namespace take_test
