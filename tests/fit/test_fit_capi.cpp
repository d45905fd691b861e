// The fitter through the public C API: options and parameters, 3D and 2D fits
// against the default body's own joints, joint limits, EasyMocap Rh/Th, a GMM
// prior file (written with io::write_npz), failure paths, sequences and four
// threads sharing one model.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include <mvfit/mvfit.h>

#include "io/npz/npz.hpp"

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

void test_options_and_params(void**) {
  mvfit_fitter_options o;
  assert_int_equal(mvfit_fitter_options_init(&o, 99), MVFIT_EVERSION);
  assert_int_equal(mvfit_fitter_options_init(&o, MVFIT_FITTER_OPTIONS_VERSION), 0);
  assert_int_equal(o.use_boc, 1);
  mvfit_fitter* f = nullptr;
  o.version = 7;
  assert_int_equal(mvfit_fitter_new(&f, g_model, &o), MVFIT_EVERSION);
  assert_null(f);
  assert_int_equal(mvfit_fitter_new(&f, nullptr, nullptr), MVFIT_EINVAL);
  assert_int_equal(mvfit_fitter_new(&f, g_model, nullptr), 0);
  double lo = 0, hi = 0;
  expect_param(f, MVFIT_PARAM_STAGE1_BONE, 100.0);
  expect_param(f, MVFIT_PARAM_STAGE2_SHAPE, 300.0);
  assert_int_equal(mvfit_fitter_set_param(f, MVFIT_PARAM_STAGE2_POSE_PRIOR, 2.5), 0);
  expect_param(f, MVFIT_PARAM_STAGE2_POSE_PRIOR, 2.5);
  assert_int_equal(mvfit_fitter_param_bounds(&lo, &hi, MVFIT_PARAM_USE_BOC), 0);
  assert_true(lo == 0 && hi == 1);
  assert_int_equal(mvfit_fitter_set_param(f, MVFIT_PARAM_USE_BOC, 0.5), MVFIT_EINVAL);
  assert_int_equal(mvfit_fitter_set_param(f, MVFIT_PARAM_SHAPE_BOUND, -1), MVFIT_EINVAL);
  assert_int_equal(mvfit_fitter_set_param(f, MVFIT_PARAM_TOL, NAN), MVFIT_EINVAL);
  // The speed-related parameters: defaults, round trip, bounds.
  expect_param(f, MVFIT_PARAM_ACCEPTABLE_OBJ_CHANGE, 1e-4);
  expect_param(f, MVFIT_PARAM_ACCEPTABLE_TOL, 1.0);
  expect_param(f, MVFIT_PARAM_PRESOLVE_TOL, 1e-4);
  assert_int_equal(mvfit_fitter_set_param(f, MVFIT_PARAM_PRESOLVE_TOL, 0.0), MVFIT_EINVAL);
  assert_int_equal(mvfit_fitter_set_param(f, MVFIT_PARAM_PRESOLVE_TOL, 2.0), MVFIT_EINVAL);
  assert_int_equal(mvfit_fitter_set_param(f, MVFIT_PARAM_PRESOLVE_TOL, 1e-6), 0);
  expect_param(f, MVFIT_PARAM_PRESOLVE_TOL, 1e-6);
  expect_param(f, MVFIT_PARAM_WARM_MULTIPLIERS, 1.0);
  expect_param(f, MVFIT_PARAM_WARM_MU_INIT, 1e-6);
  expect_param(f, MVFIT_PARAM_EXP_DENSE_SOLVER, 1.0);
  expect_param(f, MVFIT_PARAM_PRESOLVE_ITER, 15.0);
  assert_int_equal(mvfit_fitter_set_param(f, MVFIT_PARAM_PRESOLVE_ITER, -1), MVFIT_EINVAL);
  assert_int_equal(mvfit_fitter_set_param(f, MVFIT_PARAM_ACCEPTABLE_OBJ_CHANGE, 1e-7), 0);
  expect_param(f, MVFIT_PARAM_ACCEPTABLE_OBJ_CHANGE, 1e-7);
  assert_int_equal(mvfit_fitter_set_param(f, MVFIT_PARAM_ACCEPTABLE_OBJ_CHANGE, 0.0), MVFIT_EINVAL);
  assert_int_equal(mvfit_fitter_set_param(f, MVFIT_PARAM_WARM_MULTIPLIERS, 0.5), MVFIT_EINVAL);
  assert_int_equal(mvfit_fitter_set_param(f, MVFIT_PARAM_WARM_MU_INIT, 2.0), MVFIT_EINVAL);
  assert_int_equal(mvfit_fitter_set_param(f, MVFIT_PARAM_EXP_DENSE_SOLVER, 2), MVFIT_EINVAL);
  assert_int_equal(mvfit_fitter_set_param(f, 555, 1), MVFIT_EINVAL);
  assert_non_null(std::strstr(mvfit_error_last()->message, "unknown fit parameter"));
  assert_int_equal(mvfit_fitter_param_bounds(&lo, &hi, 555), MVFIT_EINVAL);
  const mvfit_fit_result* last = nullptr;
  assert_int_equal(mvfit_fitter_last_result(&last, f), MVFIT_ENODATA);
  mvfit_fitter_free(f);
  mvfit_fitter_free(nullptr);
  mvfit_fit_result_free(nullptr);
}

void test_fit_3d_and_easymocap(void**) {
  double pose[72], betas[10], trans[3], joints[72];
  truth(pose, betas, trans, 2.5);  // facing away from +z: the torso init must handle it
  joints_of(betas, pose, trans, joints);
  mvfit_fitter* f = nullptr;
  assert_int_equal(mvfit_fitter_new(&f, g_model, nullptr), 0);
  mvfit_fit_result* r = nullptr;
  assert_int_equal(mvfit_fitter_fit_3d(&r, f, joints, nullptr, 24), 0);
  double fj[72];
  assert_int_equal(mvfit_fit_result_joints(r, fj, 72), 0);
  const double err = mean_dist(fj, joints, 24);
  std::printf("3D fit of the 24 joints: mean error %.2f mm\n", 1000 * err);
  assert_true(err < 1.6e-3);  // 1.26 mm when written (the priors' pull; 25 % margin)
  mvfit_fit_summary s;
  assert_int_equal(mvfit_fit_result_summary(&s, r), 0);
  assert_true(s.stage[0].ran == 1 && s.stage[1].ran == 1);
  assert_true(s.stage[1].status == MVFIT_SOLVER_SUCCEEDED || s.stage[1].status == MVFIT_SOLVER_ACCEPTABLE ||
              s.stage[1].status == MVFIT_SOLVER_MAX_ITER);
  assert_true(s.keypoints_used == 24);
  assert_true(std::abs(s.mpjpe - err) < 1e-9);  // the 24 joints are the keypoints here
  assert_true(s.stage[1].terms.keypoints > 0 && s.stage[0].terms.bone >= 0);
  assert_non_null(s.stage[1].status_name);

  // EasyMocap: R(Rh) * model(poses with [:3] = 0, no translation) + Th == the fit.
  double rh[3], th[3], poses[72], fb[10], fp[72], ft[3];
  size_t nb = 0;
  assert_int_equal(mvfit_fit_result_params(r, fb, 10, &nb, fp, ft), 0);
  assert_int_equal(static_cast<int>(nb), 10);
  assert_int_equal(mvfit_fit_result_params(r, fb, 3, &nb, fp, ft), MVFIT_EBUFSIZE);
  assert_int_equal(mvfit_fit_result_easymocap(r, rh, th, poses), 0);
  for (int c = 0; c < 3; ++c) assert_true(rh[c] == fp[c] && poses[c] == 0.0);
  size_t nv = 0;
  assert_int_equal(mvfit_fit_result_vertices(r, nullptr, 0, &nv), 0);
  std::vector<double> v_fit(3 * nv), v0(3 * nv);
  assert_int_equal(mvfit_fit_result_vertices(r, v_fit.data(), 10, &nv), MVFIT_EBUFSIZE);
  assert_int_equal(mvfit_fit_result_vertices(r, v_fit.data(), v_fit.size(), &nv), 0);
  assert_int_equal(mvfit_model_forward(g_model, fb, nb, poses, nullptr, v0.data(), v0.size(), nullptr, 0), 0);
  double rm[9];
  assert_int_equal(mvfit_rotation_to_matrix(rm, rh), 0);
  double worst = 0;
  for (size_t i = 0; i < nv; ++i)
    for (int c = 0; c < 3; ++c) {
      const double e = rm[3 * c] * v0[3 * i] + rm[3 * c + 1] * v0[3 * i + 1] + rm[3 * c + 2] * v0[3 * i + 2] + th[c];
      worst = std::max(worst, std::abs(e - v_fit[3 * i + c]));
    }
  assert_true(worst < 1e-9);
  double rh2[3], th2[3];
  assert_int_equal(mvfit_params_to_easymocap(rh2, th2, g_model, fb, nb, fp, ft), 0);
  for (int c = 0; c < 3; ++c) assert_true(th2[c] == th[c]);
  // Th = trans + J0 - R J0, J0 the rest root joint of the fitted shape.
  double j_rest[72];
  assert_int_equal(mvfit_model_forward(g_model, fb, nb, nullptr, nullptr, nullptr, 0, j_rest, 72), 0);
  for (int c = 0; c < 3; ++c) {
    const double rj = rm[3 * c] * j_rest[0] + rm[3 * c + 1] * j_rest[1] + rm[3 * c + 2] * j_rest[2];
    assert_true(std::abs(th[c] - (ft[c] + j_rest[c] - rj)) < 1e-12);
  }
  mvfit_fit_result_free(r);
  mvfit_fitter_free(f);
}

// The same fit against the truth it was made from, and against its own
// parameters as written (a golden record: the fit must not drift). The truth:
// the joints Ipopt can see are recovered to a few hundredths of a radian, the
// stature direction (beta 0) to 0.05, the unseen shape directions stay near the
// prior's 0. The golden tolerance, 1e-4, is a hundred times Ipopt's tol (1e-6)
// and far below what any change of the fitter, priors, limits or model moves
// (lambda_theta 5 -> 4.9 moves a joint by more than that). Recorded again when
// the pre-solve's point became the answer where it passes Ipopt's acceptable
// test (EXP_PRESOLVE_CERTIFY): the record moved by 1e-4 at most (the wrists).
// Recorded again when the learned prior was relearned on the MakeHuman body's
// segment-length shape space (tools/mocap/build.py rerun; prior means moved by up
// to 0.011 rad): the record moved by 0.013 at most (head x, whose prior mean moved
// by 0.010), the truth test above unchanged.
const double kGoldenBetas[10] = {
    0.775099074, -0.345975535, 0.233457594, -0.034855925, 0.131277912, -0.065287322, -0.087044592,
    -0.108309570, -0.043275577, 0.048833797};
const double kGoldenPose[72] = {
    -0.006602874, 2.493041859, 0.016389728, -0.387082386, 0.038356020, -0.002759790, 0.261516364,
    -0.043547625, -0.007703159, -0.057902075, 0.002523806, 0.002727515, 0.297568842, -0.014190932,
    0.006794430, 0.697813971, 0.004269507, -0.037046785, 0.142757044, 0.008194104, 0.000250204,
    0.005051078, 0.157011766, -0.342772650, 0.008175186, -0.121833653, 0.335753539, -0.070304468,
    -0.000046353, -0.001995068, 0.393470543, -0.002001860, -0.022221903, 0.288543078, 0.038583250,
    0.029748943, 0.003622462, 0.050846599, 0.017695697, 0.088636034, -0.018706158, -0.013887875,
    0.097818548, 0.010823705, 0.014515042, 0.644489378, 0.021008756, -0.028494019, -0.044642401,
    -0.072767992, -1.182443410, -0.021820206, 0.100799598, 1.181468915, -0.309227598, -0.499676802,
    -0.052186701, -0.299070848, 0.399604054, 0.023861573, -0.020013287, 0.012456400, 0.021191595,
    -0.017116420, -0.010627390, -0.019238291, -0.003569358, 0.057331922, -0.158752154, -0.003569358,
    -0.057331922, 0.158752154};
const double kGoldenTrans[3] = {0.200396082, -0.002876303, -0.302745971};

void test_fit_3d_params(void**) {
  double pose[72], betas[10], trans[3], joints[72];
  truth(pose, betas, trans, 2.5);
  joints_of(betas, pose, trans, joints);
  mvfit_fitter* f = nullptr;
  assert_int_equal(mvfit_fitter_new(&f, g_model, nullptr), 0);
  mvfit_fit_result* r = nullptr;
  assert_int_equal(mvfit_fitter_fit_3d(&r, f, joints, nullptr, 24), 0);
  double fb[10], fp[72], ft[3];
  assert_int_equal(mvfit_fit_result_params(r, fb, 10, nullptr, fp, ft), 0);
  // Against the truth: global yaw, hips, knees, shoulders, elbows (their main axes).
  const int seen[] = {1, 3 * 1, 3 * 2, 3 * 4, 3 * 5, 3 * 16 + 2, 3 * 17 + 2, 3 * 18 + 1, 3 * 19 + 1};
  double worst = 0;
  for (int i : seen) worst = std::max(worst, std::abs(fp[i] - pose[i]));
  std::printf("3D fit vs truth: worst main joint angle %.4f rad, beta 0 %.3f (truth %.3f), trans %.2f mm\n", worst,
              fb[0], betas[0], 1e3 * std::sqrt(std::pow(ft[0] - trans[0], 2) + std::pow(ft[1] - trans[1], 2) +
                                                std::pow(ft[2] - trans[2], 2)));
  assert_true(worst < 0.03);  // 0.019 rad when written
  assert_true(std::abs(fb[0] - betas[0]) < 0.06);
  for (int c = 0; c < 3; ++c) assert_true(std::abs(ft[c] - trans[c]) < 6e-3);
  // Against the golden record.
  double drift = 0;
  for (int i = 0; i < 10; ++i) drift = std::max(drift, std::abs(fb[i] - kGoldenBetas[i]));
  for (int i = 0; i < 72; ++i) drift = std::max(drift, std::abs(fp[i] - kGoldenPose[i]));
  for (int i = 0; i < 3; ++i) drift = std::max(drift, std::abs(ft[i] - kGoldenTrans[i]));
  std::printf("3D fit vs its golden record: largest difference %.2g\n", drift);
  assert_true(drift < 1e-4);
  mvfit_fit_result_free(r);
  mvfit_fitter_free(f);
}

void test_joint_limits_hold(void**) {
  // Data asking for a knee bent backwards and a twisted elbow: the fit stays in the limits.
  double pose[72], betas[10], trans[3], joints[72];
  truth(pose, betas, trans, 0.0);
  pose[3 * 4 + 0] = -0.7;
  pose[3 * 18 + 1] = 0.8;
  joints_of(betas, pose, trans, joints);
  mvfit_fitter* f = nullptr;
  assert_int_equal(mvfit_fitter_new(&f, g_model, nullptr), 0);
  mvfit_fit_result* r = nullptr;
  assert_int_equal(mvfit_fitter_fit_3d(&r, f, joints, nullptr, 24), 0);
  double fp[72];
  assert_int_equal(mvfit_fit_result_params(r, nullptr, 0, nullptr, fp, nullptr), 0);
  std::printf("left knee x %.4f (limit -0.2), left elbow y %.4f (limit 0.1)\n", fp[12], fp[55]);
  assert_true(fp[3 * 4 + 0] >= -0.2);  // docs/fitting.md, "Joint limits" (was -0.1 before the mocap table)
  assert_true(fp[3 * 18 + 1] <= 0.1);
  mvfit_fit_result_free(r);
  mvfit_fitter_free(f);
}

void test_fit_2d(void**) {
  double pose[72], betas[10], trans[3], joints[72];
  truth(pose, betas, trans, -1.0);
  joints_of(betas, pose, trans, joints);
  mvfit_rig* rig = make_rig(4);
  std::vector<double> obs = project(rig, 4, joints);
  mvfit_fitter* f = nullptr;
  assert_int_equal(mvfit_fitter_new(&f, g_model, nullptr), 0);
  assert_int_equal(mvfit_fitter_fit_2d(nullptr, f, rig, obs.data(), 4, 24), 0);
  const mvfit_fit_result* r = nullptr;
  assert_int_equal(mvfit_fitter_last_result(&r, f), 0);
  double fj[72], tgt[72], conf[24];
  assert_int_equal(mvfit_fit_result_joints(r, fj, 72), 0);
  std::printf("2D fit of the 24 joints: mean error %.2f mm\n", 1e3 * mean_dist(fj, joints, 24));
  assert_true(mean_dist(fj, joints, 24) < 1.7e-3);  // 1.35 mm when written (25 % margin)
  size_t k = 0;
  assert_int_equal(mvfit_fit_result_targets(r, tgt, conf, 24, &k), 0);
  assert_true(k == 24 && mean_dist(tgt, joints, 24) < 1e-6);  // exact triangulation
  // Wrong sizes.
  assert_int_equal(mvfit_fitter_fit_2d(nullptr, f, rig, obs.data(), 3, 24), MVFIT_EINVAL);
  assert_int_equal(mvfit_fitter_fit_2d(nullptr, f, rig, obs.data(), 4, 25), MVFIT_ESHAPE);
  mvfit_fitter_free(f);
  mvfit_rig_free(rig);
}

// A BODY_25 fitter: mvfit_fitter_set_layout changes what the fitter expects
// (mvfit_fitter_num_keypoints), forgets the sequence and the last result, and
// mvfit_fit_result_keypoints gives the layout's keypoints on the fitted body -
// exactly mvfit_layout_keypoints of the result's parameters, near the truth's.
void log_count(int level, const char* message, void* payload) {
  if (level == MVFIT_LOG_WARNING && std::strstr(message, "tail")) ++*static_cast<int*>(payload);
}

void test_layout_fit(void**) {
  double pose[72], betas[10], trans[3], joints[72];
  truth(pose, betas, trans, 0.9);
  joints_of(betas, pose, trans, joints);
  mvfit_fitter* f = nullptr;
  assert_int_equal(mvfit_fitter_new(&f, g_model, nullptr), 0);
  size_t k = 0;
  assert_int_equal(mvfit_fitter_num_keypoints(&k, f), 0);
  assert_int_equal(k, 24);  // the model's joints until a layout is set
  assert_int_equal(mvfit_fitter_fit_3d(nullptr, f, joints, nullptr, 24), 0);
  mvfit_layout* l = nullptr;
  assert_int_equal(mvfit_layout_builtin(&l, "BODY_25"), 0);
  assert_int_equal(mvfit_fitter_set_layout(f, l), 0);
  mvfit_layout_free(l);  // copied
  assert_int_equal(mvfit_layout_builtin(&l, "BODY_25"), 0);
  assert_int_equal(mvfit_fitter_num_keypoints(&k, f), 0);
  assert_int_equal(k, 25);
  const mvfit_fit_result* last = nullptr;
  assert_int_equal(mvfit_fitter_last_result(&last, f), MVFIT_ENODATA);
  assert_int_equal(mvfit_fitter_fit_3d(nullptr, f, joints, nullptr, 24), MVFIT_ESHAPE);
  double kp_true[75];
  assert_int_equal(mvfit_layout_keypoints(kp_true, 25, nullptr, l, g_model, betas, 10, pose, trans), 0);
  mvfit_rig* rig = make_rig(4);
  const std::vector<double> obs = project(rig, 4, kp_true, 25);
  mvfit_fit_result* r = nullptr;
  assert_int_equal(mvfit_fitter_fit_2d(&r, f, rig, obs.data(), 4, 25), 0);
  mvfit_fit_summary s;
  assert_int_equal(mvfit_fit_result_summary(&s, r), 0);
  assert_int_equal(s.warm, 0);  // set_layout reset the sequence
  assert_int_equal(s.keypoints_used, 25);
  double kp_fit[75], kp_eval[75], fb[10], fp[72], ft[3];
  size_t n = 0;
  assert_int_equal(mvfit_fit_result_keypoints(r, kp_fit, 75, &n), 0);
  assert_int_equal(n, 25);
  assert_int_equal(mvfit_fit_result_params(r, fb, 10, nullptr, fp, ft), 0);
  assert_int_equal(mvfit_layout_keypoints(kp_eval, 25, nullptr, l, g_model, fb, 10, fp, ft), 0);
  double same = 0;
  for (int i = 0; i < 75; ++i) same = std::max(same, std::abs(kp_fit[i] - kp_eval[i]));
  const double err = mean_dist(kp_fit, kp_true, 25);
  std::printf("BODY_25 fit: keypoints %.2f mm from the truth; result keypoints vs mvfit_layout_keypoints %.2g m\n",
              1e3 * err, same);
  assert_true(same < 1e-12);
  assert_true(err < 1.85e-3);  // 1.48 mm when written (the priors; 25 % margin)
  assert_true(std::abs(s.mpjpe - err) < 1e-9);
  mvfit_fit_result_free(r);
  // A keypoint on a landmark the model lacks: a warning, a NaN row, the rest fitted.
  const char* names[4] = {"root", "knee", "wrist", "tail"};
  const uint32_t counts[4] = {1, 1, 1, 1};
  mvfit_attach_term terms[4] = {{0, 0, nullptr, 1.0}, {4, 0, nullptr, 1.0}, {20, 0, nullptr, 1.0}, {-1, 0, "tail", 1.0}};
  mvfit_layout_desc d = MVFIT_LAYOUT_DESC_INIT;
  d.num_keypoints = 4;
  d.keypoint_names = names;
  d.term_counts = counts;
  d.terms = terms;
  mvfit_layout* custom = nullptr;
  assert_int_equal(mvfit_layout_new_custom(&custom, &d), 0);
  int warnings = 0;
  assert_int_equal(mvfit_log_set_callback(log_count, &warnings, MVFIT_LOG_WARNING), 0);
  assert_int_equal(mvfit_fitter_set_layout(f, custom), 0);
  assert_int_equal(warnings, 1);
  // Evaluating the layout (per frame, typically) gives the NaN row without
  // repeating the warning: the fitter gave it once.
  double kp4[12];
  for (int rep = 0; rep < 3; ++rep)
    assert_int_equal(mvfit_layout_keypoints(kp4, 4, nullptr, custom, g_model, nullptr, 0, nullptr, nullptr), 0);
  assert_true(std::isnan(kp4[9]) && std::isfinite(kp4[0]) && std::isfinite(kp4[6]));
  assert_int_equal(mvfit_log_set_callback(nullptr, nullptr, MVFIT_LOG_WARNING), 0);
  assert_int_equal(warnings, 1);
  assert_int_equal(mvfit_fitter_num_keypoints(&k, f), 0);
  assert_int_equal(k, 4);
  const double four[12] = {joints[0],  joints[1],  joints[2],  joints[12], joints[13], joints[14],
                           joints[60], joints[61], joints[62], 0.0,        1.0,        0.0};
  assert_int_equal(mvfit_fitter_fit_3d(&r, f, four, nullptr, 4), 0);
  assert_int_equal(mvfit_fit_result_summary(&s, r), 0);
  assert_int_equal(s.keypoints_used, 3);
  assert_int_equal(mvfit_fit_result_keypoints(r, kp_fit, 12, &n), 0);
  assert_int_equal(n, 4);
  for (int c = 0; c < 3; ++c) assert_true(std::isnan(kp_fit[9 + c]) && std::isfinite(kp_fit[c]));
  mvfit_fit_result_free(r);
  mvfit_layout_free(custom);
  mvfit_layout_free(l);
  mvfit_rig_free(rig);
  mvfit_fitter_free(f);
}

void test_failure_paths(void**) {
  double pose[72], betas[10], trans[3], joints[72];
  truth(pose, betas, trans, 0.3);
  joints_of(betas, pose, trans, joints);
  mvfit_fitter* f = nullptr;
  assert_int_equal(mvfit_fitter_new(&f, g_model, nullptr), 0);
  mvfit_fit_result* r = reinterpret_cast<mvfit_fit_result*>(0x1);
  // All keypoints missing.
  double zero[24] = {0};
  assert_int_equal(mvfit_fitter_fit_3d(&r, f, joints, zero, 24), MVFIT_ENODATA);
  assert_null(r);
  assert_non_null(std::strstr(mvfit_error_last()->message, "keypoints"));
  // NaN in a present keypoint.
  double bad[72];
  std::memcpy(bad, joints, sizeof bad);
  bad[7] = NAN;
  assert_int_equal(mvfit_fitter_fit_3d(&r, f, bad, nullptr, 24), MVFIT_ENONFINITE);
  // NaN confidence.
  double c[24];
  for (double& q : c) q = 1;
  c[3] = NAN;
  assert_int_equal(mvfit_fitter_fit_3d(&r, f, joints, c, 24), MVFIT_ENONFINITE);
  // One view: nothing can be triangulated.
  mvfit_rig* rig1 = make_rig(1);
  std::vector<double> obs1 = project(rig1, 1, joints);
  assert_int_equal(mvfit_fitter_fit_2d(&r, f, rig1, obs1.data(), 1, 24), MVFIT_ENODATA);
  assert_non_null(std::strstr(mvfit_error_last()->message, "triangulated"));
  // All 2D keypoints missing; NaN 2D coordinate.
  mvfit_rig* rig4 = make_rig(4);
  std::vector<double> obs4 = project(rig4, 4, joints), none(obs4.size(), 0.0);
  assert_int_equal(mvfit_fitter_fit_2d(&r, f, rig4, none.data(), 4, 24), MVFIT_ENODATA);
  // A NaN x, an Inf y (confidence 1) and a NaN confidence are absent, as in
  // triangulate.h: keypoint 5 is then seen by 1 view and missing from the fit,
  // keypoint 6 keeps its 3 other views.
  obs4[3 * 5] = NAN;
  obs4[3 * (24 + 5) + 1] = INFINITY;
  obs4[3 * (48 + 5) + 2] = NAN;
  obs4[3 * 6 + 2] = NAN;
  assert_int_equal(mvfit_fitter_fit_2d(&r, f, rig4, obs4.data(), 4, 24), 0);
  {
    double tp[72], tc[24];
    assert_int_equal(mvfit_fit_result_targets(r, tp, tc, 24, nullptr), 0);
    assert_true(tc[5] == 0.0 && std::isnan(tp[15]));
    assert_true(tc[6] > 0.0 && std::abs(tp[18] - joints[18]) < 1e-6);
    assert_true(tc[7] > 0.0);
  }
  mvfit_fit_result_free(r);
  r = nullptr;
  assert_int_equal(mvfit_fitter_reset(f), 0);  // the next fit is cold again (stage 1 runs)
  // Ipopt reaching its iteration limit: reported in the status, result usable
  // (without the pre-solve, which would leave Ipopt nothing to iterate on).
  assert_int_equal(mvfit_fitter_set_param(f, MVFIT_PARAM_PRESOLVE_ITER, 0), 0);
  assert_int_equal(mvfit_fitter_set_param(f, MVFIT_PARAM_MAX_ITER_STAGE1, 1), 0);
  assert_int_equal(mvfit_fitter_set_param(f, MVFIT_PARAM_MAX_ITER_STAGE2, 2), 0);
  assert_int_equal(mvfit_fitter_fit_3d(&r, f, joints, nullptr, 24), 0);
  mvfit_fit_summary s;
  assert_int_equal(mvfit_fit_result_summary(&s, r), 0);
  assert_int_equal(s.stage[0].status, MVFIT_SOLVER_MAX_ITER);
  assert_int_equal(s.stage[1].status, MVFIT_SOLVER_MAX_ITER);
  assert_string_equal(s.stage[1].status_name, "Maximum_Iterations_Exceeded");
  assert_true(s.stage[1].iterations == 2);
  assert_int_equal(s.stage[1].presolve_iterations, 0);
  mvfit_fit_result_free(r);
  mvfit_fitter_free(f);
  mvfit_rig_free(rig1);
  mvfit_rig_free(rig4);
}

// A 3-component mixture around hand-made means; switching between components.
void test_gmm_prior_file(void**) {
  const std::string dir = MVFIT_BINARY_DIR;
  const std::string path = dir + "/test_fit_gmm.npz";
  std::map<std::string, mvfit::io::NpyArray> a;
  const int k = 3;
  a["means"].shape = {k, 69};
  a["covars"].shape = {k, 69, 69};
  a["weights"].shape = {k};
  a["means"].data.assign(k * 69, 0.0);
  a["covars"].data.assign(k * 69 * 69, 0.0);
  a["weights"].data = {0.5, 0.3, 0.2};
  for (int c = 0; c < k; ++c) {
    a["means"].data[c * 69 + 3 * 15 + 2] = c == 0 ? -1.0 : (c == 1 ? 1.0 : 0.0);  // shoulders
    a["means"].data[c * 69 + 3 * 16 + 2] = c == 0 ? 1.0 : (c == 1 ? -1.0 : 0.0);
    for (int i = 0; i < 69; ++i) a["covars"].data[(c * 69 + i) * 69 + i] = 0.1 + 0.01 * c;
  }
  mvfit::io::write_npz(path, a);
  mvfit_fitter* f = nullptr;
  assert_int_equal(mvfit_fitter_new(&f, g_model, nullptr), 0);
  assert_int_equal(mvfit_fitter_load_pose_prior(f, path.c_str()), 0);
  double pose[72], betas[10], trans[3], joints[72];
  truth(pose, betas, trans, 0.7);
  joints_of(betas, pose, trans, joints);
  mvfit_fit_result* r = nullptr;
  assert_int_equal(mvfit_fitter_fit_3d(&r, f, joints, nullptr, 24), 0);
  mvfit_fit_summary s;
  assert_int_equal(mvfit_fit_result_summary(&s, r), 0);
  double fj[72];
  assert_int_equal(mvfit_fit_result_joints(r, fj, 72), 0);
  std::printf("GMM prior fit: error %.2f mm, prior term %.2f\n", 1000 * mean_dist(fj, joints, 24),
              s.stage[1].terms.pose_prior);
  assert_true(mean_dist(fj, joints, 24) < 1.25e-3);  // 1.00 mm when written (25 % margin)
  // The GMM's NLL includes its log-normalizer: for 69 dims with variances ~0.1 it
  // is negative, unlike the hand-tuned prior's (>= 0).
  assert_true(s.stage[1].terms.pose_prior < 0.0);
  mvfit_fit_result_free(r);
  // Broken files keep the previous prior and say why.
  assert_int_equal(mvfit_fitter_load_pose_prior(f, "/nonexistent/gmm.npz"), MVFIT_EIO);
  std::map<std::string, mvfit::io::NpyArray> b = a;
  b.erase("weights");
  mvfit::io::write_npz(path, b);
  assert_int_equal(mvfit_fitter_load_pose_prior(f, path.c_str()), MVFIT_EMISSING);
  b = a;
  b["means"].shape = {k, 68};
  b["means"].data.resize(k * 68);
  mvfit::io::write_npz(path, b);
  assert_int_equal(mvfit_fitter_load_pose_prior(f, path.c_str()), MVFIT_ESHAPE);
  b = a;
  b["covars"].data[0] = -5;  // not positive definite
  mvfit::io::write_npz(path, b);
  assert_int_equal(mvfit_fitter_load_pose_prior(f, path.c_str()), MVFIT_EINVAL);
  assert_int_equal(mvfit_fitter_load_pose_prior(f, nullptr), 0);  // back to the default
  std::remove(path.c_str());
  mvfit_fitter_free(f);
}

// A sequence at the defaults (pre-solve on; the warm start itself is measured
// in test_fit_options, without it): frames after the first are warm, the shape
// is the mean of the first three frames' shapes and then held, reset starts over.
void test_sequence(void**) {
  mvfit_fitter* f = nullptr;
  assert_int_equal(mvfit_fitter_new(&f, g_model, nullptr), 0);
  assert_int_equal(mvfit_fitter_set_param(f, MVFIT_PARAM_SHAPE_FRAMES, 3), 0);
  assert_int_equal(mvfit_fitter_set_param(f, MVFIT_PARAM_TEMPORAL_POSE, 1.0), 0);
  double pose[72], betas[10], trans[3], joints[72];
  truth(pose, betas, trans, 0.4);
  int cold_work = 0, warm_work = 0;
  double mean3[10] = {0}, held[10] = {0}, worst = 0;
  for (int t = 0; t < 6; ++t) {
    pose[3 * 4] = 0.3 + 0.05 * t;  // the knee moves a little each frame
    trans[0] = 0.2 + 0.01 * t;
    joints_of(betas, pose, trans, joints);
    mvfit_fit_result* r = nullptr;
    assert_int_equal(mvfit_fitter_fit_3d(&r, f, joints, nullptr, 24), 0);
    mvfit_fit_summary s;
    assert_int_equal(mvfit_fit_result_summary(&s, r), 0);
    assert_int_equal(s.warm, t > 0 ? 1 : 0);
    assert_int_equal(s.shape_held, t > 2 ? 1 : 0);
    // Pre-solve and Ipopt iterations together: the work of the frame.
    int work = 0;
    for (int k = 0; k < 2; ++k)
      if (s.stage[k].ran) {
        assert_true(s.stage[k].presolve_iterations <= 15);  // PRESOLVE_ITER's default
        if (t == 0) assert_true(s.stage[k].presolve_iterations >= 1);  // descent to make from cold
        work += s.stage[k].presolve_iterations + s.stage[k].iterations;
      }
    if (t == 0) cold_work = work;
    else warm_work = std::max(warm_work, work);
    double b[10];
    assert_int_equal(mvfit_fit_result_params(r, b, 10, nullptr, nullptr, nullptr), 0);
    if (t < 3)
      for (int i = 0; i < 10; ++i) mean3[i] += b[i] / 3;
    if (t == 3) std::memcpy(held, b, sizeof b);
    if (t >= 3)
      for (int i = 0; i < 10; ++i) assert_true(b[i] == held[i]);
    double fj[72];
    assert_int_equal(mvfit_fit_result_joints(r, fj, 72), 0);
    worst = std::max(worst, mean_dist(fj, joints, 24));
    mvfit_fit_result_free(r);
  }
  std::printf("sequence: cold frame %d iterations (pre-solve + Ipopt), warm at most %d; worst joint error %.2f mm\n",
              cold_work, warm_work, 1e3 * worst);
  for (int i = 0; i < 10; ++i) assert_true(std::abs(held[i] - mean3[i]) < 1e-12);
  assert_true(warm_work < cold_work);
  assert_true(worst < 1.6e-3);  // 1.27 mm when written (the held shape is not the truth's)
  assert_int_equal(mvfit_fitter_reset(f), 0);
  mvfit_fit_result* r = nullptr;
  assert_int_equal(mvfit_fitter_fit_3d(&r, f, joints, nullptr, 24), 0);
  mvfit_fit_summary s;
  assert_int_equal(mvfit_fit_result_summary(&s, r), 0);
  assert_int_equal(s.warm, 0);
  assert_int_equal(s.shape_held, 0);
  mvfit_fit_result_free(r);
  mvfit_fitter_free(f);
}

// Four threads, each with its own fitter on the shared model, fit the same
// frames: every thread gets exactly the single-threaded result.
void test_threads(void**) {
  const int frames = 4;
  std::vector<std::vector<double>> inputs(frames, std::vector<double>(72));
  for (int t = 0; t < frames; ++t) {
    double pose[72], betas[10], trans[3];
    truth(pose, betas, trans, 0.8 * t);
    joints_of(betas, pose, trans, inputs[t].data());
  }
  auto run = [&](std::vector<double>* out, int* rc) {
    mvfit_fitter* f = nullptr;
    *rc = mvfit_fitter_new(&f, g_model, nullptr);
    if (*rc) return;
    for (int t = 0; t < frames && *rc == 0; ++t) {
      mvfit_fitter_reset(f);
      mvfit_fit_result* r = nullptr;
      *rc = mvfit_fitter_fit_3d(&r, f, inputs[t].data(), nullptr, 24);
      if (*rc) break;
      double p[72];
      mvfit_fit_result_params(r, nullptr, 0, nullptr, p, nullptr);
      out->insert(out->end(), p, p + 72);
      mvfit_fit_result_free(r);
    }
    mvfit_fitter_free(f);
  };
  std::vector<double> ref;
  int rc0 = 0;
  run(&ref, &rc0);
  assert_int_equal(rc0, 0);
  std::vector<std::vector<double>> outs(4);
  int rcs[4] = {0, 0, 0, 0};
  std::vector<std::thread> th;
  for (int i = 0; i < 4; ++i) th.emplace_back(run, &outs[i], &rcs[i]);
  for (auto& t : th) t.join();
  for (int i = 0; i < 4; ++i) {
    assert_int_equal(rcs[i], 0);
    assert_true(outs[i].size() == ref.size());
    for (size_t j = 0; j < ref.size(); ++j) assert_true(std::abs(outs[i][j] - ref[j]) < 1e-9);
  }
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_options_and_params),
      cmocka_unit_test(test_fit_3d_and_easymocap),
      cmocka_unit_test(test_fit_3d_params),
      cmocka_unit_test(test_joint_limits_hold),
      cmocka_unit_test(test_fit_2d),
      cmocka_unit_test(test_layout_fit),
      cmocka_unit_test(test_failure_paths),
      cmocka_unit_test(test_gmm_prior_file),
      cmocka_unit_test(test_sequence),
      cmocka_unit_test(test_threads),
  };
  return cmocka_run_group_tests(tests, group_setup, group_teardown);
}
