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
  double shape_mean = 0;                       // rest-pose vertices of the fitted vs the true shape
  double root_deg = 0;                         // global orientation error (degrees), mean
  int hard = 0;
  int stage2_iterations = 0;                   // Ipopt's, summed over the frames
  std::vector<double> per_frame;
};

// Mean distance between the rest-pose vertices of two shapes (metres): the
// shape alone, whatever the pose.
double shape_error(const Model& m, const std::vector<double>& a, const std::vector<double>& b) {
  Eigen::VectorXd d(m.num_betas());
  for (int i = 0; i < m.num_betas(); ++i) d[i] = a[static_cast<size_t>(i)] - b[static_cast<size_t>(i)];
  const Eigen::VectorXd dv = m.shapedirs * d;
  return Eigen::Map<const MatX3>(dv.data(), dv.size() / 3, 3).rowwise().norm().mean();
}

// Angle between two global orientations (axis-angle pose[0..2]), degrees.
double root_angle_deg(const double* a, const double* b) {
  auto rot = [](const double* r) {
    const Eigen::Vector3d v(r[0], r[1], r[2]);
    return v.norm() < 1e-12 ? Eigen::Matrix3d::Identity()
                            : Eigen::AngleAxisd(v.norm(), v.normalized()).toRotationMatrix();
  };
  return Eigen::AngleAxisd(rot(a).transpose() * rot(b)).angle() * 180.0 / M_PI;
}

// Mean distance between the fitted and true 24 SMPL joints (metres).
double joint_error(ModelKeypoints& joints, const FitResult& r, const synth::Truth& t) {
  KeypointEval a = joints.make_eval(), b = joints.make_eval();
  joints.evaluate(r.betas.data(), r.pose.data(), r.trans, false, a);
  joints.evaluate(t.betas.data(), t.pose, t.trans, false, b);
  return (a.points - b.points).rowwise().norm().mean();
}

Stats run(double noise_px, bool boc, double prior_scale, int* limit_violations, bool print,
          double reprojection = 0.0, double keypoints = 1.0, int presolve_iter = -1) {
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
  if (presolve_iter >= 0) o.presolve_iter = presolve_iter;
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
    s.shape_mean += shape_error(m, r.betas, t.betas) / truths.size();
    s.root_deg += root_angle_deg(r.pose.data(), t.pose) / truths.size();
    s.stage2_iterations += r.stage[1].iterations;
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
  std::printf("noise %.1f px, BOC %s, priors x%g, 3D x%g, 2D x%g%s: keypoint error mean %.2f mm, worst %.2f mm, "
              "hard poses %.2f mm; 24 joints mean %.2f mm; shape %.2f mm; root %.2f deg; stage 2 iterations %d\n",
              noise_px, boc ? "on " : "off", prior_scale, keypoints, reprojection,
              presolve_iter == 0 ? ", no pre-solve" : "", 1000 * s.mean, 1000 * s.worst, 1000 * s.hard_mean,
              1000 * s.joints_mean, 1000 * s.shape_mean, s.root_deg, s.stage2_iterations);
  return s;
}

bool verbose() { return std::getenv("FIT_VERBOSE") != nullptr; }

// Bounds: the figures when written (fixed seeds, so the same build gives the
// same numbers) with about 20 % margin for another compiler's or CPU's rounding
// moving Ipopt's acceptable-level stop; the tiny weak-prior errors get 2x.
// The 24 joints include those BODY_25 does not see (spine, collars, hands, feet
// twist), so they stay above the keypoint error even without priors; the shape
// is compared on the rest-pose mesh, the pose by its global orientation.
void test_noise_free(void**) {
  int viol = 0;
  const Stats weak = run(0.0, true, 0.001, &viol, verbose());
  const Stats s = run(0.0, true, 1.0, &viol, verbose());
  assert_int_equal(viol, 0);
  // Priors x0.001: keypoints 0.06 / 0.17 mm, joints 8.86 mm, shape 5.05 mm, root 6.76 deg.
  // Since BODY_25's neck is the midpoint of the shoulder points (2026-12-18) no
  // keypoint sees SMPL's neck joint, which leaves the shape a little freer
  // without priors: 6.20 mm (joints 8.77 mm).
  assert_true(weak.mean < 0.12e-3);
  assert_true(weak.worst < 0.34e-3);
  assert_true(weak.joints_mean < 10.6e-3);
  assert_true(weak.shape_mean < 7.4e-3);
  assert_true(weak.root_deg < 8.1);
  // Default priors: keypoints 3.26 / 4.48 mm, joints 13.53 mm, shape 14.83 mm, root 10.76 deg.
  assert_true(s.mean < 3.9e-3);
  assert_true(s.worst < 5.4e-3);
  assert_true(s.joints_mean < 16.2e-3);
  assert_true(s.shape_mean < 17.8e-3);
  assert_true(s.root_deg < 12.9);
}

void test_noise_2px_and_boc(void**) {
  int viol = 0;
  const Stats on = run(2.0, true, 1.0, &viol, verbose());
  const Stats off = run(2.0, false, 1.0, &viol, verbose());
  const Stats on0 = run(2.0, true, 1.0, &viol, false, 0.0, 1.0, 0);
  const Stats off0 = run(2.0, false, 1.0, &viol, false, 0.0, 1.0, 0);
  assert_int_equal(viol, 0);
  // When written: keypoints 5.66 mm, joints 15.48 mm, shape 15.18 mm, root 11.18 deg (20 % margin).
  assert_true(on.mean < 6.8e-3);
  assert_true(on.joints_mean < 18.6e-3);
  assert_true(on.shape_mean < 18.2e-3);
  assert_true(on.root_deg < 13.4);
  // BOC's start used to keep stage 2 out of a wrong minimum: without it three
  // arms-overhead frames ended with a shoulder or elbow beyond pi at 13.6-18.0 mm
  // (mean 6.04, hard poses 6.77 mm against BOC on's 5.54 / 5.60). Since such a
  // joint is rewrapped and the stage re-solved (pose_wrap.hpp) BOC off is as
  // accurate (5.51 mean, 7.06 worst, 5.59 hard when written); what BOC still
  // buys is the start (iterations below). Worst below 8.5 mm: no frame may stay
  // in the wrapped minimum (20 % margin over 7.06).
  assert_true(off.worst < 8.5e-3);
  assert_true(on.worst < 8.5e-3);
  assert_true(on.mean < 1.03 * off.mean);
  assert_true(on.hard_mean < 1.03 * off.hard_mean);
  // And the start it gives stage 2: from stage 1's pose the LM pre-solve runs and
  // Ipopt has little left (91 iterations over the 54 frames when written, against
  // 731 from the bare initialisation); without the pre-solve the start alone
  // still saves Ipopt iterations (617 against 731), at the same accuracy.
  assert_true(4 * on.stage2_iterations < off.stage2_iterations);
  assert_true(on0.stage2_iterations < 0.95 * off0.stage2_iterations);
  assert_true(std::abs(on0.mean - on.mean) < 0.02 * on.mean);
}

// A scan of the 2D term's weight, for tuning (FIT_SCAN=1 runs it instead of the
// tests: it prints figures and asserts nothing, so it is not a test).
void reprojection_scan() {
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
  // When written: 6 of 6 first fits converged, every refit 1 iteration with the
  // multipliers (6 in all), 170 without. Bounds: 2 per refit, a tenth of primal.
  assert_true(converged_first >= 5);  // of 6: the check above must see most poses
  assert_true(warm_max <= 2);
  assert_true(10 * warm_sum < primal_sum);
}

}  // namespace

int main() {
  if (std::getenv("FIT_SCAN")) {
    reprojection_scan();
    return 0;
  }
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_noise_free),
      cmocka_unit_test(test_noise_2px_and_boc),
      cmocka_unit_test(test_warm_start_at_optimum),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
