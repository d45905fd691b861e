// Kinematics' held mode (hold / evaluate_held) against the full evaluation at
// the same pose: joints, points, rotations, angular velocities and the pose
// Jacobians' free columns, on random models (blended skinning with pose blend
// shapes; a tree whose parents are out of index order) and free sets with
// branching, a free root, and held joints below free ones.
#include <cmath>
#include <cstdio>
#include <vector>

#include "common/random_model.hpp"
#include "core/common/error.hpp"
#include "core/model/kinematics.hpp"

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

namespace {

constexpr int kNb = 8;

double max_diff(const MatX& a, const MatX& b) {
  if (a.rows() != b.rows() || a.cols() != b.cols()) return INFINITY;
  return a.size() ? (a - b).cwiseAbs().maxCoeff() : 0.0;
}

// The held evaluation at pose (the free joints' values of pose, the held ones
// of it too) against evaluate() there; returns the largest difference.
double compare(Kinematics& kin, const std::vector<double>& betas, const std::vector<double>& pose,
               const std::vector<int>& free, PoseEval& held, PoseEval& full) {
  const double trans[3] = {0.3, -0.2, 1.1};
  kin.evaluate(betas.data(), pose.data(), trans, true, full);
  kin.evaluate_held(pose.data(), trans, true, held);
  const int nj = kin.model().num_joints(), np = static_cast<int>(kin.vertex_ids().size());
  const int nf = static_cast<int>(free.size());
  MatX fj(3 * nj, 3 * nf), fp(3 * np, 3 * nf);  // the full Jacobians' free columns
  for (int f = 0; f < nf; ++f) {
    fj.middleCols(3 * f, 3) = full.d_joints_d_pose.middleCols(3 * free[f], 3);
    fp.middleCols(3 * f, 3) = full.d_points_d_pose.middleCols(3 * free[f], 3);
  }
  double d = std::max({max_diff(held.joints, full.joints), max_diff(held.points, full.points),
                       max_diff(held.d_joints_d_pose, fj), max_diff(held.d_points_d_pose, fp)});
  for (int k = 0; k < nj; ++k) {
    d = std::max(d, (held.rotations[k] - full.rotations[k]).cwiseAbs().maxCoeff());
    d = std::max(d, (held.angular[k] - full.angular[k]).cwiseAbs().maxCoeff());
  }
  // Without Jacobians: the same positions.
  PoseEval plain = kin.make_held_eval();
  kin.evaluate_held(pose.data(), trans, false, plain);
  d = std::max({d, max_diff(plain.joints, full.joints), max_diff(plain.points, full.points)});
  if (held.d_joints_d_betas.cols() != 0 || held.d_points_d_betas.cols() != 0) d = INFINITY;
  return d;
}

void run(const Model& m, const std::vector<std::vector<int>>& free_sets, const char* what) {
  std::vector<int> ids;
  for (int v = 0; v < m.num_vertices(); v += 3) ids.push_back(v);
  Kinematics kin(m, ids, kNb);
  TestRng rng(11);
  const int np = m.num_pose_params();
  std::vector<double> betas(kNb), pose(static_cast<size_t>(np));
  for (double& b : betas) b = rng.uniform(-1.5, 1.5);
  PoseEval held = kin.make_held_eval(), full = kin.make_eval();
  for (const std::vector<int>& free : free_sets) {
    for (double& v : pose) v = rng.uniform(-0.8, 0.8);
    kin.hold(betas.data(), pose.data(), free);
    double worst = 0.0;
    for (int trial = 0; trial < 4; ++trial) {  // the free joints move, the held ones stay
      for (const int j : free)
        for (int c = 0; c < 3; ++c) pose[3 * j + c] = rng.uniform(-1.2, 1.2);
      worst = std::max(worst, compare(kin, betas, pose, free, held, full));
    }
    std::printf("%s, %zu free joints (first %d): largest difference to the full evaluation %.2e\n", what, free.size(),
                free.front(), worst);
    // Metre-sized values through the same formulas in another order: rounding (~1e-15).
    assert_true(worst < 1e-12);
  }
}

void test_blended_model(void**) {
  const Model m = make_random_model({240, kNb, 31, false, 0.05, 0.02, {}});
  // The hands (wrists and below); a branching free joint (spine3 and its three
  // children); the root (everything moves); free knees with their held ankles
  // and feet below; again the hands (a second hold on the same buffers).
  run(m, {{20, 21, 22, 23}, {9, 12, 13, 14}, {0, 16}, {4, 5}, {20, 21, 22, 23}}, "blended skinning, blend shapes");
}

void test_out_of_order_tree(void**) {
  const Model m = make_random_model({180, kNb, 32, true, 0.03, 0.02, random_tree(17, 5)});
  run(m, {{1, 4, 9}, {0}, {2, 3, 5, 6, 7, 8, 10, 11, 12, 13, 14, 15, 16}}, "out-of-order tree, one-hot skinning");
}

void test_bad_calls(void**) {
  const Model m = make_random_model({120, kNb, 33, false, 0.02, 0.02, {}});
  Kinematics kin(m, {1, 2}, kNb);
  std::vector<double> betas(kNb, 0.1), pose(static_cast<size_t>(m.num_pose_params()), 0.2);
  const double trans[3] = {0, 0, 0};
  PoseEval out = kin.make_held_eval();
  auto code = [&](auto&& call) {
    try {
      call();
    } catch (const Error& e) {
      return e.code();
    }
    return Errc::ok;
  };
  assert_true(code([&] { kin.evaluate_held(pose.data(), trans, true, out); }) == Errc::inval);  // no hold() yet
  assert_true(code([&] { kin.hold(betas.data(), pose.data(), {3, 2}); }) == Errc::inval);       // not ascending
  assert_true(code([&] { kin.hold(betas.data(), pose.data(), {5, 5}); }) == Errc::inval);       // repeated
  assert_true(code([&] { kin.hold(betas.data(), pose.data(), {24}); }) == Errc::inval);         // out of range
  assert_true(code([&] { kin.hold(betas.data(), pose.data(), {-1}); }) == Errc::inval);
  assert_true(code([&] { kin.hold(betas.data(), pose.data(), {20}); }) == Errc::ok);
  assert_true(code([&] { kin.evaluate_held(pose.data(), trans, true, out); }) == Errc::ok);
  assert_int_equal(out.d_joints_d_pose.cols(), 3);
}

}  // namespace

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_blended_model),
      cmocka_unit_test(test_out_of_order_tree),
      cmocka_unit_test(test_bad_calls),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
