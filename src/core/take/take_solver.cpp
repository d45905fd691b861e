#include "core/take/take_solver.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

namespace mvfit::take {

namespace {

constexpr double kOnBound = 1e-10;  // as lm_presolve.cpp

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

RefineReport refine(TakeProblem& p, SparseCholesky& chol, const TakeOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  RefineReport rep;
  const SparsePattern& pat = p.pattern();
  if (p.pattern_changed() || chol.n() != p.n()) {
    chol.analyze(pat);
    rep.analyze_seconds = seconds_since(t0);
  }
  const int n = p.n();
  std::vector<double> x, lo, hi, g(static_cast<size_t>(n)), h(static_cast<size_t>(pat.nnz())),
      a(static_cast<size_t>(pat.nnz())), rhs(static_cast<size_t>(n)), step(static_cast<size_t>(n)),
      xt(static_cast<size_t>(n));
  std::vector<char> held(static_cast<size_t>(n));
  p.initial_point(x);
  p.bounds(lo, hi);
  for (int i = 0; i < n; ++i) x[static_cast<size_t>(i)] = std::clamp(x[static_cast<size_t>(i)], lo[static_cast<size_t>(i)], hi[static_cast<size_t>(i)]);
  auto timed = [](double& acc, auto&& fn) {
    const auto t = std::chrono::steady_clock::now();
    auto r = fn();
    acc += seconds_since(t);
    return r;
  };
  double f = timed(rep.eval_seconds, [&] { return p.derivatives(x.data(), g.data(), h.data()); });
  rep.f0 = f;
  rep.stop = "iteration limit";
  double lambda = 1e-4;  // relative to the diagonal, as the per-frame pre-solve
  for (int it = 0; it < o.max_iter && std::isfinite(f); ++it) {
    for (int i = 0; i < n; ++i) {
      const size_t u = static_cast<size_t>(i);
      held[u] = (x[u] - lo[u] <= kOnBound && g[u] > 0.0) || (hi[u] - x[u] <= kOnBound && g[u] < 0.0);
    }
    bool accepted = false;
    for (int tries = 0; tries < 10 && !accepted; ++tries) {
      // The damped system with held variables as identity rows and columns.
      for (int j = 0; j < n; ++j) {
        const int b = pat.colptr[static_cast<size_t>(j)], e = pat.colptr[static_cast<size_t>(j) + 1];
        for (int k = b; k < e; ++k) {
          const int i = pat.rowind[static_cast<size_t>(k)];
          const size_t ku = static_cast<size_t>(k);
          if (held[static_cast<size_t>(i)] || held[static_cast<size_t>(j)])
            a[ku] = i == j ? 1.0 : 0.0;
          else
            a[ku] = i == j ? h[ku] + lambda * std::max(h[ku], 1e-9) : h[ku];
        }
        rhs[static_cast<size_t>(j)] = held[static_cast<size_t>(j)] ? 0.0 : -g[static_cast<size_t>(j)];
      }
      ++rep.factorizations;
      if (!timed(rep.factor_seconds, [&] { return chol.factorize(a.data()); })) {
        lambda *= 10.0;
        continue;
      }
      chol.solve(rhs.data(), step.data());
      for (int i = 0; i < n; ++i) {
        const size_t u = static_cast<size_t>(i);
        xt[u] = std::clamp(x[u] + step[u], lo[u], hi[u]);
      }
      const double ft = timed(rep.eval_seconds, [&] { return p.value(xt.data()); });
      if (std::isfinite(ft) && ft < f) {
        const double rel = (f - ft) / std::max(1.0, std::abs(f));
        x.swap(xt);
        lambda = std::max(lambda / 3.0, 1e-9);
        accepted = true;
        ++rep.iterations;
        f = timed(rep.eval_seconds, [&] { return p.derivatives(x.data(), g.data(), h.data()); });
        if (rel < o.tol) {
          rep.stop = "converged";
          it = o.max_iter;
        }
      } else {
        lambda *= 10.0;
      }
    }
    if (!accepted) {
      rep.stop = "no decrease";  // at a minimum to within rounding, or stuck
      break;
    }
  }
  rep.f = f;
  p.store(x.data());
  rep.seconds = seconds_since(t0);
  return rep;
}

}  // namespace mvfit::take
