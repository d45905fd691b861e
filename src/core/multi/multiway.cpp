// Multi-way matching (see multiway.hpp).
#include "core/multi/multiway.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <tuple>

#include "core/common/error.hpp"

namespace mvfit::multi {

namespace {

struct UnionFind {
  std::vector<int> parent, size;
  explicit UnionFind(int n) : parent(static_cast<size_t>(n)), size(static_cast<size_t>(n), 1) {
    std::iota(parent.begin(), parent.end(), 0);
  }
  int find(int i) {
    while (parent[static_cast<size_t>(i)] != i) i = parent[static_cast<size_t>(i)] = parent[static_cast<size_t>(parent[static_cast<size_t>(i)])];
    return i;
  }
  void unite(int a, int b) {
    a = find(a), b = find(b);
    if (a == b) return;
    if (size[static_cast<size_t>(a)] < size[static_cast<size_t>(b)]) std::swap(a, b);
    parent[static_cast<size_t>(b)] = a;
    size[static_cast<size_t>(a)] += size[static_cast<size_t>(b)];
  }
};

// Groups of indices by root, each ascending, groups ordered by their first index.
std::vector<std::vector<int>> groups(UnionFind& uf, const std::vector<int>& nodes) {
  std::vector<std::vector<int>> out;
  std::vector<int> slot(uf.parent.size(), -1);
  for (int i : nodes) {
    const int r = uf.find(i);
    if (slot[static_cast<size_t>(r)] < 0) {
      slot[static_cast<size_t>(r)] = static_cast<int>(out.size());
      out.emplace_back();
    }
    out[static_cast<size_t>(slot[static_cast<size_t>(r)])].push_back(i);
  }
  return out;
}

// True when the pairs with affinity >= alpha already form disjoint cliques,
// each with at most one detection per view; c then holds them. That partition
// is the optimum of the convex problem itself: its linear term takes every
// entry with a non-positive cost (alpha - S <= 0) at 1 and every other at 0,
// and its nuclear norm equals the trace, the least any feasible X has (the
// diagonal is fixed at 1). So ADMM is needed only where pairs disagree.
bool consistent_cliques(const Eigen::MatrixXd& s, const std::vector<int>& v, double alpha, UnionFind& c) {
  const int m = static_cast<int>(s.rows());
  for (int a = 0; a < m; ++a)
    for (int b = a + 1; b < m; ++b)
      if (s(a, b) >= alpha) {
        if (v[static_cast<size_t>(a)] == v[static_cast<size_t>(b)]) return false;
        c.unite(a, b);
      }
  for (int a = 0; a < m; ++a)
    for (int b = a + 1; b < m; ++b)
      if (c.find(a) == c.find(b) && (s(a, b) < alpha || v[static_cast<size_t>(a)] == v[static_cast<size_t>(b)]))
        return false;
  return true;
}

}  // namespace

void MultiwayOptions::validate() const {
  auto pos = [](double v) { return std::isfinite(v) && v > 0; };
  if (!(std::isfinite(alpha) && alpha >= 0 && alpha <= 1)) fail(Errc::inval, "multi-way matching: alpha must be in [0, 1]");
  if (!pos(lambda)) fail(Errc::inval, "multi-way matching: lambda must be finite and > 0");
  if (!pos(mu)) fail(Errc::inval, "multi-way matching: mu must be finite and > 0");
  if (!pos(tol)) fail(Errc::inval, "multi-way matching: tol must be finite and > 0");
  if (max_iter < 1) fail(Errc::inval, "multi-way matching: max_iter must be >= 1");
  if (max_component < 0 || max_component == 1) fail(Errc::inval, "multi-way matching: max_component must be 0 or >= 2");
}

Eigen::MatrixXd multiway_solve(const Eigen::MatrixXd& S0, const std::vector<int>& view, const MultiwayOptions& o,
                               int* iterations) {
  const Eigen::Index n = S0.rows();
  Eigen::MatrixXd S = 0.5 * (S0 + S0.transpose());
  S.diagonal().setZero();
  // allowed(i, j) = 0 within a view (the diagonal is set to 1 separately).
  Eigen::MatrixXd allowed(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j)
      allowed(i, j) = view[static_cast<size_t>(i)] == view[static_cast<size_t>(j)] ? 0.0 : 1.0;
  Eigen::MatrixXd X = S, Y = Eigen::MatrixXd::Zero(n, n), Q(n, n), X0(n, n), M(n, n);

  const Eigen::MatrixXd W = Eigen::MatrixXd::Constant(n, n, o.alpha) - S;
  Eigen::VectorXd d(n);
  double mu = o.mu;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(n);
  int it = 0;
  for (; it < o.max_iter; ++it) {
    X0 = X;
    // Singular value thresholding of the symmetric Y / mu + X: its singular
    // values are |eigenvalues|, shrunk by lambda / mu with their signs kept.
    M = X + Y / mu;
    eig.compute(M);
    const double shrink = o.lambda / mu;
    for (Eigen::Index i = 0; i < n; ++i) {
      const double l = eig.eigenvalues()(i), a = std::abs(l) - shrink;
      d(i) = a > 0 ? std::copysign(a, l) : 0.0;
    }
    Q.noalias() = eig.eigenvectors() * d.asDiagonal() * eig.eigenvectors().transpose();
    // X: the step, projected on the constraints (0 within views, unit
    // diagonal, [0, 1]), symmetrized.
    M = Q - (W + Y) / mu;
    X = (0.5 * (M + M.transpose())).cwiseProduct(allowed).cwiseMax(0.0).cwiseMin(1.0);
    X.diagonal().setOnes();
    Y.noalias() += mu * (X - Q);
    const double p = (X - Q).norm() / static_cast<double>(n), dr = mu * (X - X0).norm() / static_cast<double>(n);
    if (p < o.tol && dr < o.tol) {
      ++it;
      break;
    }
    if (p > 10 * dr) mu *= 2;
    else if (dr > 10 * p) mu /= 2;
  }
  if (iterations) *iterations = it;
  return X;
}

std::vector<std::vector<int>> multiway_match(const Eigen::MatrixXd& S, const std::vector<int>& view,
                                             const MultiwayOptions& o, MultiwayReport* report) {
  const int n = static_cast<int>(S.rows());
  if (S.cols() != n || static_cast<int>(view.size()) != n)
    fail(Errc::inval, "multi-way matching: affinities and views disagree in size");
  MultiwayReport rep;
  // Edges: pairs of views with affinity >= alpha, strongest first. (Pairs
  // below alpha between two parts are 0 at the optimum: multiway.hpp.)
  std::vector<std::tuple<double, int, int>> edges;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      const double a = 0.5 * (S(i, j) + S(j, i));
      if (a >= o.alpha && a > 0 && view[static_cast<size_t>(i)] != view[static_cast<size_t>(j)]) edges.emplace_back(a, i, j);
    }
  std::sort(edges.begin(), edges.end(),
            [](const auto& x, const auto& y) { return std::get<0>(x) != std::get<0>(y) ? std::get<0>(x) > std::get<0>(y)
                                                                                      : x < y; });
  // Components, capped at max_component by adding the strongest edges first.
  UnionFind uf(n);
  const int cap = o.max_component > 0 ? o.max_component : n;
  for (const auto& [a, i, j] : edges) {
    const int ri = uf.find(i), rj = uf.find(j);
    if (ri != rj && uf.size[static_cast<size_t>(ri)] + uf.size[static_cast<size_t>(rj)] <= cap) uf.unite(ri, rj);
  }
  std::vector<int> all(static_cast<size_t>(n));
  std::iota(all.begin(), all.end(), 0);
  std::vector<std::vector<int>> out;
  for (const std::vector<int>& comp : groups(uf, all)) {
    const int m = static_cast<int>(comp.size());
    if (m == 1) {
      out.push_back(comp);
      continue;
    }
    Eigen::MatrixXd s(m, m);
    std::vector<int> v(static_cast<size_t>(m));
    for (int a = 0; a < m; ++a) {
      v[static_cast<size_t>(a)] = view[static_cast<size_t>(comp[static_cast<size_t>(a)])];
      for (int b = 0; b < m; ++b)
        s(a, b) = 0.5 * (S(comp[static_cast<size_t>(a)], comp[static_cast<size_t>(b)]) +
                         S(comp[static_cast<size_t>(b)], comp[static_cast<size_t>(a)]));
    }
    UnionFind c(m);
    if (!consistent_cliques(s, v, o.alpha, c)) {
      int iters = 0;
      const Eigen::MatrixXd X = multiway_solve(s, v, o, &iters);
      rep.components++;
      rep.iterations += iters;
      rep.largest = std::max(rep.largest, m);
      // Clusters: connected components of X > 0.5 (MVPose's transform_closure).
      c = UnionFind(m);
      for (int a = 0; a < m; ++a)
        for (int b = a + 1; b < m; ++b)
          if (X(a, b) > 0.5) c.unite(a, b);
    } else {
      rep.direct++;
    }
    std::vector<int> local(static_cast<size_t>(m));
    std::iota(local.begin(), local.end(), 0);
    for (const std::vector<int>& g : groups(c, local)) {
      std::vector<int> cl;
      for (int a : g) cl.push_back(comp[static_cast<size_t>(a)]);
      std::sort(cl.begin(), cl.end());
      out.push_back(std::move(cl));
    }
  }
  std::sort(out.begin(), out.end());
  if (report) *report = rep;
  return out;
}

}  // namespace mvfit::multi
