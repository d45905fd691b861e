// Joints beyond pi (pose_wrap.hpp): the rewrap is the same rotation, and a warm
// fit that the per-axis limits let alias an elbow past pi comes back.
#include <cmath>
#include <cstdio>
#include <algorithm>
#include <vector>

#include "core/fit/fit_2d.hpp"
#include "core/fit/joint_limits.hpp"
#include "core/fit/pose_wrap.hpp"
#include "core/fit/rotation.hpp"
#include "core/layout/layout.hpp"
#include "io/npz/default_model.hpp"
#include "fit/synth.hpp"

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
extern "C" {
#include <cmocka.h>
}

using namespace mvfit;
using namespace mvfit::fit;

namespace {

// The demo's reach (end) and squat (start) in SMPL's y-up frame (src/cli/scene.cpp).
void reach_pose(double* p, double s) {
  synth::set(p, 3, 0.25 * s, 0, 0);
  synth::set(p, 6, 0.15 * s, 0.1 * s, 0);
  synth::set(p, 17, 0, 1.3 * s, 1.15 * (1 - s));
  synth::set(p, 19, 0, 0.6 * (1 - s), 0);
  synth::set(p, 16, 0, -0.4 * s, -1.15 + 0.9 * s);
  synth::set(p, 18, 0, -0.3 - 0.5 * s, 0);
  synth::set(p, 4, 0.1 * s, 0, 0);
  synth::set(p, 5, 0.1 * s, 0, 0);
  synth::set(p, 15, 0.2 * s, 0.2 * s, 0);
}
void squat_pose(double* p, double s) {
  synth::set(p, 1, -1.25 * s, 0, 0.12 * s);
  synth::set(p, 2, -1.25 * s, 0, -0.12 * s);
  synth::set(p, 4, 1.9 * s, 0, 0);
  synth::set(p, 5, 1.9 * s, 0, 0);
  synth::set(p, 7, -0.55 * s, 0, 0);
  synth::set(p, 8, -0.55 * s, 0, 0);
  synth::set(p, 3, 0.35 * s, 0, 0);
  synth::set(p, 17, 0.0, 1.2 * s, 1.15 * (1 - s));
  synth::set(p, 16, 0.0, -1.2 * s, -1.15 * (1 - s));
}

// rewrap_beyond_pi: the same rotation at the principal angle (limits wide
// enough not to clamp), clamped into tight ones, joints within pi untouched.
void test_rewrap(void**) {
  testing::TestRng rng(3);
  JointLimits wide, tight = default_joint_limits();
  wide.lower.assign(72, -7.0);
  wide.upper.assign(72, 7.0);
  for (int trial = 0; trial < 200; ++trial) {
    double pose[72], orig[72];
    for (double& v : pose) v = rng.uniform(-0.5, 0.5);
    const int j = 1 + trial % 23;  // one joint past pi, angle in (pi, 2 pi)
    const Eigen::Vector3d axis = Eigen::Vector3d(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)).normalized();
    const double a = rng.uniform(M_PI + 1e-3, 2 * M_PI - 1e-3);
    for (int c = 0; c < 3; ++c) pose[3 * j + c] = a * axis[c];
    std::copy(pose, pose + 72, orig);
    assert_int_equal(joints_beyond_pi(wide, pose), 1);
    assert_int_equal(rewrap_beyond_pi(wide, pose), 1);
    assert_int_equal(joints_beyond_pi(wide, pose), 0);
    const Eigen::Vector3d before(orig + 3 * j), after(pose + 3 * j);
    assert_true(std::abs(after.norm() - (2 * M_PI - a)) < 1e-12);
    assert_true((rodrigues(before) - rodrigues(after)).cwiseAbs().maxCoeff() < 1e-12);
    for (int i = 0; i < 72; ++i)
      if (i / 3 != j) assert_true(pose[i] == orig[i]);  // bit for bit
    std::copy(orig, orig + 72, pose);
    assert_int_equal(rewrap_beyond_pi(tight, pose), 1);
    assert_true(within_limits(tight, pose) || !within_limits(tight, orig));  // the others were not clamped
    for (int c = 3 * j; c < 3 * j + 3; ++c) assert_true(pose[c] >= tight.lower[c] && pose[c] <= tight.upper[c]);
  }
  double rest[72] = {0};
  assert_int_equal(rewrap_beyond_pi(wide, rest), 0);
}

// The wrapped minimum: a warm fit of the demo's first squat frame after its
// last reach frame (a turn of 2-3 rad between them, arms from forward to down).
// Per-axis limits let the elbows and shoulders reach |theta| ~ 4.3; without the
// rewrap 24 of these 200 frames end beyond pi, at 12-36 mm (the others ~5 mm).
// Now none may, and every frame the rewrap or the cold refit acted on ends within
// 8 mm (largest 6.0 mm: margin for another compiler's rounding moving Ipopt's
// stops). Restarts off, the re-solve alone: 28 rewrapped, all within pi, 4 of
// them still in a wrong basin (up to 64 mm), which is why a cold fit follows it.
struct TurnStats {
  int rewrapped = 0, restarted = 0, beyond = 0, acted_bad = 0;
  double acted_worst = 0.0;
};

TurnStats warm_turns(double restart_mpjpe) {
  const Model& m = io::default_model();
  const FitLayout layout = from_layout(builtin_layout("BODY_25"), m);
  ModelKeypoints kp(m, layout, 10);
  const Rig rig = synth::make_rig(4);
  Triangulator tri(rig);
  testing::TestRng brng(5);
  TurnStats st;
  FitOptions o;
  o.warm_restart_mpjpe = restart_mpjpe;
  Fitter f(m, o);
  f.set_layout(layout);
  for (int trial = 0; trial < 200; ++trial) {
    synth::Truth a, b;
    a.betas.assign(10, 0.0);
    for (int i = 0; i < 4; ++i) a.betas[i] = brng.uniform(-1.2, 1.2);
    b.betas = a.betas;
    const double yaw = brng.uniform(-M_PI, M_PI);
    const double turn = brng.uniform(2.0, 3.1) * (brng.uniform() < 0.5 ? -1 : 1);
    reach_pose(a.pose, brng.uniform(0.0, 0.15));
    squat_pose(b.pose, brng.uniform(0.0, 0.1));
    a.pose[1] = yaw;
    b.pose[1] = yaw + turn;
    testing::TestRng rng(100 + trial);
    f.reset();
    const FitResult ra = fit_2d(f, tri, synth::project(rig, synth::truth_keypoints(kp, a), 2.0, rng).data(), layout.size());
    assert_true(ra.ok());
    const MatX3 pb = synth::truth_keypoints(kp, b);
    const FitResult rb = fit_2d(f, tri, synth::project(rig, pb, 2.0, rng).data(), layout.size());
    assert_true(rb.ok() && (rb.warm || rb.restarted));
    const double e = (rb.keypoints - pb).rowwise().norm().mean();
    st.beyond += joints_beyond_pi(default_joint_limits(), rb.pose.data()) > 0;
    st.rewrapped += rb.stage[1].rewrapped;
    st.restarted += rb.restarted;
    if (rb.stage[1].rewrapped || rb.restarted) {
      st.acted_worst = std::max(st.acted_worst, e);
      st.acted_bad += e > 0.008;
    }
  }
  std::printf("warm turns, restart at %.0f mm: %d rewrapped, %d refitted cold, %d beyond pi; where they acted: worst "
              "%.1f mm, %d over 8 mm\n",
              1000 * restart_mpjpe, st.rewrapped, st.restarted, st.beyond, 1000 * st.acted_worst, st.acted_bad);
  return st;
}

void test_warm_turn(void**) {
  const TurnStats def = warm_turns(FitOptions{}.warm_restart_mpjpe);
  assert_int_equal(def.beyond, 0);
  assert_int_equal(def.acted_bad, 0);
  assert_true(def.rewrapped + def.restarted >= 12);  // the case still reproduces (10 + 9 here)
  const TurnStats alone = warm_turns(0.0);
  assert_int_equal(alone.beyond, 0);
  assert_int_equal(alone.restarted, 0);
  assert_true(alone.rewrapped >= 12);  // 19 here
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_rewrap),
      cmocka_unit_test(test_warm_turn),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
