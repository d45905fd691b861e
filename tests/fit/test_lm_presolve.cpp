// The projected Levenberg-Marquardt pre-solve (core/fit/lm_presolve): from a
// perturbed pose it reaches the noise-free optimum of stage 2, never leaves
// the bounds (a start outside is clamped), keeps variables whose bound is
// active, and its multiplier estimates are the outward gradient there.
#include <cmath>
#include <cstdio>
#include <vector>

#include "core/fit/joint_limits.hpp"
#include "core/fit/lm_presolve.hpp"
#include "core/fit/stage_energy.hpp"
#include "core/layout/layout.hpp"
#include "io/npz/default_model.hpp"
#include "fit/synth.hpp"

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
extern "C" {
#include <cmocka.h>
}

using namespace mvfit;
using namespace mvfit::fit;

namespace {

struct Problem {
  const Model& m = io::default_model();
  FitLayout layout = from_layout(builtin_layout("BODY_25"), m);
  ModelKeypoints kp{m, layout, 10};
  ModelKeypoints kp_energy{m, layout, 10};
  StageEnergy e{kp_energy};
  BuiltinPosePrior prior;
  MatX3 target;
  std::vector<double> conf, fixed_betas = std::vector<double>(10, 0.0), lower, upper;
  synth::Truth truth;

  explicit Problem(int which, double prior_scale) {
    truth = synth::make_truths(8, 31)[static_cast<size_t>(which)];
    target = synth::truth_keypoints(kp, truth);
    conf.assign(static_cast<size_t>(layout.size()), 1.0);
    StageSetup s;
    s.kind = StageKind::keypoints;
    s.vars = StageVars{85, 0, 72, 82, 10};
    s.weights = FitOptions{}.stage2;
    s.weights.pose_prior *= prior_scale;
    s.weights.shape *= prior_scale;
    s.target = &target;
    s.conf = &conf;
    s.prior = &prior;
    s.fixed_betas = fixed_betas.data();
    e.setup(s);
    const JointLimits& lim = default_joint_limits();
    lower.assign(85, -1e20);
    upper.assign(85, 1e20);
    for (int i = 0; i < 72; ++i) {
      lower[i] = lim.lower[i];
      upper[i] = lim.upper[i];
    }
    for (int i = 72; i < 82; ++i) {
      lower[i] = -3;
      upper[i] = 3;
    }
  }
  std::vector<double> truth_x() const {
    std::vector<double> x(85);
    for (int i = 0; i < 72; ++i) x[i] = truth.pose[i];
    for (int i = 0; i < 10; ++i) x[72 + i] = truth.betas[i];
    for (int i = 0; i < 3; ++i) x[82 + i] = truth.trans[i];
    return x;
  }
  std::vector<double> clamped(std::vector<double> x) const {
    for (int i = 0; i < 85; ++i) x[i] = std::min(std::max(x[i], lower[i]), upper[i]);
    return x;
  }
  double keypoint_error(const std::vector<double>& x) {
    KeypointEval ev = kp.make_eval();
    kp.evaluate(x.data() + 72, x.data(), x.data() + 82, false, ev);
    return (ev.points - target).rowwise().norm().mean();
  }
};

void test_reaches_the_optimum(void**) {
  testing::TestRng rng(3);
  for (int which = 0; which < 8; ++which) {
    Problem p(which, 1e-3);  // priors nearly off: the truth is the optimum
    std::vector<double> x0 = p.truth_x();
    for (int i = 3; i < 72; ++i) x0[i] += rng.uniform(-0.08, 0.08);
    for (int i = 72; i < 82; ++i) x0[i] = 0.0;  // mean shape
    x0[82] += 0.03;
    const PresolveResult r = lm_presolve(p.e, x0, p.lower, p.upper, 40, 1e-12);
    const double err0 = p.keypoint_error(p.clamped(x0));
    const double err = p.keypoint_error(r.x);
    std::printf("pose %d: %d iterations, keypoint error %.2f -> %.4f mm, objective %.1f -> %.4f\n", which,
                r.iterations, 1e3 * err0, 1e3 * err, r.f0, r.f);
    assert_true(r.f < 1e-3 * r.f0);
    assert_true(err < 0.5e-3);
    for (int i = 0; i < 85; ++i) {
      assert_true(r.x[i] >= p.lower[i] && r.x[i] <= p.upper[i]);
      assert_true(r.z_lower[i] >= 0.0 && r.z_upper[i] >= 0.0);
    }
  }
}

void test_bounds_and_multipliers(void**) {
  Problem p(2, 1.0);
  // Start far outside the limits: the start is clamped, the result stays inside.
  std::vector<double> x0 = p.truth_x();
  for (int i = 3; i < 72; ++i) x0[i] = (i % 2 ? 1 : -1) * 5.0;
  const PresolveResult r = lm_presolve(p.e, x0, p.lower, p.upper, 30, 1e-9);
  assert_true(r.f < r.f0);
  int active = 0;
  std::vector<double> g(85);
  p.e.gradient(r.x.data(), g.data());
  double dual_inf = 0;  // the largest gradient no active bound holds (what solve_stage certifies on)
  for (int i = 0; i < 85; ++i) {
    assert_true(r.x[i] >= p.lower[i] && r.x[i] <= p.upper[i]);
    if (!((r.x[i] == p.lower[i] && g[i] > 0) || (r.x[i] == p.upper[i] && g[i] < 0)))
      dual_inf = std::max(dual_inf, std::abs(g[i]));
    if (r.x[i] == p.lower[i] && g[i] > 0) {
      ++active;
      assert_true(std::abs(r.z_lower[i] - std::max(g[i], 1e-8)) <= 1e-12 * std::max(1.0, g[i]));
    }
    if (r.x[i] == p.upper[i] && g[i] < 0) {
      ++active;
      assert_true(std::abs(r.z_upper[i] - std::max(-g[i], 1e-8)) <= 1e-12 * std::max(1.0, -g[i]));
    }
  }
  std::printf("from outside the limits: objective %.1f -> %.1f, %d bounds active with outward gradient, dual "
              "infeasibility %.3g\n", r.f0, r.f, active, r.dual_inf);
  assert_true(active > 0);  // the case dual_inf must leave out
  assert_true(std::abs(r.dual_inf - dual_inf) <= 1e-12 * std::max(1.0, dual_inf));
  // Zero iterations: the start, clamped.
  const PresolveResult z = lm_presolve(p.e, x0, p.lower, p.upper, 0, 1e-9);
  assert_int_equal(z.iterations, 0);
  const std::vector<double> c = p.clamped(x0);
  for (int i = 0; i < 85; ++i) assert_true(z.x[i] == c[i]);
}

}  // namespace

int main() {
  const CMUnitTest tests[] = {
      cmocka_unit_test(test_reaches_the_optimum),
      cmocka_unit_test(test_bounds_and_multipliers),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
