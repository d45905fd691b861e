#include "core/take/take_solver.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

namespace mvfit::take {

namespace {

constexpr double kOnBound = 1e-10;  // as lm_presolve.cpp

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// y = A x for the symmetric matrix whose lower triangle is (pattern, values).
void symv(const SparsePattern& p, const double* a, const double* x, double* y) {
  std::fill(y, y + p.n, 0.0);
  for (int j = 0; j < p.n; ++j) {
    const int b = p.colptr[static_cast<size_t>(j)], e = p.colptr[static_cast<size_t>(j) + 1];
    double yj = a[static_cast<size_t>(b)] * x[j];  // the diagonal comes first
    for (int k = b + 1; k < e; ++k) {
      const int i = p.rowind[static_cast<size_t>(k)];
      const double v = a[static_cast<size_t>(k)];
      y[i] += v * x[j];
      yj += v * x[i];
    }
    y[j] += yj;
  }
}

}  // namespace

RefineReport refine(TakeProblem& p, SpdFactor& chol, const TakeOptions& o, RefineWorkspace& ws) {
  const auto t0 = std::chrono::steady_clock::now();
  RefineReport rep;
  const SparsePattern& pat = p.pattern();
  if (p.pattern_changed() || chol.n() != p.n()) {
    chol.analyze(pat);
    rep.analyze_seconds = seconds_since(t0);
  }
  const size_t n = static_cast<size_t>(p.n());
  const size_t nnz = static_cast<size_t>(pat.nnz());
  RefineWorkspace& w = ws;
  for (std::vector<double>* v : {&w.g, &w.gt, &w.rhs, &w.step, &w.xt, &w.d, &w.q}) v->resize(n);
  w.h.resize(nnz);
  w.held.resize(n);
  std::vector<double> &x = w.x, &lo = w.lo, &hi = w.hi, &g = w.g, &gt = w.gt, &rhs = w.rhs, &step = w.step,
                      &xt = w.xt, &d = w.d, &q = w.q;
  BigArray<double>& h = w.h;
  std::vector<char>& held = w.held;
  p.initial_point(x);
  p.bounds(lo, hi);
  for (size_t i = 0; i < n; ++i) x[i] = std::clamp(x[i], lo[i], hi[i]);
  auto timed = [](double& acc, auto&& fn) {
    const auto t = std::chrono::steady_clock::now();
    auto v = fn();
    acc += seconds_since(t);
    return v;
  };
  double f = timed(rep.eval_seconds, [&] { return p.derivatives(x.data(), g.data(), h.data()); });
  rep.f0 = f;
  rep.stop = "iteration limit";
  double lambda = 1e-3;  // relative to the diagonal
  static const bool trace = std::getenv("MVFIT_TAKE_TRACE") != nullptr;

  // The damped system with held variables decoupled (their rows and columns
  // zero but for the diagonal), formed by the factorization as it gathers
  // each block's values.
  DampedSystem sys;
  sys.pattern = &pat;
  sys.floor = 1e-9;
  sys.held = held.data();
  auto build = [&] {
    sys.h = h.data();
    sys.lambda = lambda;
    for (size_t j = 0; j < n; ++j) rhs[j] = held[j] ? 0.0 : -g[j];
  };
  // Every step is solved outright with a new factorization of its damped
  // system. (Conjugate gradients preconditioned with an earlier iterate's
  // factor, as with CHOLMOD before, needed 20+ iterations at a 1e-2 residual
  // and lost accuracy at 0.3; with the block-banded factor a factorization
  // costs ~8 solves, so it is the cheaper exact step: bench_take.) The
  // factorization's time includes the forward substitution it does on the way.
  auto solve_step = [&] {
    ++rep.factorizations;
    if (!timed(rep.factor_seconds, [&] { return chol.factorize_solve(sys, rhs.data(), step.data()); })) return false;
    return true;
  };

  double nu = 2.0;
  for (int it = 0; it < o.max_iter && std::isfinite(f); ++it) {
    for (size_t i = 0; i < n; ++i)
      held[i] = (x[i] - lo[i] <= kOnBound && g[i] > 0.0) || (hi[i] - x[i] <= kOnBound && g[i] < 0.0);
    bool accepted = false;
    for (int tries = 0; tries < 12 && !accepted; ++tries) {
      build();
      if (!solve_step()) {
        lambda *= nu;
        nu *= 2.0;
        continue;
      }
      for (size_t i = 0; i < n; ++i) xt[i] = std::clamp(x[i] + (held[i] ? 0.0 : step[i]), lo[i], hi[i]);
      // The reduction the (undamped) Gauss-Newton model predicts for the step
      // taken, for Nielsen's damping update: a steady damping needs fewer
      // rejected trials (each a factorization) than divide-by-3 / times-10.
      for (size_t i = 0; i < n; ++i) d[i] = xt[i] - x[i];
      symv(pat, h.data(), d.data(), q.data());
      double pred = 0.0;
      for (size_t i = 0; i < n; ++i) pred -= d[i] * (g[i] + 0.5 * q[i]);
      // Steps are nearly always taken, so the derivatives the next iteration
      // needs are evaluated with the trial's value (one pass over the frames,
      // not two), the Hessian's straight over this one's (one buffer of the
      // pattern's size less to fault in and stream through; a rejected trial
      // re-evaluates it); the last iteration needs the value only.
      const bool last = it + 1 >= o.max_iter;
      const double ft = timed(rep.eval_seconds, [&] {
        return last ? p.value(xt.data()) : p.derivatives(xt.data(), gt.data(), h.data());
      });
      const double gain = pred > 0.0 ? (f - ft) / pred : -1.0;
      if (trace) {
        int nh = 0;
        for (size_t i = 0; i < n; ++i) nh += held[i];
        std::fprintf(stderr, "take LM: it %d try %d lambda %.3g f %.6g -> %.6g gain %.3f held %d\n", it, tries,
                     lambda, f, ft, gain, nh);
      }
      if (std::isfinite(ft) && ft < f) {
        const double rel = (f - ft) / std::max(1.0, std::abs(f));
        x.swap(xt);
        if (!last) g.swap(gt);
        f = ft;
        const double c = 2.0 * std::min(std::max(gain, 0.0), 1.0) - 1.0;
        lambda = std::max(lambda * std::max(1.0 / 3.0, 1.0 - c * c * c), 1e-9);
        nu = 2.0;
        accepted = true;
        ++rep.iterations;
        if (rel < o.tol) {
          rep.stop = "converged";
          it = o.max_iter;
        }
      } else {
        lambda *= nu;
        nu *= 2.0;
        if (!last) timed(rep.eval_seconds, [&] { return p.derivatives(x.data(), g.data(), h.data()); });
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
