#include "core/fit/part_stage.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <Eigen/Cholesky>

namespace mvfit::fit {

int gather_part(const std::vector<int>& keys, const MatX3& target, const std::vector<double>& conf, MatX3& part_target,
                std::vector<double>& part_conf) {
  const int n = static_cast<int>(keys.size());
  part_target.resize(n, 3);
  part_conf.assign(static_cast<size_t>(n), 0.0);
  int present = 0;
  for (int i = 0; i < n; ++i) {
    part_target.row(i) = target.row(keys[i]);
    part_conf[i] = conf[keys[i]];
    present += part_conf[i] > 0.0;
  }
  return present;
}

StageSetup part_setup(const StageSetup& common, const FitOptions& options, const MatX3* target,
                      const std::vector<double>* conf, const double* trans) {
  StageSetup s = common;
  s.kind = StageKind::keypoints;
  s.weights = options.stage2;
  s.weights.reprojection = 0.0;
  s.target = target;
  s.conf = conf;
  s.fixed_trans = trans;
  s.prev_trans = nullptr;  // the translation is held: no temporal term on it
  return s;
}

namespace {

constexpr double kOnBound = 1e-10;  // lm_presolve's: on a bound when within this of it

// The damped normal equations' blocks over the moving values (reused between calls).
struct ArrowheadWork {
  std::vector<int> act, bor;                  // a block's / the border's moving values
  std::vector<Eigen::MatrixXd> l, wb;         // per block: its Cholesky factor, L^-1 H(block, border)
  std::vector<Eigen::VectorXd> y;             // per block: L^-1 (-g)
  std::vector<std::vector<int>> acts;
  Eigen::MatrixXd s;                          // the border's Schur complement
  Eigen::VectorXd rb;
};

// L v' = v and L^T v' = v in place (L: the lower triangle of l, m x m). By hand:
// Eigen's triangular solves cost several times more at a finger block's 9 x 9.
void lower_solve(const Eigen::MatrixXd& l, double* v) {
  const int m = static_cast<int>(l.rows());
  for (int p = 0; p < m; ++p) {
    double a = v[p];
    for (int q = 0; q < p; ++q) a -= l(p, q) * v[q];
    v[p] = a / l(p, p);
  }
}

void lower_transpose_solve(const Eigen::MatrixXd& l, double* v) {
  const int m = static_cast<int>(l.rows());
  for (int p = m - 1; p >= 0; --p) {
    double a = v[p];
    for (int q = p + 1; q < m; ++q) a -= l(q, p) * v[q];
    v[p] = a / l(p, p);
  }
}

// (H + lambda diag(H)) step = -g over the moving values (step untouched elsewhere),
// H (lower, row-major n x n) an arrowhead: each block's factor, the border's
// Schur complement S = H_bb - sum W^T W (W = L^-1 H_block,border), then back
// substitution. The full damped system's exact solution. False if not positive definite.
bool solve_arrowhead(const PartEnergy& e, const double* h, const double* g, const std::vector<bool>& moves,
                     double lambda, ArrowheadWork& w, Eigen::VectorXd& step) {
  const int n = e.n();
  auto at = [&](int i, int j) { return i >= j ? h[static_cast<size_t>(i) * n + j] : h[static_cast<size_t>(j) * n + i]; };
  auto damped = [lambda](double d) { return d + lambda * std::max(d, 1e-9); };
  w.bor.clear();
  for (const int i : e.border())
    if (moves[i]) w.bor.push_back(i);
  const int nb = static_cast<int>(w.bor.size());
  w.s.resize(nb, nb);
  w.rb.resize(nb);
  for (int p = 0; p < nb; ++p) {
    w.rb[p] = -g[w.bor[p]];
    for (int q = 0; q <= p; ++q) w.s(p, q) = at(w.bor[p], w.bor[q]);
    w.s(p, p) = damped(w.s(p, p));
  }
  const size_t nblocks = e.blocks().size();
  w.l.resize(nblocks);
  w.wb.resize(nblocks);
  w.y.resize(nblocks);
  w.acts.resize(nblocks);
  for (size_t b = 0; b < nblocks; ++b) {
    std::vector<int>& act = w.acts[b];
    act.clear();
    for (const int i : e.blocks()[b])
      if (moves[i]) act.push_back(i);
    const int m = static_cast<int>(act.size());
    if (m == 0) continue;
    Eigen::MatrixXd& l = w.l[b];
    l.resize(m, m);
    w.y[b].resize(m);
    w.wb[b].resize(m, nb);
    for (int p = 0; p < m; ++p) {
      w.y[b][p] = -g[act[p]];
      for (int q = 0; q <= p; ++q) l(p, q) = at(act[p], act[q]);
      l(p, p) = damped(l(p, p));
      for (int c = 0; c < nb; ++c) w.wb[b](p, c) = at(act[p], w.bor[c]);
    }
    // Unblocked: twice as fast as Eigen's blocked LLT at these sizes (dense_solver.cpp).
    if (Eigen::internal::llt_inplace<double, Eigen::Lower>::unblocked(l) >= 0) return false;
    lower_solve(l, w.y[b].data());
    if (nb == 0) continue;
    const Eigen::MatrixXd& wb = w.wb[b];
    for (int c = 0; c < nb; ++c) lower_solve(l, w.wb[b].col(c).data());
    for (int p = 0; p < nb; ++p) {
      w.rb[p] -= wb.col(p).dot(w.y[b]);
      for (int q = 0; q <= p; ++q) w.s(p, q) -= wb.col(p).dot(wb.col(q));
    }
  }
  if (nb > 0) {
    if (Eigen::internal::llt_inplace<double, Eigen::Lower>::unblocked(w.s) >= 0) return false;
    lower_solve(w.s, w.rb.data());
    lower_transpose_solve(w.s, w.rb.data());
    for (int p = 0; p < nb; ++p) step[w.bor[p]] = w.rb[p];
  }
  for (size_t b = 0; b < nblocks; ++b) {
    const int m = static_cast<int>(w.acts[b].size());
    if (m == 0) continue;
    Eigen::VectorXd& y = w.y[b];
    for (int c = 0; c < nb; ++c) y -= w.rb[c] * w.wb[b].col(c);
    lower_transpose_solve(w.l[b], y.data());
    for (int p = 0; p < m; ++p) step[w.acts[b][p]] = y[p];
  }
  return true;
}

}  // namespace

PresolveResult part_descent(PartEnergy& e, const std::vector<double>& x0, const std::vector<double>& lower,
                            const std::vector<double>& upper, int max_iter, double rel_tol) {
  const auto t0 = std::chrono::steady_clock::now();
  const int n = e.n();
  PresolveResult r;
  r.x.resize(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) r.x[i] = std::clamp(x0[i], lower[i], upper[i]);
  std::vector<double> g(static_cast<size_t>(n)), h(static_cast<size_t>(n) * n), xt(r.x);
  std::vector<bool> moves(static_cast<size_t>(n));
  ArrowheadWork w;
  Eigen::VectorXd step(n);
  double f = e.value(r.x.data());
  r.f0 = f;
  double lambda = 1e-4;  // relative to the diagonal
  for (int it = 0; it < max_iter && std::isfinite(f); ++it) {
    e.linearize(r.x.data(), g.data(), h.data());
    bool any = false;
    for (int i = 0; i < n; ++i) {
      const bool at_lo = r.x[i] - lower[i] <= kOnBound && g[i] > 0.0;
      const bool at_hi = upper[i] - r.x[i] <= kOnBound && g[i] < 0.0;
      moves[i] = upper[i] - lower[i] > kOnBound && !at_lo && !at_hi;
      any = any || moves[i];
    }
    if (!any) break;
    bool accepted = false;
    for (int tries = 0; tries < 8 && !accepted; ++tries) {
      if (!solve_arrowhead(e, h.data(), g.data(), moves, lambda, w, step)) {
        lambda *= 10.0;
        continue;
      }
      for (int i = 0; i < n; ++i) xt[i] = moves[i] ? std::clamp(r.x[i] + step[i], lower[i], upper[i]) : r.x[i];
      if (lm_accept(e.value(xt.data()), rel_tol, f, lambda, r.converged)) {
        r.x = xt;
        accepted = true;
        r.iterations = it + 1;
        if (r.converged) it = max_iter;
      }
    }
    if (!accepted) break;
  }
  r.f = f;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

StageReport solve_part_stage(PartEnergy& part, StageEnergy& energy, std::unique_ptr<IpoptStage>& ipopt,
                             const FitOptions& options, const StageSetup& s, const std::vector<int>& free,
                             StageSolveInput& in, bool warm, std::vector<double>& x) {
  part.setup(s, in.x0, free);  // sets energy up too
  if (!ipopt) ipopt = std::make_unique<IpoptStage>(energy, options, options.max_iter_stage2, kKeypointStageScale);
  in.warm_multipliers = warm && options.warm_multipliers;
  if (options.presolve_iter > 0) {
    const int n = part.n();
    std::vector<double> x0(static_cast<size_t>(n)), lo(static_cast<size_t>(n)), hi(static_cast<size_t>(n));
    for (int i = 0; i < n; ++i) {
      x0[i] = in.x0[free[i]];
      lo[i] = in.lower[free[i]];
      hi[i] = in.upper[free[i]];
    }
    const PresolveResult pre = part_descent(part, x0, lo, hi, 2 * options.presolve_iter, options.presolve_tol);
    part.expand(pre.x.data(), x);
    if (pre.converged) {
      StageReport rep = presolve_report(pre, part.terms(pre.x.data()), 0);
      rep.status_name = "Presolve_Converged";
      return rep;
    }
    in.x0 = x;
  }
  return solve_stage(*ipopt, energy, in, options.presolve_iter, options.presolve_tol, 0.0, x);
}

}  // namespace mvfit::fit
