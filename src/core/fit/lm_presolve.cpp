#include "core/fit/lm_presolve.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include <Eigen/Cholesky>

namespace mvfit::fit {

namespace {

// A variable sits on a bound when within this of it (radians, betas, metres).
constexpr double kOnBound = 1e-10;

}  // namespace

bool lm_accept(double ft, double rel_tol, double& f, double& lambda, bool& converged) {
  if (!(std::isfinite(ft) && ft < f)) {
    lambda *= 10.0;
    return false;
  }
  const double rel = (f - ft) / std::max(1.0, std::abs(f));
  f = ft;
  lambda = std::max(lambda / 3.0, 1e-7);
  converged = rel < rel_tol;
  return true;
}

PresolveResult lm_presolve(StageEnergy& e, const std::vector<double>& x0,
                           const std::vector<double>& lower, const std::vector<double>& upper,
                           int max_iter, double rel_tol) {
  const auto t0 = std::chrono::steady_clock::now();
  const int n = static_cast<int>(x0.size());
  PresolveResult r;
  r.x.resize(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) r.x[i] = std::clamp(x0[i], lower[i], upper[i]);
  Eigen::VectorXd g(n), xt(n);
  Eigen::MatrixXd h(n, n), a(n, n);
  std::vector<int> free_idx, coupled, single;
  double f = e.value(r.x.data());
  r.f0 = f;
  double lambda = 1e-4;  // relative to the diagonal
  for (int it = 0; it < max_iter && std::isfinite(f); ++it) {
    e.gradient(r.x.data(), g.data());
    // Lower triangle, row-major: entry (i, j), j <= i, at h.data()[i * n + j],
    // which is hl(j, i) in this column-major view.
    e.hessian_lower(r.x.data(), h.data());
    // Free variables: not on a bound with the gradient pushing outwards, nor
    // pinned (lower = upper: the hand stage's body).
    free_idx.clear();
    for (int i = 0; i < n; ++i) {
      if (upper[i] - lower[i] <= kOnBound) continue;
      const bool at_lo = r.x[i] - lower[i] <= kOnBound && g[i] > 0.0;
      const bool at_hi = upper[i] - r.x[i] <= kOnBound && g[i] < 0.0;
      if (!at_lo && !at_hi) free_idx.push_back(i);
    }
    if (free_idx.empty()) break;
    // Free variables that no other free variable couples to (in BODY_25: the
    // wrists and hands, which no keypoint sees, under the diagonal built-in
    // prior) take a scalar step; the Cholesky is then 73 instead of 85 wide.
    coupled.clear();
    single.clear();
    for (const int i : free_idx) {
      bool c = false;
      for (const int j : free_idx)
        if (j != i && (j < i ? h(j, i) : h(i, j)) != 0.0) {
          c = true;
          break;
        }
      (c ? coupled : single).push_back(i);
    }
    const int m = static_cast<int>(coupled.size());
    bool accepted = false;
    for (int tries = 0; tries < 8 && !accepted; ++tries) {
      // The damped diagonal (Marquardt: lambda relative to the curvature).
      auto damped = [lambda](double d) { return d + lambda * std::max(d, 1e-9); };
      a.resize(m, m);
      Eigen::VectorXd df(m);
      for (int p = 0; p < m; ++p) {
        df[p] = -g[coupled[p]];
        for (int q = 0; q <= p; ++q) a(p, q) = h(coupled[q], coupled[p]);  // coupled[q] <= coupled[p]
        a(p, p) = damped(a(p, p));
      }
      bool pd = true;
      for (const int i : single) pd = pd && damped(h(i, i)) > 0.0;
      // Unblocked: twice as fast as Eigen's blocked LLT at this size (dense_solver.cpp).
      if (!pd || (m > 0 && Eigen::internal::llt_inplace<double, Eigen::Lower>::unblocked(a) >= 0)) {
        lambda *= 10.0;
        continue;
      }
      if (m > 0) {
        a.triangularView<Eigen::Lower>().solveInPlace(df);
        a.triangularView<Eigen::Lower>().transpose().solveInPlace(df);
      }
      for (int i = 0; i < n; ++i) xt[i] = r.x[i];
      for (int p = 0; p < m; ++p) {
        const int i = coupled[p];
        xt[i] = std::clamp(r.x[i] + df[p], lower[i], upper[i]);
      }
      for (const int i : single)
        xt[i] = std::clamp(r.x[i] - g[i] / damped(h(i, i)), lower[i], upper[i]);
      if (lm_accept(e.value(xt.data()), rel_tol, f, lambda, r.converged)) {
        for (int i = 0; i < n; ++i) r.x[i] = xt[i];
        accepted = true;
        r.iterations = it + 1;
        if (r.converged) it = max_iter;
      }
    }
    if (!accepted) break;
  }
  r.f = f;
  // Multipliers for Ipopt: the gradient at active bounds, tiny elsewhere.
  e.gradient(r.x.data(), g.data());
  r.z_lower.assign(static_cast<size_t>(n), 0.0);
  r.z_upper.assign(static_cast<size_t>(n), 0.0);
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(g[i])) r.dual_inf = std::numeric_limits<double>::infinity();
    const double gi = std::isfinite(g[i]) ? g[i] : 0.0;  // never hand Ipopt a NaN multiplier
    const bool lo = r.x[i] - lower[i] <= kOnBound, hi = upper[i] - r.x[i] <= kOnBound;
    if (lower[i] > -1e19) r.z_lower[i] = lo ? std::max(gi, 1e-8) : 1e-8;
    if (upper[i] < 1e19) r.z_upper[i] = hi ? std::max(-gi, 1e-8) : 1e-8;
    const bool held = (lo && gi > 0.0) || (hi && gi < 0.0) || upper[i] - lower[i] <= kOnBound;
    if (!held) r.dual_inf = std::max(r.dual_inf, std::abs(gi));
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace mvfit::fit
