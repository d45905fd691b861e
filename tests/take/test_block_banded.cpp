// The block-banded Cholesky (the take refinement's factorization) against a
// dense one and against CHOLMOD on random symmetric positive definite systems
// of the take's shape: blocks coupled within a band, a dense tail of any size
// (0 included), and sparse entries inside the blocks; plus what it must refuse.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <random>
#include <set>
#include <utility>
#include <vector>

#include <Eigen/Dense>

#include "core/common/error.hpp"
#include "core/take/block_banded_cholesky.hpp"
#include "core/cholmod/sparse_cholesky.hpp"
#include "core/take/spd_factor.hpp"

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
extern "C" {
#include <cmocka.h>
}

using namespace mvfit;
using namespace mvfit::take;

namespace {

struct System {
  SparsePattern p;
  std::vector<double> values;
  Eigen::MatrixXd dense;
};

// A = sum of random rank-2 terms, each over a random subset of the variables
// of blocks k..k+band and of the tail (as a take's residuals touch a few
// neighbouring frames and the shape), plus a small ridge. Positive definite,
// far from diagonally dominant, with fill-in across the band.
// smooth: the take's own structure instead - dense random terms inside each
// block and the tail, blocks coupled only through second differences of each
// variable with itself (x_k - 2 x_{k+1} + x_{k+2}, the smoothness terms), so
// every band block is diagonal; some variables are "held" (identity row and
// column, as the solver holds variables on a bound).
System random_system(int m, int nb, int band, int tail, unsigned seed, bool smooth = false) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const int n = m * nb + tail;
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
  std::set<std::pair<int, int>> entries;  // (col, row), row >= col
  auto term = [&](const std::vector<int>& vars) {
    for (int r = 0; r < 2; ++r) {
      Eigen::VectorXd v(vars.size());
      for (auto& x : v) x = u(rng);
      for (size_t i = 0; i < vars.size(); ++i)
        for (size_t j = 0; j < vars.size(); ++j) {
          a(vars[i], vars[j]) += v[static_cast<Eigen::Index>(i)] * v[static_cast<Eigen::Index>(j)];
          if (vars[i] >= vars[j]) entries.insert({vars[j], vars[i]});
        }
    }
  };
  for (int k = 0; k < nb && smooth; ++k) {
    for (int rep = 0; rep < 3; ++rep) {
      std::vector<int> vars;
      for (int i = 0; i < m; ++i)
        if (rng() % 4 != 0) vars.push_back(k * m + i);
      for (int i = 0; i < tail; ++i)
        if (rng() % 2) vars.push_back(m * nb + i);
      if (!vars.empty()) term(vars);
    }
    for (int i = 0; i < m && k + 2 < nb; ++i) {
      const int v[3] = {k * m + i, (k + 1) * m + i, (k + 2) * m + i};
      const double c[3] = {1.0, -2.0, 1.0}, w = 0.5 + 0.5 * u(rng);
      for (int r = 0; r < 3; ++r)
        for (int q = 0; q < 3; ++q) {
          a(v[r], v[q]) += w * c[r] * c[q];
          if (v[r] >= v[q]) entries.insert({v[q], v[r]});
        }
    }
  }
  for (int k = 0; k < nb && !smooth; ++k)
    for (int rep = 0; rep < 3; ++rep) {
      std::vector<int> vars;
      for (int q = k; q <= std::min(nb - 1, k + band); ++q)
        for (int i = 0; i < m; ++i)
          if (rng() % 3 != 0) vars.push_back(q * m + i);
      for (int i = 0; i < tail; ++i)
        if (rng() % 2) vars.push_back(m * nb + i);
      if (!vars.empty()) term(vars);
    }
  std::vector<int> tail_vars;
  for (int i = 0; i < tail; ++i) tail_vars.push_back(m * nb + i);
  if (tail > 0) term(tail_vars);
  for (int i = 0; i < n; ++i) {
    a(i, i) += 1e-3;
    entries.insert({i, i});
  }
  for (int i = 0; i < m * nb && smooth; ++i)
    if (rng() % 5 == 0) {  // held: its row and column become the identity's (entries kept)
      a.row(i).setZero();
      a.col(i).setZero();
      a(i, i) = 1.0;
    }
  System s;
  s.p.n = n;
  s.p.block_size = m;
  s.p.num_blocks = nb;
  s.p.colptr.assign(static_cast<size_t>(n) + 1, 0);
  for (const auto& e : entries) {
    s.p.rowind.push_back(e.second);
    s.values.push_back(a(e.second, e.first));
    ++s.p.colptr[static_cast<size_t>(e.first) + 1];
  }
  for (int j = 0; j < n; ++j) s.p.colptr[static_cast<size_t>(j) + 1] += s.p.colptr[static_cast<size_t>(j)];
  s.dense = a;
  return s;
}

double rel_diff(const std::vector<double>& x, const Eigen::VectorXd& want) {
  return (Eigen::Map<const Eigen::VectorXd>(x.data(), static_cast<Eigen::Index>(x.size())) - want).norm() /
         want.norm();
}

// Solutions equal the dense Cholesky's to 1e-10 (relative; achieved <= 2e-13,
// as CHOLMOD's: the margin is for other compilers and vector widths) over
// block sizes, bands (0-3), tails (0-7), one block, and no blocks at all (the
// whole matrix dense). Each system is solved twice with refactored values, as
// the solver's loop does.
void test_equals_dense(void**) {
  struct Case {
    int m, nb, band, tail;
    bool smooth;  // diagonal band blocks: the factorization's diagonally coupled path
  };
  const Case cases[] = {{5, 12, 2, 4, false}, {5, 12, 2, 0, false}, {7, 9, 1, 3, false}, {3, 20, 3, 7, false},
                        {6, 1, 2, 5, false},  {4, 10, 0, 2, false}, {1, 30, 2, 1, false}, {8, 6, 2, 0, false},
                        {0, 0, 0, 9, false},  {5, 12, 2, 4, true},  {9, 17, 2, 0, true},  {1, 30, 2, 2, true},
                        {6, 3, 2, 3, true},   {75, 8, 2, 10, true}};
  unsigned seed = 11;
  double worst = 0.0;
  for (const Case& c : cases) {
    System s = random_system(c.m, c.nb, c.band, c.tail, seed++, c.smooth);
    BlockBandedCholesky bb;
    bb.analyze(s.p);
    SparseCholesky cm;
    cm.analyze(s.p);
    assert_int_equal(bb.n(), s.p.n);
    assert_int_equal(bb.tail(), c.tail);
    assert_true(bb.band() <= c.band);
    // The cheaper path is taken exactly for diagonal band blocks at band 2
    // (the random non-smooth systems' band blocks are dense unless 1 x 1).
    assert_int_equal(bb.diagonal_coupling(), (c.smooth || c.m == 1) && bb.band() == 2);
    for (int round = 0; round < 2; ++round) {
      if (round == 1) {  // new values on the same pattern
        for (int j = 0; j < s.p.n; ++j) {
          const int d = s.p.colptr[static_cast<size_t>(j)];
          s.values[static_cast<size_t>(d)] += 0.5;
          s.dense(j, j) += 0.5;
        }
      }
      assert_true(bb.factorize(s.values.data()));
      assert_true(cm.factorize(s.values.data()));
      std::mt19937 rng(seed);
      std::uniform_real_distribution<double> u(-1.0, 1.0);
      std::vector<double> b(static_cast<size_t>(s.p.n)), x(b.size()), xc(b.size());
      for (double& v : b) v = u(rng);
      const Eigen::VectorXd want = s.dense.llt().solve(Eigen::Map<const Eigen::VectorXd>(b.data(), s.p.n));
      bb.solve(b.data(), x.data());
      cm.solve(b.data(), xc.data());
      const double e = rel_diff(x, want), ec = rel_diff(xc, want);
      std::printf("m %d, blocks %d, band %d, tail %d%s (n %d, nnz %d): block-banded %.2g, CHOLMOD %.2g\n", c.m,
                  c.nb, c.band, c.tail, c.smooth ? ", diagonal coupling" : "", s.p.n, s.p.nnz(), e, ec);
      worst = std::max(worst, e);
      assert_true(e < 1e-10);
      // b and x may alias
      bb.solve(b.data(), b.data());
      assert_true(rel_diff(b, want) < 1e-10);
    }
  }
  std::printf("worst relative difference %.2g\n", worst);
}

// Not positive definite (a negative pivot in a frame block, in the tail, a
// NaN) is reported as false and leaves nothing to solve with.
void test_refuses(void**) {
  System s = random_system(4, 6, 2, 3, 99);
  BlockBandedCholesky bb;
  bb.analyze(s.p);
  std::vector<double> b(static_cast<size_t>(s.p.n), 1.0), x(b.size());
  for (int col : {9, s.p.n - 1}) {
    std::vector<double> bad = s.values;
    bad[static_cast<size_t>(s.p.colptr[static_cast<size_t>(col)])] = -1.0;
    assert_false(bb.factorize(bad.data()));
  }
  std::vector<double> nan = s.values;
  nan[static_cast<size_t>(s.p.colptr[5]) + 1] = std::nan("");
  assert_false(bb.factorize(nan.data()));
  {  // the same on the diagonally coupled path: a negative pivot in a later block, a NaN in a band block
    System sm = random_system(4, 6, 2, 3, 98, true);
    BlockBandedCholesky bd;
    bd.analyze(sm.p);
    assert_true(bd.diagonal_coupling());
    std::vector<double> bad = sm.values;
    bad[static_cast<size_t>(sm.p.colptr[13])] = -1.0;
    assert_false(bd.factorize(bad.data()));
    bad = sm.values;
    bool found = false;  // entry (6, 2): block 1's variable 2 coupled to block 0's
    for (int k = sm.p.colptr[2]; k < sm.p.colptr[3]; ++k)
      if (sm.p.rowind[static_cast<size_t>(k)] == 6) bad[static_cast<size_t>(k)] = std::nan(""), found = true;
    assert_true(found);
    assert_false(bd.factorize(bad.data()));
    assert_true(bd.factorize(sm.values.data()));
  }
  bool threw = false;
  try {
    bb.solve(b.data(), x.data());
  } catch (const Error& e) {
    threw = e.code() == Errc::inval;
  }
  assert_true(threw);
  assert_true(bb.factorize(s.values.data()));
  bb.solve(b.data(), x.data());
  for (double v : x) assert_true(std::isfinite(v));

  // Blocks that do not fit the pattern, and a malformed pattern.
  auto inval = [](const SparsePattern& p) {
    BlockBandedCholesky f;
    try {
      f.analyze(p);
    } catch (const Error& e) {
      return e.code() == Errc::inval;
    }
    return false;
  };
  SparsePattern p = s.p;
  p.num_blocks = 7;  // 28 > 27 variables
  assert_true(inval(p));
  p = s.p;
  p.block_size = -1;
  assert_true(inval(p));
  p = s.p;
  p.rowind[static_cast<size_t>(p.colptr[2])] = 3;  // column 2 without its diagonal
  assert_true(inval(p));
  BlockBandedCholesky fresh;
  threw = false;
  try {
    fresh.factorize(s.values.data());
  } catch (const Error& e) {
    threw = e.code() == Errc::inval;
  }
  assert_true(threw);
}


// factorize_solve: the damped system (diagonal + lambda max(H_ii, floor),
// held variables' rows and columns zero but for the diagonal) factored and
// solved in one pass equals the dense solve of that matrix to 1e-10 (as
// above), on both paths, for the block-banded factor and for SpdFactor's
// default (CHOLMOD); it refuses a system that is not positive definite and
// a pattern other than the analysed one.
void test_factorize_solve(void**) {
  struct Case {
    int m, nb, band, tail;
    bool smooth;
  };
  const Case cases[] = {{5, 12, 2, 4, false}, {7, 9, 1, 3, false}, {0, 0, 0, 6, false},
                        {9, 17, 2, 3, true},  {1, 30, 2, 2, true}, {75, 6, 2, 10, true}};
  unsigned seed = 41;
  double worst = 0.0;
  for (const Case& c : cases) {
    const System s = random_system(c.m, c.nb, c.band, c.tail, seed++, c.smooth);
    const int n = s.p.n;
    BlockBandedCholesky bb;
    bb.analyze(s.p);
    SparseCholesky cm;
    cm.analyze(s.p);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int round = 0; round < 3; ++round) {
      std::vector<char> held(static_cast<size_t>(n), 0);
      if (round > 0)
        for (int i = 0; i < n; ++i) held[static_cast<size_t>(i)] = rng() % 6 == 0;
      if (round == 2) held[static_cast<size_t>(n - 1)] = 1;  // a tail variable too
      DampedSystem d;
      d.pattern = &s.p;
      d.h = s.values.data();
      d.lambda = round == 0 ? 0.0 : 0.3 * round;
      d.floor = 1e-9;
      d.held = round == 0 ? nullptr : held.data();
      Eigen::MatrixXd a = s.dense;
      for (int i = 0; i < n; ++i) {
        const double di = a(i, i) + d.lambda * std::max(a(i, i), d.floor);
        if (held[static_cast<size_t>(i)]) {
          a.row(i).setZero();
          a.col(i).setZero();
        }
        a(i, i) = di;
      }
      std::vector<double> b(static_cast<size_t>(n)), x(b.size()), xc(b.size());
      for (double& v : b) v = u(rng);
      const Eigen::VectorXd want = a.llt().solve(Eigen::Map<const Eigen::VectorXd>(b.data(), n));
      assert_true(bb.factorize_solve(d, b.data(), x.data()));
      assert_true(cm.factorize_solve(d, b.data(), xc.data()));
      const double e = rel_diff(x, want), ec = rel_diff(xc, want);
      std::printf("factorize_solve m %d, blocks %d, band %d, tail %d%s, lambda %.1f, held %d: "
                  "block-banded %.2g, CHOLMOD %.2g\n",
                  c.m, c.nb, c.band, c.tail, c.smooth ? ", diagonal coupling" : "", d.lambda,
                  static_cast<int>(std::count(held.begin(), held.end(), 1)), e, ec);
      worst = std::max(worst, std::max(e, ec));
      assert_true(e < 1e-10);
      assert_true(ec < 1e-10);
      // the factor it leaves solves the same system; b and x may alias
      bb.solve(b.data(), x.data());
      assert_true(rel_diff(x, want) < 1e-10);
      assert_true(bb.factorize_solve(d, b.data(), b.data()));
      assert_true(rel_diff(b, want) < 1e-10);
    }
  }
  std::printf("factorize_solve: worst relative difference %.2g\n", worst);

  // Not positive definite: a negative diagonal in a frame block (on the
  // diagonally coupled path too) and in the tail, a NaN off the diagonal.
  for (bool smooth : {false, true}) {
    const System s = random_system(4, 6, 2, 3, 97, smooth);
    BlockBandedCholesky bb;
    bb.analyze(s.p);
    std::vector<double> b(static_cast<size_t>(s.p.n), 1.0), x(b.size());
    for (int col : {9, s.p.n - 1}) {
      std::vector<double> bad = s.values;
      bad[static_cast<size_t>(s.p.colptr[static_cast<size_t>(col)])] = -1.0;
      DampedSystem d;
      d.pattern = &s.p;
      d.h = bad.data();
      d.lambda = 1e-3;  // damping a negative diagonal by max(H_ii, floor) keeps it negative
      d.floor = 1e-9;
      assert_false(bb.factorize_solve(d, b.data(), x.data()));
      assert_false(bb.factored());
    }
    std::vector<double> nan = s.values;
    nan[static_cast<size_t>(s.p.colptr[5]) + 1] = std::nan("");
    DampedSystem d;
    d.pattern = &s.p;
    d.h = nan.data();
    assert_false(bb.factorize_solve(d, b.data(), x.data()));
    // ... unless the NaN's variable is held (its entries are then not read)
    std::vector<char> held(static_cast<size_t>(s.p.n), 0);
    held[5] = 1;
    d.held = held.data();
    assert_true(bb.factorize_solve(d, b.data(), x.data()));
    for (double v : x) assert_true(std::isfinite(v));
    // A pattern other than the analysed one.
    SparsePattern other = s.p;
    other.rowind.pop_back();
    other.colptr.back() -= 1;
    d.pattern = &other;
    bool threw = false;
    try {
      bb.factorize_solve(d, b.data(), x.data());
    } catch (const Error& e) {
      threw = e.code() == Errc::inval;
    }
    assert_true(threw);
  }
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_equals_dense),
      cmocka_unit_test(test_refuses),
      cmocka_unit_test(test_factorize_solve),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
