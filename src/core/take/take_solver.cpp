#include "core/take/take_solver.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>
#include <cstdio>
#include <cstdlib>

namespace mvfit::take {

namespace {

constexpr double kOnBound = 1e-10;  // as lm_presolve.cpp

// Conjugate gradients per step before the factorization is renewed, and the
// relative residual a step is solved to (an inexact Newton step: the
// objective test below decides whether it is taken).
// (20 and 0.3 on bench_take's 300 frames: half the factorizations of 12 and
// 3e-2, and a lower error with three reweighting rounds.)
constexpr int kMaxCg = 20;
constexpr double kCgTol = 0.3;

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// y = A x for the symmetric matrix whose lower triangle is (pattern, values).
void symv(const SparsePattern& p, const std::vector<double>& a, const double* x, double* y) {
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

double dot(const std::vector<double>& u, const std::vector<double>& v) {
  double s = 0.0;
  for (size_t i = 0; i < u.size(); ++i) s += u[i] * v[i];
  return s;
}

}  // namespace

RefineReport refine(TakeProblem& p, SpdFactor& chol, const TakeOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  RefineReport rep;
  const SparsePattern& pat = p.pattern();
  if (p.pattern_changed() || chol.n() != p.n()) {
    chol.analyze(pat);
    rep.analyze_seconds = seconds_since(t0);
  }
  const size_t n = static_cast<size_t>(p.n());
  const size_t nnz = static_cast<size_t>(pat.nnz());
  std::vector<double> x, lo, hi, g(n), h(nnz), a(nnz), rhs(n), step(n), xt(n), r(n), z(n), d(n), q(n);
  std::vector<char> held(n);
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
  bool have_factor = false;

  // The damped system with held variables as identity rows and columns.
  auto build = [&] {
    for (size_t j = 0; j < n; ++j) {
      const int b = pat.colptr[j], e = pat.colptr[j + 1];
      for (int k = b; k < e; ++k) {
        const size_t i = static_cast<size_t>(pat.rowind[static_cast<size_t>(k)]);
        const size_t ku = static_cast<size_t>(k);
        const double damped = i == j ? h[ku] + lambda * std::max(h[ku], 1e-9) : h[ku];
        a[ku] = (held[i] || held[j]) ? (i == j ? damped : 0.0) : damped;
      }
      rhs[j] = held[j] ? 0.0 : -g[j];
    }
  };
  auto factorize = [&] {
    ++rep.factorizations;
    have_factor = timed(rep.factor_seconds, [&] { return chol.factorize(a.data()); });
    return have_factor;
  };
  // The step: preconditioned CG on the current system with the last
  // factorization (of an earlier iterate's system, close to this one) as the
  // preconditioner; when that stops converging quickly, a new factorization,
  // which solves the system outright. Returns false when no factorization of a
  // positive definite system could be had at this damping.
  auto solve_step = [&] {
    struct Timer {  // the step's time less its factorization's
      RefineReport& rep;
      double factor0;
      std::chrono::steady_clock::time_point t = std::chrono::steady_clock::now();
      ~Timer() { rep.solve_seconds += seconds_since(t) - (rep.factor_seconds - factor0); }
    } timer{rep, rep.factor_seconds};
    static const bool no_cg = std::getenv("TAKE_MAXCG") && std::atoi(std::getenv("TAKE_MAXCG")) == 0;
    if (have_factor && !no_cg) {
      std::fill(step.begin(), step.end(), 0.0);
      r = rhs;
      chol.solve(r.data(), z.data());
      d = z;
      double rz = dot(r, z);
      const double r0 = std::sqrt(dot(r, r));
      static const int max_cg = std::getenv("TAKE_MAXCG") ? std::atoi(std::getenv("TAKE_MAXCG")) : kMaxCg;
      for (int k = 0; k < max_cg && r0 > 0.0; ++k) {
        symv(pat, a, d.data(), q.data());
        const double dq = dot(d, q);
        if (!(dq > 0.0)) break;
        const double alpha = rz / dq;
        for (size_t i = 0; i < n; ++i) {
          step[i] += alpha * d[i];
          r[i] -= alpha * q[i];
        }
        if (std::sqrt(dot(r, r)) <= kCgTol * r0) {
          ++rep.cg_steps;
          return true;
        }
        chol.solve(r.data(), z.data());
        const double rz1 = dot(r, z);
        for (size_t i = 0; i < n; ++i) d[i] = z[i] + (rz1 / rz) * d[i];
        rz = rz1;
      }
    }
    if (!factorize()) return false;
    chol.solve(rhs.data(), step.data());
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
      const double ft = timed(rep.eval_seconds, [&] { return p.value(xt.data()); });
      // The reduction the (undamped) Gauss-Newton model predicts for the step
      // taken, for Nielsen's damping update: a steady damping needs fewer
      // rejected trials (each a factorization) than divide-by-3 / times-10.
      for (size_t i = 0; i < n; ++i) d[i] = xt[i] - x[i];
      symv(pat, h, d.data(), q.data());
      double pred = 0.0;
      for (size_t i = 0; i < n; ++i) pred -= d[i] * (g[i] + 0.5 * q[i]);
      const double gain = pred > 0.0 ? (f - ft) / pred : -1.0;
      if (std::getenv("TAKE_TRACE")) { int nh = 0; double sn = 0; for (size_t i = 0; i < n; ++i) { nh += held[i]; sn += step[i]*step[i]; }
        std::fprintf(stderr, "it %d try %d lambda %.3g f %.6g ft %.6g gain %.3f held %d |step| %.3g factored %d cg %d\n", it, tries, lambda, f, ft, gain, nh, std::sqrt(sn), rep.factorizations, rep.cg_steps); }
      if (std::isfinite(ft) && ft < f) {
        const double rel = (f - ft) / std::max(1.0, std::abs(f));
        x.swap(xt);
        const double c = 2.0 * std::min(std::max(gain, 0.0), 1.0) - 1.0;
        lambda = std::max(lambda * std::max(1.0 / 3.0, 1.0 - c * c * c), 1e-9);
        nu = 2.0;
        accepted = true;
        ++rep.iterations;
        if (rel < o.tol) {
          rep.stop = "converged";
          it = o.max_iter;
          f = ft;
        } else {
          f = timed(rep.eval_seconds, [&] { return p.derivatives(x.data(), g.data(), h.data()); });
        }
      } else {
        lambda *= nu;
        nu *= 2.0;
        have_factor = false;  // a much stronger damping: precondition with it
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
