// Accuracy on synthetic ground truth made with the embedded default body: 54
// hand-designed and perturbed poses (synth.hpp), uniform shapes, any yaw, four
// cameras; BODY_25 keypoints projected, triangulated and fitted.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "core/fit/fit_2d.hpp"
#include "core/fit/joint_limits.hpp"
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

constexpr int kFrames = 54;

struct Stats {
  double mean = 0, worst = 0, hard_mean = 0;  // layout keypoints vs the true ones
  double joints_mean = 0;                      // the 24 SMPL joints vs the true ones
  int hard = 0;
  std::vector<double> per_frame;
};

// Mean distance between the fitted and true 24 SMPL joints (metres).
double joint_error(ModelKeypoints& joints, const FitResult& r, const synth::Truth& t) {
  KeypointEval a = joints.make_eval(), b = joints.make_eval();
  joints.evaluate(r.betas.data(), r.pose.data(), r.trans, false, a);
  joints.evaluate(t.betas.data(), t.pose, t.trans, false, b);
  return (a.points - b.points).rowwise().norm().mean();
}

Stats run(double noise_px, bool boc, double prior_scale, int* limit_violations, bool print,
          double reprojection = 0.0, double keypoints = 1.0) {
  const Model& m = io::default_model();
  const FitLayout layout = from_layout(builtin_layout("BODY_25"), m);
  FitOptions o;
  o.use_boc = boc;
  // Nearly unregularized (prior_scale 0.001), the data term alone: Ipopt needs up
  // to 76 iterations on the deep squat with the segment-length shape space; the
  // run tests what the data term reaches, not the default iteration budget.
  if (prior_scale < 1.0) o.max_iter_stage2 = 150;
  o.stage1.pose_prior *= prior_scale;
  o.stage2.pose_prior *= prior_scale;
  o.stage2.shape *= prior_scale;
  o.stage2.reprojection = reprojection;
  o.stage2.keypoints = keypoints;
  Fitter fitter(m, o);
  fitter.set_layout(layout);
  ModelKeypoints kp(m, layout, 10);
  ModelKeypoints joints(m, joints_layout(m), 10);
  const Rig rig = synth::make_rig(4);
  Triangulator tri(rig);
  const std::vector<synth::Truth> truths = synth::make_truths(kFrames, 17);
  testing::TestRng rng(99);
  Stats s;
  for (const synth::Truth& t : truths) {
    const MatX3 pts = synth::truth_keypoints(kp, t);
    const std::vector<double> obs = synth::project(rig, pts, noise_px, rng);
    fitter.reset();  // independent frames: cold fits
    const FitResult r = fit_2d(fitter, tri, obs.data(), layout.size());
    assert_true(r.ok());
    if (!within_limits(default_joint_limits(), r.pose.data(), 0.0)) ++*limit_violations;
    for (double b : r.betas)
      if (std::abs(b) > o.shape_bound) ++*limit_violations;
    const double ej = joint_error(joints, r, t);
    const double e = (r.keypoints - pts).rowwise().norm().mean();
    s.joints_mean += ej / truths.size();
    if (print)
      std::printf("  %-16s kp err %6.2f mm  joints %6.2f mm mpjpe-kp %6.2f mm  it %2d+%2d  %s/%s\n", t.name.c_str(),
                  1000 * e, 1000 * ej, 1000 * r.mpjpe, r.stage[0].iterations, r.stage[1].iterations,
                  r.stage[0].status_name.c_str(), r.stage[1].status_name.c_str());
    s.per_frame.push_back(e);
    s.mean += e;
    s.worst = std::max(s.worst, e);
    if (t.hard) {
      s.hard_mean += e;
      ++s.hard;
    }
  }
  s.mean /= truths.size();
  s.hard_mean /= std::max(1, s.hard);
  std::printf("noise %.1f px, BOC %s, priors x%g, 3D x%g, 2D x%g: keypoint error mean %.2f mm, worst %.2f mm, "
              "hard poses %.2f mm; 24 joints mean %.2f mm\n", noise_px, boc ? "on " : "off",
              prior_scale, keypoints, reprojection, 1000 * s.mean, 1000 * s.worst, 1000 * s.hard_mean, 1000 * s.joints_mean);
  return s;
}

bool verbose() { return std::getenv("FIT_VERBOSE") != nullptr; }

void test_noise_free(void**) {
  int viol = 0;
  const Stats weak = run(0.0, true, 0.001, &viol, verbose());
  const Stats s = run(0.0, true, 1.0, &viol, verbose());
  assert_int_equal(viol, 0);
  assert_true(weak.mean < 0.001);
  assert_true(weak.worst < 0.003);
  assert_true(s.mean < 0.004);
  assert_true(s.worst < 0.008);
}

void test_noise_2px_and_boc(void**) {
  int viol = 0;
  const Stats on = run(2.0, true, 1.0, &viol, verbose());
  const Stats off = run(2.0, false, 1.0, &viol, verbose());
  assert_int_equal(viol, 0);
  assert_true(on.mean < 0.015);
  assert_true(on.mean <= off.mean * 1.02);
  // BOC must not hurt the hard poses either (within 2 %, as the mean): with the
  // learned prior on and off differ by 0.5 % (5.62 vs 5.59 mm), with the hand-tuned
  // one they were equal to 0.01 mm.
  assert_true(on.hard_mean <= off.hard_mean * 1.02);
}

void test_reprojection_scan(void**) {
  if (!std::getenv("FIT_SCAN")) return;
  int viol = 0;
  for (double w : {0.0, 0.1, 0.3, 1.0, 3.0}) run(2.0, true, 1.0, &viol, false, w, 1.0);
  for (double w : {0.3, 1.0, 3.0}) run(2.0, true, 1.0, &viol, false, w, 1e-3);
  run(0.0, true, 0.001, &viol, false, 1.0, 1e-6);
}

// Warm start from the bound multipliers: refitting the same frame (a person
// standing still) starts at the optimum, so Ipopt must stop within a few
// iterations at the same fit (when the first fit converged); a primal-only
// warm start (the barrier re-centres the start point) takes many more. Six
// poses, 2 px noise, each frame fitted twice.
void test_warm_start_at_optimum(void**) {
  const Model& m = io::default_model();
  const FitLayout layout = from_layout(builtin_layout("BODY_25"), m);
  ModelKeypoints kp(m, layout, 10);
  const Rig rig = synth::make_rig(4);
  Triangulator tri(rig);
  const std::vector<synth::Truth> truths = synth::make_truths(6, 23);
  testing::TestRng rng(5);
  int warm_max = 0, primal_sum = 0, warm_sum = 0, converged_first = 0;
  for (const synth::Truth& t : truths) {
    const std::vector<double> obs = synth::project(rig, synth::truth_keypoints(kp, t), 2.0, rng);
    for (bool multipliers : {true, false}) {
      FitOptions o;  // shape free in both frames: the same stage-2 problem
      o.warm_multipliers = multipliers;
      o.presolve_iter = 0;  // Ipopt's own warm start alone
      Fitter fitter(m, o);
      fitter.set_layout(layout);
      const FitResult first = fit_2d(fitter, tri, obs.data(), layout.size());
      const FitResult again = fit_2d(fitter, tri, obs.data(), layout.size());
      assert_true(first.ok() && again.ok());
      assert_true(again.warm && !again.restarted);
      assert_true(again.stage[1].warm_multipliers == multipliers);
      const double moved = (again.keypoints - first.keypoints).rowwise().norm().maxCoeff();
      std::printf("  %-14s multipliers %d: first %2d+%2d %s, refit %2d %s, moved %.3f mm\n", t.name.c_str(),
                  multipliers, first.stage[0].iterations, first.stage[1].iterations,
                  first.stage[1].status_name.c_str(), again.stage[1].iterations,
                  again.stage[1].status_name.c_str(), 1e3 * moved);
      const bool converged = first.stage[1].status_name == "Solve_Succeeded" ||
                             first.stage[1].status_name == "Solved_To_Acceptable_Level";
      if (multipliers) {
        // A first fit stopped by the iteration limit was not at the optimum: its
        // refit goes on optimizing (the default body's walk_c: 60 iterations
        // without the pre-solve this test switches off, then 0.24 mm more).
        if (converged) {
          warm_max = std::max(warm_max, again.stage[1].iterations);
          assert_true(moved < 2e-4);  // the same fit (0.2 mm)
          ++converged_first;
          warm_sum += again.stage[1].iterations;
        }
      } else if (converged) {
        primal_sum += again.stage[1].iterations;
      }
    }
  }
  std::printf("refit at the optimum (%d converged first fits): stage 2 iterations, multipliers %d "
              "(max %d), primal only %d\n", converged_first, warm_sum, warm_max, primal_sum);
  assert_true(converged_first >= 5);  // of 6: the check above must see most poses
  assert_true(warm_max <= 5);
  assert_true(2 * warm_sum < primal_sum);
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_noise_free),
      cmocka_unit_test(test_noise_2px_and_boc),
      cmocka_unit_test(test_warm_start_at_optimum),
      cmocka_unit_test(test_reprojection_scan),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
