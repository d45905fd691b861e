// What each fitter option does, through the C API. The LM pre-solve
// (PRESOLVE_ITER) is switched off wherever it would hide the option: after it
// Ipopt starts at the optimum and takes about one iteration, so the linear
// solver, the warm start, stage 1 or solver reuse would make no difference.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <vector>

#include <mvfit/mvfit.h>

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
extern "C" {
#include <cmocka.h>
}

#include "fit/capi_fixture.hpp"

namespace {

using namespace fit_capi;

mvfit_fitter* new_fitter(bool presolve) {
  mvfit_fitter* f = nullptr;
  assert_int_equal(mvfit_fitter_new(&f, g_model, nullptr), 0);
  if (!presolve) assert_int_equal(mvfit_fitter_set_param(f, MVFIT_PARAM_PRESOLVE_ITER, 0), 0);
  return f;
}

mvfit_fit_summary summary_of(const mvfit_fit_result* r) {
  mvfit_fit_summary s;
  assert_int_equal(mvfit_fit_result_summary(&s, r), 0);
  return s;
}

double max_abs_diff(const double* a, const double* b, int n) {
  double m = 0;
  for (int i = 0; i < n; ++i) m = std::max(m, std::abs(a[i] - b[i]));
  return m;
}

// The dense solver (default) and MUMPS solve the same Ipopt problems. Without
// the pre-solve Ipopt iterates from the torso initialisation, so both linear
// solvers factorize many KKT systems on the way.
void test_dense_vs_mumps(void**) {
  double pose[72], betas[10], trans[3], joints[72], fitted[2][72], params[2][72];
  truth(pose, betas, trans, 0.5);
  joints_of(betas, pose, trans, joints);
  int iters[2][2];
  for (int dense = 0; dense < 2; ++dense) {
    mvfit_fitter* f = new_fitter(false);
    assert_int_equal(mvfit_fitter_set_param(f, MVFIT_PARAM_EXP_DENSE_SOLVER, dense), 0);
    mvfit_fit_result* r = nullptr;
    assert_int_equal(mvfit_fitter_fit_3d(&r, f, joints, nullptr, 24), 0);
    assert_int_equal(mvfit_fit_result_joints(r, fitted[dense], 72), 0);
    assert_int_equal(mvfit_fit_result_params(r, nullptr, 0, nullptr, params[dense], nullptr), 0);
    const mvfit_fit_summary s = summary_of(r);
    iters[dense][0] = s.stage[0].iterations;
    iters[dense][1] = s.stage[1].iterations;
    assert_int_equal(s.stage[1].presolve_iterations, 0);
    mvfit_fit_result_free(r);
    mvfit_fitter_free(f);
  }
  const double d = mean_dist(fitted[0], fitted[1], 24), dp = max_abs_diff(params[0], params[1], 72);
  std::printf("dense vs MUMPS, no pre-solve: iterations %d+%d (MUMPS) and %d+%d (dense); joints differ by %.3g m "
              "(mean), pose by %.3g rad (max)\n",
              iters[0][0], iters[0][1], iters[1][0], iters[1][1], d, dp);
  // Real Ipopt runs (4 + 5 iterations each when written; with the pre-solve on,
  // 1 + 1). Which linear solver runs is checked in test_dense_solver (its
  // factorization counter); here the two must agree: 1e-16 m when written, so
  // 1e-9 m still tells a wrong solve (>= 1e-6 m after Ipopt's tol) apart.
  for (int k = 0; k < 2; ++k) assert_true(iters[k][0] >= 3 && iters[k][1] >= 3);
  assert_true(d < 1e-9);
  assert_true(dp < 1e-8);
}

// A slow motion fitted as a sequence: warm frames start from the previous fit
// and its bound multipliers, cold ones (WARM_START 0) from the torso each time.
struct SequenceRun {
  std::vector<int> iterations;  // stage 1 + stage 2 per frame
  std::vector<int> warm, stage1_ran;
  int certified = 0, ipopt_ran = 0;  // stages answered by the pre-solve's point / by Ipopt
  std::vector<std::vector<double>> pose, joints;
  double worst_error = 0;  // mean joint error, worst frame (m)
};

SequenceRun run_sequence(mvfit_fitter* f, int frames) {
  SequenceRun out;
  double pose[72], betas[10], trans[3], joints[72];
  truth(pose, betas, trans, 0.4);
  for (int t = 0; t < frames; ++t) {
    pose[3 * 4] = 0.3 + 0.03 * t;  // the knee bends a little each frame
    pose[3 * 17 + 2] = 1.2 - 0.02 * t;
    trans[0] = 0.2 + 0.01 * t;
    joints_of(betas, pose, trans, joints);
    mvfit_fit_result* r = nullptr;
    assert_int_equal(mvfit_fitter_fit_3d(&r, f, joints, nullptr, 24), 0);
    const mvfit_fit_summary s = summary_of(r);
    out.iterations.push_back(s.stage[0].iterations + s.stage[1].iterations);
    out.warm.push_back(s.warm);
    out.stage1_ran.push_back(s.stage[0].ran);
    for (const mvfit_fit_stage_info& st : s.stage) {
      if (!st.ran) continue;
      const bool certified = st.seconds == 0.0;  // Ipopt did not run
      if (certified) {  // what the summary says of such a stage
        assert_int_equal(st.iterations, 0);
        assert_int_equal(st.status, MVFIT_SOLVER_ACCEPTABLE);
        assert_true(st.presolve_iterations > 0);
      }
      out.certified += certified;
      out.ipopt_ran += !certified;
    }
    std::vector<double> p(72), fj(72);
    assert_int_equal(mvfit_fit_result_params(r, nullptr, 0, nullptr, p.data(), nullptr), 0);
    assert_int_equal(mvfit_fit_result_joints(r, fj.data(), 72), 0);
    out.pose.push_back(p);
    out.joints.push_back(fj);
    out.worst_error = std::max(out.worst_error, mean_dist(fj.data(), joints, 24));
    mvfit_fit_result_free(r);
  }
  return out;
}

void test_warm_start(void**) {
  const int frames = 5;
  mvfit_fitter* warm = new_fitter(false);
  mvfit_fitter* cold = new_fitter(false);
  assert_int_equal(mvfit_fitter_set_param(cold, MVFIT_PARAM_WARM_START, 0), 0);
  const SequenceRun w = run_sequence(warm, frames), c = run_sequence(cold, frames);
  int warm_max = 0, cold_min = 1 << 30;
  for (int t = 1; t < frames; ++t) {
    assert_int_equal(w.warm[t], 1);
    assert_int_equal(c.warm[t], 0);
    assert_int_equal(w.stage1_ran[t], 0);  // stage 1 is for cold frames
    assert_int_equal(c.stage1_ran[t], 1);
    warm_max = std::max(warm_max, w.iterations[t]);
    cold_min = std::min(cold_min, c.iterations[t]);
  }
  std::printf("no pre-solve: first frame %d iterations; later frames warm at most %d, cold at least %d; worst "
              "joint error warm %.2f mm, cold %.2f mm\n",
              w.iterations[0], warm_max, cold_min, 1e3 * w.worst_error, 1e3 * c.worst_error);
  // When written: 9 iterations cold, 3 warm, both 1.27 mm (the model's own
  // joints; the priors keep it off zero). A warm start that is not used costs the
  // cold 9; one from a wrong state would not reach the same error.
  assert_int_equal(w.iterations[0], c.iterations[0]);  // the same cold first frame
  assert_true(cold_min >= 7);
  assert_true(2 * warm_max < cold_min);
  assert_true(w.worst_error < 1.6e-3 && c.worst_error < 1.6e-3);
  mvfit_fitter_free(warm);
  mvfit_fitter_free(cold);
}

// BOC_WHEN_WARM runs stage 1 on warm frames too.
void test_boc_when_warm(void**) {
  mvfit_fitter* f = new_fitter(false);
  assert_int_equal(mvfit_fitter_set_param(f, MVFIT_PARAM_BOC_WHEN_WARM, 1), 0);
  const SequenceRun r = run_sequence(f, 3);
  for (int t = 0; t < 3; ++t) assert_int_equal(r.stage1_ran[t], 1);
  assert_int_equal(r.warm[2], 1);
  mvfit_fitter_free(f);
}

// Solver reuse (ReOptimizeTNLP on the kept application) gives the fits of
// fresh applications.
void test_reuse_solver(void**) {
  mvfit_fitter* a = new_fitter(false);
  mvfit_fitter* b = new_fitter(false);
  assert_int_equal(mvfit_fitter_set_param(b, MVFIT_PARAM_EXP_REUSE_SOLVER, 1), 0);
  const SequenceRun ra = run_sequence(a, 4), rb = run_sequence(b, 4);
  double worst = 0;
  for (int t = 0; t < 4; ++t) worst = std::max(worst, max_abs_diff(ra.pose[t].data(), rb.pose[t].data(), 72));
  std::printf("solver reuse: pose differs by %.3g rad at most; iterations %d %d %d %d vs %d %d %d %d\n", worst,
              ra.iterations[0], ra.iterations[1], ra.iterations[2], ra.iterations[3], rb.iterations[0],
              rb.iterations[1], rb.iterations[2], rb.iterations[3]);
  assert_true(worst < 1e-9);  // 0 when written: the same Ipopt iterations
  mvfit_fitter_free(a);
  mvfit_fitter_free(b);
}

// EXP_PRESOLVE_CERTIFY: with the pre-solve on, a stage whose pre-solve point
// already passes Ipopt's acceptable test is answered without Ipopt; with it off
// Ipopt polishes every stage. Ipopt's polish moves such a fit by little.
void test_presolve_certify(void**) {
  mvfit_fitter* on = new_fitter(true);
  mvfit_fitter* off = new_fitter(true);
  assert_int_equal(mvfit_fitter_set_param(off, MVFIT_PARAM_EXP_PRESOLVE_CERTIFY, 0), 0);
  double v = -1;
  assert_int_equal(mvfit_fitter_get_param(&v, on, MVFIT_PARAM_EXP_PRESOLVE_CERTIFY), 0);
  assert_true(v == 1.0);  // the default
  const int frames = 5;
  const SequenceRun a = run_sequence(on, frames), b = run_sequence(off, frames);
  double moved = 0;
  for (int t = 0; t < frames; ++t) moved = std::max(moved, mean_dist(a.joints[t].data(), b.joints[t].data(), 24));
  std::printf("pre-solve certified: %d of %d stages without Ipopt (%d with certification off); joints moved by "
              "Ipopt's polish %.3g mm (mean, worst frame); worst joint error %.2f vs %.2f mm\n",
              a.certified, a.certified + a.ipopt_ran, b.certified, 1e3 * moved, 1e3 * a.worst_error,
              1e3 * b.worst_error);
  assert_int_equal(b.certified, 0);
  // When written: all 6 stages (stage 1 of the first frame, stage 2 of each)
  // certified, and Ipopt's polish moved the joints by 5e-5 mm; 5e-4 mm tells a
  // certification that skips a real solve apart (a joint off by micrometres).
  assert_true(a.certified >= frames && a.ipopt_ran <= 1);
  assert_true(moved < 5e-7);
  assert_true(a.worst_error < 1.6e-3 && b.worst_error < 1.6e-3);  // as test_warm_start
  mvfit_fitter_free(on);
  mvfit_fitter_free(off);
}

// BOC (stage 1) on and off, from a cold start facing away from the cameras'
// +z: stage 1 runs only when on.
void test_boc(void**) {
  double pose[72], betas[10], trans[3], joints[72];
  truth(pose, betas, trans, 2.5);
  joints_of(betas, pose, trans, joints);
  double err[2];
  int it1[2], it2[2];
  for (int boc = 0; boc < 2; ++boc) {
    mvfit_fitter* f = new_fitter(false);
    assert_int_equal(mvfit_fitter_set_param(f, MVFIT_PARAM_USE_BOC, boc), 0);
    mvfit_fit_result* r = nullptr;
    assert_int_equal(mvfit_fitter_fit_3d(&r, f, joints, nullptr, 24), 0);
    const mvfit_fit_summary s = summary_of(r);
    assert_int_equal(s.stage[0].ran, boc);
    it1[boc] = s.stage[0].iterations;
    it2[boc] = s.stage[1].iterations;
    double fj[72];
    assert_int_equal(mvfit_fit_result_joints(r, fj, 72), 0);
    err[boc] = mean_dist(fj, joints, 24);
    mvfit_fit_result_free(r);
    mvfit_fitter_free(f);
  }
  std::printf("BOC off: %d+%d iterations, %.2f mm; on: %d+%d iterations, %.2f mm\n", it1[0], it2[0], 1e3 * err[0],
              it1[1], it2[1], 1e3 * err[1]);
  // When written: off 0 + 8 iterations, on 4 + 5, both 1.26 mm. Stage 1 brings
  // the pose close enough that stage 2 needs fewer iterations; a stage 1 whose
  // result were dropped would leave stage 2 at the 8 of BOC off.
  assert_int_equal(it1[0], 0);
  assert_true(it1[1] >= 3);
  assert_true(it2[1] < it2[0]);
  assert_true(err[1] < 1.6e-3 && err[0] < 1.6e-3);
}

// Confidence weighting: keypoint 20 (left wrist) is 15 cm off with confidence
// 0.02, every other at 1. Weighted, the fit follows the others; unweighted,
// the bad keypoint pulls it.
void test_use_confidence(void**) {
  double pose[72], betas[10], trans[3], joints[72], bad[72], conf[24];
  truth(pose, betas, trans, -0.6);
  joints_of(betas, pose, trans, joints);
  std::memcpy(bad, joints, sizeof bad);
  bad[3 * 20 + 1] += 0.15;
  for (double& c : conf) c = 1.0;
  conf[20] = 0.02;
  double wrist[2], others[2];
  for (int use = 0; use < 2; ++use) {
    mvfit_fitter* f = new_fitter(true);
    assert_int_equal(mvfit_fitter_set_param(f, MVFIT_PARAM_USE_CONFIDENCE, use), 0);
    mvfit_fit_result* r = nullptr;
    assert_int_equal(mvfit_fitter_fit_3d(&r, f, bad, conf, 24), 0);
    double fj[72];
    assert_int_equal(mvfit_fit_result_joints(r, fj, 72), 0);
    wrist[use] = mean_dist(fj + 60, joints + 60, 1);
    others[use] = 0;
    for (int j = 0; j < 24; ++j)
      if (j != 20) others[use] += mean_dist(fj + 3 * j, joints + 3 * j, 1) / 23;
    mvfit_fit_result_free(r);
    mvfit_fitter_free(f);
  }
  std::printf("15 cm wrong wrist at confidence 0.02: weighted wrist %.1f mm, others %.2f mm; unweighted wrist "
              "%.1f mm, others %.2f mm\n",
              1e3 * wrist[1], 1e3 * others[1], 1e3 * wrist[0], 1e3 * others[0]);
  // When written: weighted 23.7 / 1.47 mm, unweighted 79.9 / 6.22 mm (1.26 mm
  // without the bad keypoint). Margins: 25 % on the weighted figures, half the
  // unweighted ones' distance from them.
  assert_true(others[1] < 1.85e-3 && wrist[1] < 30e-3);
  assert_true(others[0] > 3.5e-3 && wrist[0] > 50e-3);
}

// Robust triangulation inside the fitter: an 80 px outlier in one of four
// views (confidence 0.9) for the left wrist.
void test_robust_triangulation(void**) {
  double pose[72], betas[10], trans[3], joints[72];
  truth(pose, betas, trans, 1.1);
  joints_of(betas, pose, trans, joints);
  mvfit_rig* rig = make_rig(4);
  std::vector<double> obs = project(rig, 4, joints);
  obs[(0 * 24 + 20) * 3 + 0] += 80.0;
  double target_err[2], fit_err[2];
  for (int robust = 0; robust < 2; ++robust) {
    mvfit_fitter* f = new_fitter(true);
    assert_int_equal(mvfit_fitter_set_param(f, MVFIT_PARAM_ROBUST_TRIANGULATION, robust), 0);
    mvfit_fit_result* r = nullptr;
    assert_int_equal(mvfit_fitter_fit_2d(&r, f, rig, obs.data(), 4, 24), 0);
    double tp[72], tc[24], fj[72];
    assert_int_equal(mvfit_fit_result_targets(r, tp, tc, 24, nullptr), 0);
    assert_int_equal(mvfit_fit_result_joints(r, fj, 72), 0);
    target_err[robust] = mean_dist(tp + 60, joints + 60, 1);
    fit_err[robust] = mean_dist(fj + 60, joints + 60, 1);
    mvfit_fit_result_free(r);
    mvfit_fitter_free(f);
  }
  std::printf("80 px outlier: wrist target off by %.3f mm robust, %.1f mm plain; fitted wrist %.2f / %.1f mm\n",
              1e3 * target_err[1], 1e3 * target_err[0], 1e3 * fit_err[1], 1e3 * fit_err[0]);
  // When written: robust 0.000 / 0.32 mm (the three good views triangulate
  // exactly), plain 117.7 / 88.7 mm.
  assert_true(target_err[1] < 1e-6 && fit_err[1] < 0.5e-3);
  assert_true(target_err[0] > 60e-3 && fit_err[0] > 40e-3);
  mvfit_rig_free(rig);
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_dense_vs_mumps), cmocka_unit_test(test_warm_start),
      cmocka_unit_test(test_boc_when_warm),  cmocka_unit_test(test_reuse_solver),
      cmocka_unit_test(test_boc),            cmocka_unit_test(test_use_confidence),
      cmocka_unit_test(test_robust_triangulation), cmocka_unit_test(test_presolve_certify),
  };
  return cmocka_run_group_tests(tests, group_setup, group_teardown);
}
