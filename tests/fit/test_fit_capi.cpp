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

namespace {

mvfit_model* g_model = nullptr;

int group_setup(void**) { return mvfit_model_new_default(&g_model); }
int group_teardown(void**) {
  mvfit_model_free(g_model);
  return 0;
}

// A hand-made pose (walking, arms down, yawed) and shape.
void truth(double pose[72], double betas[10], double trans[3], double yaw) {
  std::memset(pose, 0, 72 * sizeof(double));
  pose[1] = yaw;
  pose[3 * 1 + 0] = -0.4;   // left hip flexion
  pose[3 * 2 + 0] = 0.25;   // right hip extension
  pose[3 * 4 + 0] = 0.3;    // knees
  pose[3 * 5 + 0] = 0.7;
  pose[3 * 16 + 2] = -1.2;  // arms down
  pose[3 * 17 + 2] = 1.2;
  pose[3 * 18 + 1] = -0.5;  // elbows
  pose[3 * 19 + 1] = 0.4;
  const double b[10] = {0.8, -0.5, 0.3, 0.0, 0.4, -0.2, 0.1, 0.0, -0.3, 0.2};
  std::memcpy(betas, b, sizeof b);
  trans[0] = 0.2;
  trans[1] = 0.0;
  trans[2] = -0.3;
}

void joints_of(const double* betas, const double* pose, const double* trans, double out[72]) {
  assert_int_equal(mvfit_model_forward(g_model, betas, 10, pose, trans, nullptr, 0, out, 72), 0);
}

double mean_dist(const double* a, const double* b, int n) {
  double s = 0;
  for (int i = 0; i < n; ++i)
    s += std::sqrt(std::pow(a[3 * i] - b[3 * i], 2) + std::pow(a[3 * i + 1] - b[3 * i + 1], 2) +
                   std::pow(a[3 * i + 2] - b[3 * i + 2], 2));
  return s / n;
}

mvfit_rig* make_rig(int views) {
  std::vector<mvfit_camera_desc> cams(static_cast<size_t>(views));
  for (int v = 0; v < views; ++v) {
    mvfit_camera_desc& c = cams[v];
    mvfit_camera_desc_init(&c);
    std::snprintf(c.name, sizeof c.name, "cam%d", v);
    c.width = 1920;
    c.height = 1080;
    c.fx = c.fy = 1400;
    c.cx = 960;
    c.cy = 540;
    const double a = 2 * M_PI * v / views + 0.3;
    const double C[3] = {4 * std::sin(a), 1.4, 4 * std::cos(a)};
    double z[3] = {-C[0], 0.9 - C[1], -C[2]};
    const double zn = std::sqrt(z[0] * z[0] + z[1] * z[1] + z[2] * z[2]);
    for (double& q : z) q /= zn;
    // x = (0,-1,0) x z, y = z x x
    double x[3] = {-z[2], 0, z[0]};
    const double xn = std::sqrt(x[0] * x[0] + x[2] * x[2]);
    x[0] /= xn;
    x[2] /= xn;
    const double y[3] = {z[1] * x[2] - z[2] * x[1], z[2] * x[0] - z[0] * x[2], z[0] * x[1] - z[1] * x[0]};
    for (int k = 0; k < 3; ++k) {
      c.rotation[k] = x[k];
      c.rotation[3 + k] = y[k];
      c.rotation[6 + k] = z[k];
    }
    for (int r = 0; r < 3; ++r)
      c.translation[r] = -(c.rotation[3 * r] * C[0] + c.rotation[3 * r + 1] * C[1] + c.rotation[3 * r + 2] * C[2]);
  }
  mvfit_rig* rig = nullptr;
  assert_int_equal(mvfit_rig_new(&rig, cams.data(), cams.size()), 0);
  return rig;
}

// [view][24][x, y, c] for the joints.
std::vector<double> project(mvfit_rig* rig, int views, const double* joints) {
  std::vector<double> obs(static_cast<size_t>(views) * 24 * 3);
  for (int v = 0; v < views; ++v) {
    double px[48];
    assert_int_equal(mvfit_rig_project(px, nullptr, rig, v, joints, 24), 0);
    for (int j = 0; j < 24; ++j) {
      obs[(v * 24 + j) * 3 + 0] = px[2 * j];
      obs[(v * 24 + j) * 3 + 1] = px[2 * j + 1];
      obs[(v * 24 + j) * 3 + 2] = 0.9;
    }
  }
  return obs;
}

// get_param succeeds and returns exactly want.
void expect_param(const mvfit_fitter* f, int id, double want) {
  double v = 0.0;
  assert_int_equal(mvfit_fitter_get_param(&v, f, id), 0);
  assert_true(v == want);
}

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
  assert_true(err < 0.01);
  mvfit_fit_summary s;
  assert_int_equal(mvfit_fit_result_summary(&s, r), 0);
  assert_true(s.stage[0].ran == 1 && s.stage[1].ran == 1);
  assert_true(s.stage[1].status == MVFIT_SOLVER_SUCCEEDED || s.stage[1].status == MVFIT_SOLVER_ACCEPTABLE ||
              s.stage[1].status == MVFIT_SOLVER_MAX_ITER);
  assert_true(s.keypoints_used == 24);
  assert_true(s.mpjpe < 0.01 && s.mpjpe > 0);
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
  assert_true(mean_dist(fj, joints, 24) < 0.01);
  size_t k = 0;
  assert_int_equal(mvfit_fit_result_targets(r, tgt, conf, 24, &k), 0);
  assert_true(k == 24 && mean_dist(tgt, joints, 24) < 1e-6);  // exact triangulation
  // Wrong sizes.
  assert_int_equal(mvfit_fitter_fit_2d(nullptr, f, rig, obs.data(), 3, 24), MVFIT_EINVAL);
  assert_int_equal(mvfit_fitter_fit_2d(nullptr, f, rig, obs.data(), 4, 25), MVFIT_ESHAPE);
  mvfit_fitter_free(f);
  mvfit_rig_free(rig);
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
  assert_true(mean_dist(fj, joints, 24) < 0.02);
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

// The dense solver (default) and MUMPS (the experimental switch) solve the
// same Ipopt problems: the fits agree to well under a micrometre.
void test_dense_vs_mumps(void**) {
  double pose[72], betas[10], trans[3], joints[72], fitted[2][72];
  truth(pose, betas, trans, 0.5);
  joints_of(betas, pose, trans, joints);
  for (int dense = 0; dense < 2; ++dense) {
    mvfit_fitter* f = nullptr;
    assert_int_equal(mvfit_fitter_new(&f, g_model, nullptr), 0);
    assert_int_equal(mvfit_fitter_set_param(f, MVFIT_PARAM_EXP_DENSE_SOLVER, dense), 0);
    mvfit_fit_result* r = nullptr;
    assert_int_equal(mvfit_fitter_fit_3d(&r, f, joints, nullptr, 24), 0);
    assert_int_equal(mvfit_fit_result_joints(r, fitted[dense], 72), 0);
    assert_true(mean_dist(fitted[dense], joints, 24) < 0.012);
    mvfit_fit_result_free(r);
    mvfit_fitter_free(f);
  }
  const double d = mean_dist(fitted[0], fitted[1], 24);
  std::printf("dense vs MUMPS: mean joint difference %.3g m\n", d);
  assert_true(d < 1e-6);
}

void test_sequence(void**) {
  mvfit_fitter* f = nullptr;
  assert_int_equal(mvfit_fitter_new(&f, g_model, nullptr), 0);
  assert_int_equal(mvfit_fitter_set_param(f, MVFIT_PARAM_SHAPE_FRAMES, 3), 0);
  assert_int_equal(mvfit_fitter_set_param(f, MVFIT_PARAM_TEMPORAL_POSE, 1.0), 0);
  double pose[72], betas[10], trans[3], joints[72];
  truth(pose, betas, trans, 0.4);
  int cold_iter = 0, warm_iter = 0;
  double held[10] = {0};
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
    const int it = s.stage[0].iterations + s.stage[1].iterations;
    // The LM pre-solve runs before Ipopt (default 15 iterations at most); from a
    // cold start there is always descent to make.
    for (int k = 0; k < 2; ++k)
      if (s.stage[k].ran) {
        assert_true(s.stage[k].presolve_iterations <= 15);
        if (t == 0) assert_true(s.stage[k].presolve_iterations >= 1);
      }
    if (t == 0) cold_iter = it;
    else warm_iter = std::max(warm_iter, it);
    double b[10];
    assert_int_equal(mvfit_fit_result_params(r, b, 10, nullptr, nullptr, nullptr), 0);
    if (t == 3) std::memcpy(held, b, sizeof b);
    if (t > 3)
      for (int i = 0; i < 10; ++i) assert_true(b[i] == held[i]);
    double fj[72];
    assert_int_equal(mvfit_fit_result_joints(r, fj, 72), 0);
    assert_true(mean_dist(fj, joints, 24) < 0.012);
    mvfit_fit_result_free(r);
  }
  std::printf("sequence: cold %d iterations, warm at most %d\n", cold_iter, warm_iter);
  assert_true(warm_iter < cold_iter);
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
      cmocka_unit_test(test_joint_limits_hold),
      cmocka_unit_test(test_fit_2d),
      cmocka_unit_test(test_failure_paths),
      cmocka_unit_test(test_gmm_prior_file),
      cmocka_unit_test(test_dense_vs_mumps),
      cmocka_unit_test(test_sequence),
      cmocka_unit_test(test_threads),
  };
  return cmocka_run_group_tests(tests, group_setup, group_teardown);
}
