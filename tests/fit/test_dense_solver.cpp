// The dense linear solver behind Ipopt's "ma27" slot (core/fit/dense_solver):
// solutions against Eigen, inertia of indefinite matrices, singular and
// malformed input, workspace-size errors, and whole Ipopt solves (a convex and
// a nonconvex bound-constrained problem) agreeing with MUMPS.
#include <cmath>
#include <cstdio>
#include <vector>

#include <Eigen/Dense>
#include <IpIpoptApplication.hpp>
#include <IpTNLP.hpp>

#include "common/random_model.hpp"
#include "core/fit/dense_solver.hpp"
#include "core/fit/fitter.hpp"
#include "io/npz/default_model.hpp"

// cmocka last: it defines a fail() macro.
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
extern "C" {
#include <cmocka.h>
}

using namespace mvfit;
using namespace mvfit::fit;

namespace {

// A matrix as MA27 receives it: 1-based triplets of the lower triangle, with
// some entries split into two duplicates and some from the upper triangle.
struct Triplets {
  int n = 0;
  std::vector<int> irn, icn;
  std::vector<double> val;
};

Triplets to_triplets(const Eigen::MatrixXd& m, testing::TestRng& rng) {
  Triplets t;
  t.n = static_cast<int>(m.rows());
  for (int j = 0; j < t.n; ++j)
    for (int i = j; i < t.n; ++i) {
      const double v = m(i, j);
      const bool upper = rng.uniform(0, 1) < 0.3;
      const int r = upper ? j + 1 : i + 1, c = upper ? i + 1 : j + 1;
      if (rng.uniform(0, 1) < 0.2) {  // duplicate: MA27 sums them
        t.irn.push_back(r); t.icn.push_back(c); t.val.push_back(0.25 * v);
        t.irn.push_back(r); t.icn.push_back(c); t.val.push_back(0.75 * v);
      } else {
        t.irn.push_back(r); t.icn.push_back(c); t.val.push_back(v);
      }
    }
  return t;
}

// The whole MA27 sequence as Ipopt drives it: id, ad, bd (with Ipopt's
// workspace sizes), cd. Returns INFO(1); neg = INFO(15); x solves m x = b.
struct Factor {
  std::vector<double> a;
  std::vector<int> iw;
  int info[20] = {0};
  int maxfrt = 0, nsteps = 0;
};

int factorize(const Triplets& t, Factor& f, int* neg = nullptr, double la_factor = 1.0) {
  int icntl[30];
  double cntl[5];
  dense_ma27id(icntl, cntl);
  int n = t.n, nz = static_cast<int>(t.val.size());
  int liw = 2 * (2 * nz + 3 * n + 1), iflag = 0;
  std::vector<int> iw(static_cast<size_t>(liw)), ikeep(3 * static_cast<size_t>(n)), iw1(2 * static_cast<size_t>(n));
  double ops = 0;
  dense_ma27ad(&n, &nz, t.irn.data(), t.icn.data(), iw.data(), &liw, ikeep.data(), iw1.data(),
               &f.nsteps, &iflag, icntl, cntl, f.info, &ops);
  if (f.info[0] != 0) return f.info[0];
  int la = std::max(nz, static_cast<int>(la_factor * f.info[4]));
  liw = f.info[5];
  f.a.assign(static_cast<size_t>(la), 0.0);
  std::copy(t.val.begin(), t.val.end(), f.a.begin());
  f.iw.assign(static_cast<size_t>(liw), 0);
  dense_ma27bd(&n, &nz, t.irn.data(), t.icn.data(), f.a.data(), &la, f.iw.data(), &liw,
               ikeep.data(), &f.nsteps, &f.maxfrt, iw1.data(), icntl, cntl, f.info);
  if (neg) *neg = f.info[14];
  return f.info[0];
}

Eigen::VectorXd solve(Factor& f, int n, const Eigen::VectorXd& b) {
  Eigen::VectorXd x = b;
  int icntl[30];
  double cntl[5];
  dense_ma27id(icntl, cntl);
  int la = static_cast<int>(f.a.size()), liw = static_cast<int>(f.iw.size());
  std::vector<double> w(static_cast<size_t>(f.maxfrt));
  std::vector<int> iw1(static_cast<size_t>(f.nsteps));
  dense_ma27cd(&n, f.a.data(), &la, f.iw.data(), &liw, w.data(), &f.maxfrt, x.data(), iw1.data(),
               &f.nsteps, icntl, cntl);
  return x;
}

// Q diag(eigs) Q^T with a random orthogonal Q.
Eigen::MatrixXd with_eigenvalues(const Eigen::VectorXd& eigs, testing::TestRng& rng) {
  const int n = static_cast<int>(eigs.size());
  Eigen::MatrixXd g(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) g(i, j) = rng.uniform(-1, 1);
  const Eigen::MatrixXd q = Eigen::HouseholderQR<Eigen::MatrixXd>(g).householderQ();
  return q * eigs.asDiagonal() * q.transpose();
}

Eigen::VectorXd random_vector(int n, testing::TestRng& rng) {
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v[i] = rng.uniform(-1, 1);
  return v;
}

void test_positive_definite(void**) {
  testing::TestRng rng(11);
  for (int n : {1, 2, 7, 85, 120}) {
    Eigen::VectorXd eigs(n);
    for (int i = 0; i < n; ++i) eigs[i] = std::pow(10.0, rng.uniform(-3, 5));  // condition <= 1e8
    const Eigen::MatrixXd m = with_eigenvalues(eigs, rng);
    Factor f;
    int neg = -1;
    assert_int_equal(factorize(to_triplets(m, rng), f, &neg), 0);
    assert_int_equal(neg, 0);
    const Eigen::VectorXd b = random_vector(n, rng);
    const Eigen::VectorXd x = solve(f, n, b);
    const Eigen::VectorXd ref = m.ldlt().solve(b);
    const double rel = (x - ref).norm() / ref.norm();
    if (rel > 1e-7) std::printf("n=%d: relative error %.3g\n", n, rel);
    assert_true(rel < 1e-7);                                     // cond 1e8 x eps
    assert_true((m * x - b).norm() < 1e-9 * (m.norm() * x.norm() + b.norm()));
  }
}

void test_indefinite_inertia(void**) {
  testing::TestRng rng(12);
  for (int n : {2, 5, 40, 85}) {
    for (int k : {1, n / 2, n}) {
      Eigen::VectorXd eigs(n);
      for (int i = 0; i < n; ++i) eigs[i] = (i < k ? -1.0 : 1.0) * std::pow(10.0, rng.uniform(-2, 3));
      const Eigen::MatrixXd m = with_eigenvalues(eigs, rng);
      Factor f;
      int neg = -1;
      assert_int_equal(factorize(to_triplets(m, rng), f, &neg), 0);
      assert_int_equal(neg, k);
      const Eigen::VectorXd b = random_vector(n, rng);
      const Eigen::VectorXd x = solve(f, n, b);
      assert_true((m * x - b).norm() < 1e-8 * (m.norm() * x.norm() + b.norm()));
    }
  }
  // A saddle-point (KKT-like) matrix with a zero diagonal block: 2x2 pivots.
  Eigen::MatrixXd kkt = Eigen::MatrixXd::Zero(5, 5);
  kkt.topLeftCorner(3, 3) = Eigen::Vector3d(2, 3, 4).asDiagonal();
  kkt(3, 0) = kkt(0, 3) = 1;
  kkt(4, 1) = kkt(1, 4) = 1;
  kkt(4, 2) = kkt(2, 4) = 1;
  Factor f;
  int neg = -1;
  assert_int_equal(factorize(to_triplets(kkt, rng), f, &neg), 0);
  assert_int_equal(neg, 2);  // one per constraint
  const Eigen::VectorXd b = random_vector(5, rng);
  assert_true((kkt * solve(f, 5, b) - b).norm() < 1e-12);
}

void test_singular_and_bad_input(void**) {
  testing::TestRng rng(13);
  // Rank 3 of 5: MA27 reports 3 (rank deficient) with the rank in INFO(2).
  Eigen::VectorXd eigs(5);
  eigs << 2, 0, 1, 0, 3;
  const Eigen::MatrixXd sing = with_eigenvalues(eigs, rng);
  Factor f;
  assert_int_equal(factorize(to_triplets(sing, rng), f), 3);
  assert_true(f.info[1] < 5);
  // The all-zero matrix.
  Factor z;
  assert_int_equal(factorize(to_triplets(Eigen::MatrixXd::Zero(3, 3), rng), z), 3);
  // A NaN entry cannot be factorized.
  Eigen::MatrixXd m = Eigen::MatrixXd::Identity(4, 4);
  m(2, 1) = m(1, 2) = std::nan("");
  Factor nan;
  assert_true(factorize(to_triplets(m, rng), nan) < 0);
  // An index out of range: MA27's warning 1, which Ipopt treats as an error.
  Triplets t = to_triplets(Eigen::MatrixXd::Identity(3, 3), rng);
  t.irn[0] = 4;
  Factor o;
  assert_int_equal(factorize(t, o), 1);
  // Workspace too small: -4 with the size needed in INFO(2).
  Factor small;
  assert_int_equal(factorize(to_triplets(Eigen::MatrixXd::Identity(6, 6), rng), small, nullptr, 0.5), -4);
  assert_int_equal(small.info[1], 36);
}

// Ipopt end to end: min sum_i (i+1) (x_i - c_i)^2 + coupling, bounds cut
// through the optimum of some coordinates; and a nonconvex double well
// sum (x_i^2 - 1)^2 started at the saddle, which needs the inertia correction.
class Problem : public Ipopt::TNLP {
 public:
  Problem(int n, bool nonconvex) : n_(n), nonconvex_(nonconvex) {}
  std::vector<double> x;
  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac, Ipopt::Index& nnz_h,
                    IndexStyleEnum& style) override {
    n = n_; m = 0; nnz_jac = 0; nnz_h = n_ * (n_ + 1) / 2; style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Ipopt::Index n, double* l, double* u, Ipopt::Index, double*, double*) override {
    for (int i = 0; i < n; ++i) {
      l[i] = nonconvex_ ? -3.0 : -0.5;
      u[i] = nonconvex_ ? 3.0 : (i % 3 == 0 ? 0.2 : 2.0);
    }
    return true;
  }
  bool get_starting_point(Ipopt::Index n, bool, double* x0, bool, double*, double*, Ipopt::Index, bool,
                          double*) override {
    for (int i = 0; i < n; ++i) x0[i] = nonconvex_ ? 0.01 * ((i % 2) ? 1 : -1) : 0.0;
    return true;
  }
  double c(int i) const { return 0.5 + 0.1 * i; }
  bool eval_f(Ipopt::Index n, const double* v, bool, double& f) override {
    f = 0;
    for (int i = 0; i < n; ++i)
      f += nonconvex_ ? (v[i] * v[i] - 1) * (v[i] * v[i] - 1) : (i + 1) * (v[i] - c(i)) * (v[i] - c(i));
    if (!nonconvex_)
      for (int i = 0; i + 1 < n; ++i) f += 0.5 * (v[i] - v[i + 1]) * (v[i] - v[i + 1]);
    return true;
  }
  bool eval_grad_f(Ipopt::Index n, const double* v, bool, double* g) override {
    for (int i = 0; i < n; ++i)
      g[i] = nonconvex_ ? 4 * v[i] * (v[i] * v[i] - 1) : 2 * (i + 1) * (v[i] - c(i));
    if (!nonconvex_)
      for (int i = 0; i + 1 < n; ++i) {
        g[i] += v[i] - v[i + 1];
        g[i + 1] -= v[i] - v[i + 1];
      }
    return true;
  }
  bool eval_g(Ipopt::Index, const double*, bool, Ipopt::Index, double*) override { return true; }
  bool eval_jac_g(Ipopt::Index, const double*, bool, Ipopt::Index, Ipopt::Index, Ipopt::Index*,
                  Ipopt::Index*, double*) override { return true; }
  bool eval_h(Ipopt::Index n, const double* v, bool, double of, Ipopt::Index, const double*, bool,
              Ipopt::Index, Ipopt::Index* ir, Ipopt::Index* jc, double* h) override {
    int k = 0;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j <= i; ++j, ++k) {
        if (!h) { ir[k] = i; jc[k] = j; continue; }
        double d = 0;
        if (i == j) {
          d = nonconvex_ ? 12 * v[i] * v[i] - 4 : 2 * (i + 1) + ((i > 0) + (i + 1 < n));
        } else if (!nonconvex_ && i == j + 1) {
          d = -1;
        }
        h[k] = of * d;
      }
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn, Ipopt::Index n, const double* v, const double*,
                         const double*, Ipopt::Index, const double*, const double*, double,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    x.assign(v, v + n);
  }

 private:
  int n_;
  bool nonconvex_;
};

std::vector<double> ipopt_solve(int n, bool nonconvex, const char* solver, int& status) {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetIntegerValue("print_level", 0);
  app->Options()->SetStringValue("sb", "yes");
  app->Options()->SetNumericValue("tol", 1e-10);
  app->Options()->SetStringValue("linear_solver", solver);
  if (std::string(solver) == "ma27") app->Options()->SetStringValue("linear_system_scaling", "none");
  assert_int_equal(app->Initialize(), Ipopt::Solve_Succeeded);
  Ipopt::SmartPtr<Problem> p = new Problem(n, nonconvex);
  status = app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(GetRawPtr(p)));
  return p->x;
}

void test_ipopt_with_dense_solver(void**) {
  assert_true(install_dense_solver());
  assert_true(install_dense_solver());  // idempotent
  for (bool nonconvex : {false, true}) {
    int st_dense = -99, st_mumps = -99;
    const long before = dense_solver_factorizations();
    const std::vector<double> xd = ipopt_solve(30, nonconvex, "ma27", st_dense);
    const long used = dense_solver_factorizations() - before;
    const std::vector<double> xm = ipopt_solve(30, nonconvex, "mumps", st_mumps);
    assert_int_equal(dense_solver_factorizations() - before, used);  // MUMPS did not come here
    assert_true(used >= 3);  // Ipopt's ma27 really is the dense solver
    assert_int_equal(st_dense, Ipopt::Solve_Succeeded);
    assert_int_equal(st_mumps, Ipopt::Solve_Succeeded);
    double diff = 0;
    for (size_t i = 0; i < xd.size(); ++i) diff = std::max(diff, std::abs(xd[i] - xm[i]));
    std::printf("%s: %ld dense factorizations, max |x_dense - x_mumps| = %.3g\n",
                nonconvex ? "double well" : "quadratic", used, diff);
    assert_true(diff < 1e-7);
    if (nonconvex)  // left the saddle at 0 for a minimum at +-1
      for (double v : xd) assert_true(std::abs(std::abs(v) - 1.0) < 1e-7);
    else  // the bounds hold
      for (size_t i = 0; i < xd.size(); i += 3) assert_true(xd[i] <= 0.2 + 1e-8);
  }
}

// The fitter's dense_solver option (MVFIT_PARAM_EXP_DENSE_SOLVER) decides which
// solver Ipopt factorizes with: the dense one's counter moves only when it is on.
// Without the pre-solve, so that Ipopt iterates.
void test_fitter_option_selects_solver(void**) {
  const Model& m = io::default_model();
  double pose[72] = {0};
  pose[3 * 16 + 2] = -1.1;
  pose[3 * 17 + 2] = 1.1;
  pose[3 * 4] = 0.5;
  ModelKeypoints joints(m, joints_layout(m), 10);
  KeypointEval ev = joints.make_eval();
  const std::vector<double> betas(10, 0.0);
  const double trans[3] = {0.1, 0.0, -0.2};
  joints.evaluate(betas.data(), pose, trans, false, ev);
  long used[2] = {0, 0};
  for (int dense = 0; dense < 2; ++dense) {
    FitOptions o;
    o.presolve_iter = 0;
    o.dense_solver = dense == 1;
    Fitter f(m, o);
    const long before = dense_solver_factorizations();
    const FitResult r = f.fit(ev.points, std::vector<double>(24, 1.0));
    assert_true(r.ok());
    assert_true(r.stage[1].iterations >= 3);
    used[dense] = dense_solver_factorizations() - before;
  }
  std::printf("fitter: %ld dense factorizations with MUMPS selected, %ld with the dense solver\n", used[0], used[1]);
  assert_int_equal(used[0], 0);
  assert_true(used[1] >= 6);  // one or more per Ipopt iteration of both stages
}

}  // namespace

int main() {
  const CMUnitTest tests[] = {
      cmocka_unit_test(test_positive_definite),
      cmocka_unit_test(test_indefinite_inertia),
      cmocka_unit_test(test_singular_and_bad_input),
      cmocka_unit_test(test_ipopt_with_dense_solver),
      cmocka_unit_test(test_fitter_option_selects_solver),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
