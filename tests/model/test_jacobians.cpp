// Analytic Jacobians (so3 and Kinematics) against central finite differences.
//
// Error measure for a Jacobian block A with finite-difference estimate F:
//   err = max_ij |A_ij - F_ij| / max(1, max_ij |A_ij|),   required < 1e-6.
// Step h = 1e-6 (central): truncation ~h^2 |f'''| ~ 1e-12, rounding ~eps |f| / h
// ~ 1e-10, both far below the bound, while a wrong term shows up as O(1e-2+).
#include <cstdio>

#include "io/npz/default_model.hpp"
#include "core/model/so3.hpp"
#include "model/test_util.hpp"

// cmocka last: it defines a fail() macro that clashes with mvfit::fail.
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
extern "C" {
#include <cmocka.h>
}

using namespace mvfit;
using namespace mvfit::testing;

static constexpr double kStep = 1e-6;
static constexpr double kBound = 1e-6;
static double g_worst = 0.0;

static double rel_err(const MatX& A, const MatX& F) {
  if (A.rows() != F.rows() || A.cols() != F.cols()) return INFINITY;
  if (A.size() == 0) return 0.0;  // e.g. no points requested
  const double scale = std::max(1.0, A.cwiseAbs().maxCoeff());
  return (A - F).cwiseAbs().maxCoeff() / scale;
}

static void expect_close(const MatX& A, const MatX& F, const char* what, int pose_index) {
  const double e = rel_err(A, F);
  g_worst = std::max(g_worst, e);
  if (!(e < kBound)) fail_msg("%s at pose %d: relative error %.3e >= %.0e", what, pose_index, e, kBound);
}

// Per-joint angles that exercise the small-angle branches and the region near pi.
static const double kSpecial[] = {0.0,          1e-9,        1e-6,  1e-4,  1e-3, 2e-2,
                                  M_PI - 1e-6, M_PI - 1e-3, M_PI,  1.0,   2.5};
static constexpr int kNumSpecial = sizeof(kSpecial) / sizeof(kSpecial[0]);

static std::vector<double> test_pose(TestRng& rng, int s, int nj) {
  std::vector<double> p(3 * static_cast<size_t>(nj));
  for (int k = 0; k < nj; ++k) {
    const double angle = s < 12 ? kSpecial[(k + s) % kNumSpecial]   // special angles
                                : rng.uniform(0.0, 3.0 * M_PI);     // large random angles
    random_axis_angle(rng, angle, &p[3 * k]);
  }
  return p;
}

static void test_so3_derivatives(void** state) {
  (void)state;
  TestRng rng(3);
  for (int s = 0; s < 40; ++s) {
    double r[3];
    random_axis_angle(rng, s < kNumSpecial ? kSpecial[s] : rng.uniform(0, 4 * M_PI), r);
    const so3::Vec3 v(r[0], r[1], r[2]);
    so3::Mat3 R, dR[3];
    so3::rodrigues_derivatives(v, R, dR);
    for (int i = 0; i < 3; ++i) {
      so3::Vec3 vp = v, vm = v;
      vp[i] += kStep;
      vm[i] -= kStep;
      const so3::Mat3 F = (so3::rodrigues(vp) - so3::rodrigues(vm)) / (2 * kStep);
      expect_close(MatX(dR[i]), MatX(F), "dR/dr", s);
    }
  }
}

struct Setup {
  Model model;
  int nb;
  std::vector<int> ids;
};

static void check_model(const Setup& su, uint64_t seed) {
  const Model& m = su.model;
  const int nb = su.nb;
  Kinematics kin(m, su.ids, nb);
  PoseEval ev = kin.make_eval(), ep = kin.make_eval(), em = kin.make_eval();
  const int np = static_cast<int>(su.ids.size());
  const int nj = m.num_joints(), npp = m.num_pose_params();
  TestRng rng(seed);
  for (int s = 0; s < 24; ++s) {
    auto pose = test_pose(rng, s, nj);
    auto betas = random_vec(rng, nb, 2.0);
    auto trans = random_vec(rng, 3, 1.0);
    kin.evaluate(betas.data(), pose.data(), trans.data(), true, ev);
    MatX fj_pose(3 * nj, npp), fp_pose(3 * np, npp);
    MatX fj_b(3 * nj, nb), fp_b(3 * np, nb);
    MatX fj_t(3 * nj, 3), fp_t(3 * np, 3);
    auto column = [&](std::vector<double>& x, int idx, MatX& fj, MatX& fp, int col) {
      const double x0 = x[idx];
      x[idx] = x0 + kStep;
      kin.evaluate(betas.data(), pose.data(), trans.data(), false, ep);
      x[idx] = x0 - kStep;
      kin.evaluate(betas.data(), pose.data(), trans.data(), false, em);
      x[idx] = x0;
      for (int r = 0; r < 3 * nj; ++r)
        fj(r, col) = (ep.joints.data()[r] - em.joints.data()[r]) / (2 * kStep);
      for (int r = 0; r < 3 * np; ++r)
        fp(r, col) = (ep.points.data()[r] - em.points.data()[r]) / (2 * kStep);
    };
    for (int i = 0; i < npp; ++i) column(pose, i, fj_pose, fp_pose, i);
    for (int b = 0; b < nb; ++b) column(betas, b, fj_b, fp_b, b);
    for (int c = 0; c < 3; ++c) column(trans, c, fj_t, fp_t, c);
    expect_close(ev.d_joints_d_pose, fj_pose, "d joints / d pose", s);
    expect_close(ev.d_points_d_pose, fp_pose, "d points / d pose", s);
    expect_close(ev.d_joints_d_betas, fj_b, "d joints / d betas", s);
    expect_close(ev.d_points_d_betas, fp_b, "d points / d betas", s);
    // d / d trans is the identity for every joint and point.
    MatX Ij(3 * nj, 3), Ip(3 * np, 3);
    for (int r = 0; r < Ij.rows(); ++r)
      for (int c = 0; c < 3; ++c) Ij(r, c) = (r % 3 == c);
    for (int r = 0; r < Ip.rows(); ++r)
      for (int c = 0; c < 3; ++c) Ip(r, c) = (r % 3 == c);
    expect_close(Ij, fj_t, "d joints / d trans", s);
    expect_close(Ip, fp_t, "d points / d trans", s);
    // Values do not depend on whether Jacobians were requested.
    kin.evaluate(betas.data(), pose.data(), trans.data(), false, ep);
    assert_true((ep.joints - ev.joints).cwiseAbs().maxCoeff() == 0.0);
    assert_true(np == 0 || (ep.points - ev.points).cwiseAbs().maxCoeff() == 0.0);
  }
}

static std::vector<int> some_ids(int n, uint64_t seed) {
  TestRng rng(seed);
  std::vector<int> ids;
  for (int i = 0; i < 11; ++i) ids.push_back(rng.index(n));
  return ids;
}

static void test_kinematics_full(void** state) {
  (void)state;
  Setup su{make_random_model(), 10, {}};
  su.ids = some_ids(su.model.num_vertices(), 5);
  check_model(su, 100);
}

static void test_kinematics_fewer_betas_no_posedirs(void** state) {
  (void)state;
  RandomModelOptions o;
  o.posedirs_scale = 0.0;
  o.num_betas = 12;
  o.seed = 9;
  Setup su{make_random_model(o), 6, {}};
  su.ids = some_ids(su.model.num_vertices(), 6);
  check_model(su, 200);
}

// The embedded default body (artist-painted weights, no pose blend shapes) at its
// landmarks, and a workspace with no points at all.
static void test_kinematics_default_and_no_points(void** state) {
  (void)state;
  Setup su{io::default_model(), 10, {}};
  su.ids = su.model.landmark_vertices;
  check_model(su, 400);
  su.ids.clear();
  su.nb = 3;
  check_model(su, 500);
}

// A tree of 31 joints whose parents are not in index order (a model file may
// number them so), with pose blend shapes of its own size, 9 (31 - 1) = 270.
static void test_kinematics_other_tree(void** state) {
  (void)state;
  RandomModelOptions o;
  o.parents = random_tree(31, 21);
  o.posedirs_scale = 0.05;
  o.seed = 17;
  bool out_of_order = false;
  for (int k = 1; k < 31; ++k) out_of_order = out_of_order || o.parents[k] > k;
  assert_true(out_of_order);
  Setup su{make_random_model(o), 10, {}};
  assert_int_equal(su.model.num_joints(), 31);
  assert_int_equal(su.model.posedirs.cols(), 270);
  su.ids = some_ids(su.model.num_vertices(), 8);
  check_model(su, 600);
  // And a chain (the deepest tree) of 40 joints.
  std::vector<int> chain(40);
  for (int k = 0; k < 40; ++k) chain[k] = k - 1;
  o.parents = chain;
  o.seed = 19;
  Setup sc{make_random_model(o), 4, {}};
  sc.ids = some_ids(sc.model.num_vertices(), 9);
  check_model(sc, 700);
}

static void test_kinematics_one_hot_large_posedirs(void** state) {
  (void)state;
  RandomModelOptions o;
  o.one_hot_weights = true;
  o.posedirs_scale = 0.2;
  o.seed = 13;
  Setup su{make_random_model(o), 10, {}};
  su.ids = some_ids(su.model.num_vertices(), 7);
  check_model(su, 300);
  std::printf("worst relative Jacobian error over all checks: %.3e\n", g_worst);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_so3_derivatives),
      cmocka_unit_test(test_kinematics_full),
      cmocka_unit_test(test_kinematics_fewer_betas_no_posedirs),
      cmocka_unit_test(test_kinematics_default_and_no_points),
      cmocka_unit_test(test_kinematics_other_tree),
      cmocka_unit_test(test_kinematics_one_hot_large_posedirs),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
