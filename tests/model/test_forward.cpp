// Forward LBS (mvfit::forward) and the landmark evaluator (mvfit::Kinematics):
// values against first principles and against each other.
#include <Eigen/LU>  // determinant
#include <atomic>
#include <cstdlib>
#include <new>
#include <thread>

#include "core/common/error.hpp"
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

// Counts heap allocations so the test can check evaluate() makes none.
static std::atomic<long> g_allocs{0};
void* operator new(size_t n) {
  ++g_allocs;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, size_t) noexcept { std::free(p); }

#define EXPECT_LE(x, bound)                                                      \
  do {                                                                           \
    const double x_ = (x);                                                       \
    if (!(x_ <= (bound))) fail_msg("%s = %.3e > %.1e", #x, x_, (double)(bound)); \
  } while (0)

static std::vector<double> fwd_verts(const Model& m, const double* b, int nb, const double* p,
                                     const double* t) {
  std::vector<double> v(3 * m.num_vertices());
  forward(m, b, nb, p, t, v.data(), nullptr);
  return v;
}
static std::vector<double> fwd_joints(const Model& m, const double* b, int nb, const double* p,
                                      const double* t) {
  std::vector<double> j(3 * kSmplJoints);
  forward(m, b, nb, p, t, nullptr, j.data());
  return j;
}

static void test_rest_pose(void** state) {
  (void)state;
  const Model m = make_random_model();
  std::vector<double> z((3 * kSmplJoints), 0.0), betas(m.num_betas(), 0.0);
  std::vector<double> v(3 * m.num_vertices()), j(3 * kSmplJoints);
  forward(m, betas.data(), m.num_betas(), z.data(), nullptr, v.data(), j.data());
  EXPECT_LE(max_abs_diff(v.data(), m.v_template.data(), v.size()), 1e-12);
  const MatX3 jr = m.j_regressor * m.v_template;
  EXPECT_LE(max_abs_diff(j.data(), jr.data(), j.size()), 1e-12);
  // Null parameters mean zeros.
  std::vector<double> v2(v.size());
  forward(m, nullptr, 0, nullptr, nullptr, v2.data(), nullptr);
  EXPECT_LE(max_abs_diff(v.data(), v2.data(), v.size()), 1e-15);
}

static void test_translation_adds(void** state) {
  (void)state;
  const Model m = make_random_model();
  TestRng rng(7);
  const auto pose = random_pose(rng, 2.0);
  const auto betas = random_vec(rng, m.num_betas(), 2.0);
  const double t[3] = {0.3, -1.25, 4.0};
  const auto v0 = fwd_verts(m, betas.data(), m.num_betas(), pose.data(), nullptr);
  const auto v1 = fwd_verts(m, betas.data(), m.num_betas(), pose.data(), t);
  const auto j0 = fwd_joints(m, betas.data(), m.num_betas(), pose.data(), nullptr);
  const auto j1 = fwd_joints(m, betas.data(), m.num_betas(), pose.data(), t);
  double e = 0;
  for (size_t i = 0; i < v0.size(); ++i) e = std::max(e, std::abs(v1[i] - v0[i] - t[i % 3]));
  for (size_t i = 0; i < j0.size(); ++i) e = std::max(e, std::abs(j1[i] - j0[i] - t[i % 3]));
  EXPECT_LE(e, 1e-12);
}

// Rotating joint a from the rest pose turns exactly its subtree about p_a, rigidly.
static void test_one_joint_moves_subtree(void** state) {
  (void)state;
  RandomModelOptions o;
  o.one_hot_weights = true;
  o.posedirs_scale = 0.0;  // pose blend shapes would move other vertices too
  const Model m = make_random_model(o);
  TestRng rng(11);
  const auto betas = random_vec(rng, m.num_betas(), 1.5);
  const int nb = m.num_betas();
  const auto v0 = fwd_verts(m, betas.data(), nb, nullptr, nullptr);
  const auto j0 = fwd_joints(m, betas.data(), nb, nullptr, nullptr);
  for (int a = 0; a < kSmplJoints; ++a) {
    std::vector<double> pose((3 * kSmplJoints), 0.0);
    random_axis_angle(rng, rng.uniform(0.3, 3.0), &pose[3 * a]);
    const so3::Mat3 R = so3::rodrigues(so3::Vec3(pose[3 * a], pose[3 * a + 1], pose[3 * a + 2]));
    const auto v1 = fwd_verts(m, betas.data(), nb, pose.data(), nullptr);
    const auto j1 = fwd_joints(m, betas.data(), nb, pose.data(), nullptr);
    const so3::Vec3 pa(j0[3 * a], j0[3 * a + 1], j0[3 * a + 2]);
    double e = 0;
    for (int k = 0; k < kSmplJoints; ++k) {
      const so3::Vec3 p0(j0[3 * k], j0[3 * k + 1], j0[3 * k + 2]);
      const so3::Vec3 expect = at_or_below(m.parents, k, a) ? so3::Vec3(pa + R * (p0 - pa)) : p0;
      for (int c = 0; c < 3; ++c) e = std::max(e, std::abs(j1[3 * k + c] - expect[c]));
    }
    for (int i = 0; i < m.num_vertices(); ++i) {
      const int home = i % kSmplJoints;  // one-hot weight on the home joint
      const so3::Vec3 p0(v0[3 * i], v0[3 * i + 1], v0[3 * i + 2]);
      const so3::Vec3 expect =
          at_or_below(m.parents, home, a) ? so3::Vec3(pa + R * (p0 - pa)) : p0;
      for (int c = 0; c < 3; ++c) e = std::max(e, std::abs(v1[3 * i + c] - expect[c]));
    }
    EXPECT_LE(e, 1e-12);
  }
  // With smooth weights and pose blend shapes, joints outside the subtree still stay.
  const Model ms = make_random_model();
  const auto js0 = fwd_joints(ms, betas.data(), nb, nullptr, nullptr);
  for (int a = 0; a < kSmplJoints; ++a) {
    std::vector<double> pose((3 * kSmplJoints), 0.0);
    random_axis_angle(rng, 1.0, &pose[3 * a]);
    const auto js1 = fwd_joints(ms, betas.data(), nb, pose.data(), nullptr);
    for (int k = 0; k < kSmplJoints; ++k)
      if (!at_or_below(ms.parents, k, a) || k == a)
        EXPECT_LE(max_abs_diff(&js0[3 * k], &js1[3 * k], 3), 1e-13);
  }
}

static void check_kinematics_vs_forward(const Model& m, int nb, uint64_t seed) {
  TestRng rng(seed);
  std::vector<int> ids;
  for (int i = 0; i < 11; ++i) ids.push_back(rng.index(m.num_vertices()));
  Kinematics kin(m, ids, nb);
  PoseEval ev = kin.make_eval();
  for (int rep = 0; rep < 20; ++rep) {
    const auto pose = random_pose(rng, rep < 10 ? 3.2 : 12.0);
    const auto betas = random_vec(rng, nb, 3.0);
    const auto t = random_vec(rng, 3, 2.0);
    const auto v = fwd_verts(m, betas.data(), nb, pose.data(), t.data());
    const auto j = fwd_joints(m, betas.data(), nb, pose.data(), t.data());
    for (int jac = 0; jac < 2; ++jac) {
      kin.evaluate(betas.data(), pose.data(), t.data(), jac == 1, ev);
      EXPECT_LE(max_abs_diff(ev.joints.data(), j.data(), j.size()), 1e-12);
      double e = 0;
      for (size_t p = 0; p < ids.size(); ++p)
        e = std::max(e, max_abs_diff(ev.points.data() + 3 * p, &v[3 * ids[p]], 3));
      EXPECT_LE(e, 1e-12);
    }
  }
}

static void test_kinematics_matches_forward(void** state) {
  (void)state;
  const Model m = make_random_model();
  check_kinematics_vs_forward(m, m.num_betas(), 21);
  RandomModelOptions o;
  o.posedirs_scale = 0.0;
  check_kinematics_vs_forward(make_random_model(o), 10, 22);
}

static void test_fewer_betas(void** state) {
  (void)state;
  const Model m = make_random_model();
  TestRng rng(31);
  const auto pose = random_pose(rng, 2.5);
  auto betas = random_vec(rng, m.num_betas(), 2.0);
  for (int b = 4; b < m.num_betas(); ++b) betas[b] = 0.0;
  const auto v_all = fwd_verts(m, betas.data(), m.num_betas(), pose.data(), nullptr);
  const auto v4 = fwd_verts(m, betas.data(), 4, pose.data(), nullptr);
  EXPECT_LE(max_abs_diff(v_all.data(), v4.data(), v4.size()), 1e-14);
  const auto v0 = fwd_verts(m, nullptr, 0, pose.data(), nullptr);
  const auto b0 = std::vector<double>(m.num_betas(), 0.0);
  const auto vz = fwd_verts(m, b0.data(), m.num_betas(), pose.data(), nullptr);
  EXPECT_LE(max_abs_diff(v0.data(), vz.data(), v0.size()), 1e-14);
  check_kinematics_vs_forward(m, 4, 32);
  check_kinematics_vs_forward(m, 0, 33);
}

static void test_bad_arguments(void** state) {
  (void)state;
  const Model m = make_random_model();
  auto code_of = [](auto&& fn) {
    try {
      fn();
    } catch (const Error& e) {
      return e.code();
    }
    return Errc::ok;
  };
  assert_int_equal((int)code_of([&] { Kinematics k(m, {0, m.num_vertices()}, 10); }),
                   (int)Errc::inval);
  assert_int_equal((int)code_of([&] { Kinematics k(m, {-1}, 10); }), (int)Errc::inval);
  assert_int_equal((int)code_of([&] { Kinematics k(m, {0}, m.num_betas() + 1); }),
                   (int)Errc::inval);
  assert_int_equal((int)code_of([&] { Kinematics k(m, {0}, -1); }), (int)Errc::inval);
  Model raw = m;
  raw.order.clear();  // not finalized
  assert_int_equal((int)code_of([&] { Kinematics k(raw, {0}, 1); }), (int)Errc::inval);
  std::vector<double> v(3 * m.num_vertices()), pose((3 * kSmplJoints), 0.0);
  assert_int_equal(
      (int)code_of([&] { forward(m, nullptr, m.num_betas() + 1, nullptr, nullptr, v.data(), nullptr); }),
      (int)Errc::inval);
  pose[40] = std::nan("");
  assert_int_equal((int)code_of([&] { forward(m, nullptr, 0, pose.data(), nullptr, v.data(), nullptr); }),
                   (int)Errc::nonfinite);
  const double tinf[3] = {0, INFINITY, 0};
  assert_int_equal((int)code_of([&] { forward(m, nullptr, 0, nullptr, tinf, v.data(), nullptr); }),
                   (int)Errc::nonfinite);
}

static void test_evaluate_does_not_allocate(void** state) {
  (void)state;
  const Model m = make_random_model();
  Kinematics kin(m, {1, 5, 77, 200, 239}, 10);
  PoseEval ev = kin.make_eval();
  TestRng rng(41);
  const auto pose = random_pose(rng, 3.0);
  const auto betas = random_vec(rng, 10, 1.0);
  const double t[3] = {0.1, 0.2, 0.3};
  const long before = g_allocs.load();
  for (int i = 0; i < 10; ++i) kin.evaluate(betas.data(), pose.data(), t, i % 2 == 0, ev);
  assert_int_equal(g_allocs.load() - before, 0);
}

static void test_copy_has_own_workspace(void** state) {
  (void)state;
  const Model m = make_random_model();
  Kinematics kin(m, {1, 5, 77, 200, 239}, 10);
  TestRng rng(43);
  const auto pose = random_pose(rng, 3.0);
  const auto betas = random_vec(rng, 10, 1.0);
  const double t[3] = {0.1, 0.2, 0.3};
  // A copy owns its workspace: the original and a copy evaluated concurrently on
  // two threads both give their serial results (a shared workspace would race).
  Kinematics copy(kin);
  const auto pose2 = random_pose(rng, 3.0);
  PoseEval ref1 = kin.make_eval(), ref2 = kin.make_eval();
  kin.evaluate(betas.data(), pose.data(), t, true, ref1);
  kin.evaluate(betas.data(), pose2.data(), t, true, ref2);
  std::atomic<int> mismatches{0};
  auto worker = [&](Kinematics& k, const std::vector<double>& p, const PoseEval& ref) {
    PoseEval e = k.make_eval();
    for (int i = 0; i < 3000; ++i) {
      k.evaluate(betas.data(), p.data(), t, true, e);
      if ((e.points - ref.points).cwiseAbs().maxCoeff() != 0.0 ||
          (e.d_points_d_pose - ref.d_points_d_pose).cwiseAbs().maxCoeff() != 0.0)
        ++mismatches;
    }
  };
  std::thread a(worker, std::ref(kin), std::cref(pose), std::cref(ref1));
  std::thread b(worker, std::ref(copy), std::cref(pose2), std::cref(ref2));
  a.join();
  b.join();
  assert_int_equal(mismatches.load(), 0);
}

// Exact Rodrigues vs smplx's epsilon-perturbed formula: the documented gap.
static void test_rodrigues_vs_smplx(void** state) {
  (void)state;
  TestRng rng(51);
  double worst = 0;
  for (int i = 0; i < 200; ++i) {
    double r[3];
    random_axis_angle(rng, rng.uniform(0.0, 3.2), r);
    const so3::Vec3 v(r[0], r[1], r[2]);
    const so3::Mat3 R = so3::rodrigues(v);
    EXPECT_LE((R.transpose() * R - so3::Mat3::Identity()).cwiseAbs().maxCoeff(), 4e-15);
    EXPECT_LE(std::abs(R.determinant() - 1.0), 4e-15);
    worst = std::max(worst, (R - so3::rodrigues_smplx(v)).cwiseAbs().maxCoeff());
  }
  EXPECT_LE(worst, 1e-7);
  // At pi the axis is fixed and the trace is -1; zero is the identity.
  const so3::Vec3 ax = so3::Vec3(1, 2, -2) / 3.0;
  const so3::Mat3 Rpi = so3::rodrigues(M_PI * ax);
  EXPECT_LE((Rpi * ax - ax).norm(), 1e-15);
  EXPECT_LE(std::abs(Rpi.trace() + 1.0), 1e-15);
  EXPECT_LE((so3::rodrigues(so3::Vec3::Zero()) - so3::Mat3::Identity()).norm(), 0.0);
  // The small-angle branch joins the closed form continuously.
  // Across each threshold the change must be what the 2e-12 t step explains.
  for (double t : {1e-4, 2e-2}) {
    so3::Mat3 Ra, Ja, Rb, Jb;
    so3::rodrigues(t * (1 - 1e-12) * ax, Ra, Ja);
    so3::rodrigues(t * (1 + 1e-12) * ax, Rb, Jb);
    EXPECT_LE((Ra - Rb).cwiseAbs().maxCoeff(), 2 * 2e-12 * t + 2e-16);
    EXPECT_LE((Ja - Jb).cwiseAbs().maxCoeff(), 2 * 2e-12 * t + 2e-16);
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_rest_pose),
      cmocka_unit_test(test_translation_adds),
      cmocka_unit_test(test_one_joint_moves_subtree),
      cmocka_unit_test(test_kinematics_matches_forward),
      cmocka_unit_test(test_fewer_betas),
      cmocka_unit_test(test_bad_arguments),
      cmocka_unit_test(test_evaluate_does_not_allocate),
      cmocka_unit_test(test_copy_has_own_workspace),
      cmocka_unit_test(test_rodrigues_vs_smplx),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
