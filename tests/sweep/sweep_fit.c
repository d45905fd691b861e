/* Sweep entries of mvfit/fit.h (the fitter, its parameters and its results). */
#include "sweep/sweep.h"

static void fitter_options_init(const sweep_fixture *fx) {
  (void)fx;
  mvfit_fitter_options o;
  EXPECT(mvfit_fitter_options_init(NULL, MVFIT_FITTER_OPTIONS_VERSION), MVFIT_EINVAL);
  EXPECT(mvfit_fitter_options_init(&o, 0), MVFIT_EVERSION);
  EXPECT(mvfit_fitter_options_init(&o, MVFIT_FITTER_OPTIONS_VERSION + 1), MVFIT_EVERSION);
}

static void fitter_set_param(const sweep_fixture *fx) {
  mvfit_fitter *f = fx->fitter;
  double before = 0, after = 0;
  assert_int_equal(mvfit_fitter_get_param(&before, f, MVFIT_PARAM_STAGE2_SHAPE), MVFIT_OK);
  EXPECT(mvfit_fitter_set_param(NULL, MVFIT_PARAM_TOL, 1e-6), MVFIT_EINVAL);
  EXPECT(mvfit_fitter_set_param(f, -1, 1.0), MVFIT_EINVAL);
  EXPECT(mvfit_fitter_set_param(f, MVFIT_PARAM_FACE_EYES + 1, 1.0), MVFIT_EINVAL); /* the first unknown id */
  EXPECT(mvfit_fitter_set_param(f, MVFIT_PARAM_FACE_EXPRESSIONS, 101), MVFIT_EINVAL);
  EXPECT(mvfit_fitter_set_param(f, MVFIT_PARAM_FACE_EXPRESSIONS, 2.5), MVFIT_EINVAL); /* integral */
  EXPECT(mvfit_fitter_set_param(f, MVFIT_PARAM_FACE_EXPRESSION_PRIOR, -1.0), MVFIT_EINVAL);
  EXPECT(mvfit_fitter_set_param(f, MVFIT_PARAM_FACE, 2), MVFIT_EINVAL);
  EXPECT(mvfit_fitter_set_param(f, MVFIT_PARAM_EXPERIMENTAL_BEGIN + 99, 1.0), MVFIT_EINVAL);
  EXPECT(mvfit_fitter_set_param(f, MVFIT_PARAM_STAGE2_SHAPE, NAN), MVFIT_EINVAL);
  EXPECT(mvfit_fitter_set_param(f, MVFIT_PARAM_STAGE2_SHAPE, INFINITY), MVFIT_EINVAL);
  EXPECT(mvfit_fitter_set_param(f, MVFIT_PARAM_STAGE2_SHAPE, -1.0), MVFIT_EINVAL);
  EXPECT(mvfit_fitter_set_param(f, MVFIT_PARAM_STAGE2_KEYPOINTS, 0.0), MVFIT_EINVAL); /* > 0 */
  EXPECT(mvfit_fitter_set_param(f, MVFIT_PARAM_MAX_ITER_STAGE1, 2.5), MVFIT_EINVAL);  /* integral */
  EXPECT(mvfit_fitter_set_param(f, MVFIT_PARAM_PRINT_LEVEL, 13), MVFIT_EINVAL);
  EXPECT(mvfit_fitter_set_param(f, MVFIT_PARAM_WARM_START, 2), MVFIT_EINVAL);
  assert_int_equal(mvfit_fitter_get_param(&after, f, MVFIT_PARAM_STAGE2_SHAPE), MVFIT_OK);
  assert_true(after == before); /* a rejected value changes nothing */
}

static void fitter_get_param(const sweep_fixture *fx) {
  double v = -3;
  EXPECT(mvfit_fitter_get_param(NULL, fx->fitter, MVFIT_PARAM_TOL), MVFIT_EINVAL);
  EXPECT(mvfit_fitter_get_param(&v, NULL, MVFIT_PARAM_TOL), MVFIT_EINVAL);
  EXPECT(mvfit_fitter_get_param(&v, fx->fitter, 999), MVFIT_EINVAL);
  assert_true(v == -3);
}

static void fitter_param_bounds(const sweep_fixture *fx) {
  (void)fx;
  double lo = 7, hi = 7;
  EXPECT(mvfit_fitter_param_bounds(&lo, &hi, -5), MVFIT_EINVAL);
  EXPECT(mvfit_fitter_param_bounds(&lo, &hi, 999), MVFIT_EINVAL);
  assert_true(lo == 7 && hi == 7);
  EXPECT_OK(mvfit_fitter_param_bounds(NULL, NULL, MVFIT_PARAM_TOL)); /* either may be NULL */
}

static void fitter_new(const sweep_fixture *fx) {
  mvfit_fitter *f = NULL;
  mvfit_fitter_options o = MVFIT_FITTER_OPTIONS_INIT;
  EXPECT(mvfit_fitter_new(NULL, fx->model, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_fitter_new(&f, NULL, NULL), MVFIT_EINVAL);
  o.version = 0;
  EXPECT(mvfit_fitter_new(&f, fx->model, &o), MVFIT_EVERSION);
  o = (mvfit_fitter_options)MVFIT_FITTER_OPTIONS_INIT;
  o.num_betas = -1;
  EXPECT(mvfit_fitter_new(&f, fx->model, &o), MVFIT_EINVAL);
  o = (mvfit_fitter_options)MVFIT_FITTER_OPTIONS_INIT;
  o.use_boc = 2;
  EXPECT(mvfit_fitter_new(&f, fx->model, &o), MVFIT_EINVAL);
  o = (mvfit_fitter_options)MVFIT_FITTER_OPTIONS_INIT;
  o.shape_frames = -1;
  EXPECT(mvfit_fitter_new(&f, fx->model, &o), MVFIT_EINVAL);
  o = (mvfit_fitter_options)MVFIT_FITTER_OPTIONS_INIT;
  o.print_level = 99;
  EXPECT(mvfit_fitter_new(&f, fx->model, &o), MVFIT_EINVAL);
  assert_null(f);
}

static void fitter_free(const sweep_fixture *fx) {
  (void)fx;
  mvfit_fitter_free(NULL);
}

static void fitter_set_layout(const sweep_fixture *fx) {
  EXPECT(mvfit_fitter_set_layout(NULL, fx->layout), MVFIT_EINVAL);
  EXPECT(mvfit_fitter_set_layout(fx->fitter, NULL), MVFIT_EINVAL);
  size_t k = 0;
  assert_int_equal(mvfit_fitter_num_keypoints(&k, fx->fitter), MVFIT_OK);
  assert_int_equal(k, 24); /* unchanged */
}

static void fitter_num_keypoints(const sweep_fixture *fx) {
  size_t k = 0;
  EXPECT(mvfit_fitter_num_keypoints(NULL, fx->fitter), MVFIT_EINVAL);
  EXPECT(mvfit_fitter_num_keypoints(&k, NULL), MVFIT_EINVAL);
}

static void fitter_load_pose_prior(const sweep_fixture *fx) {
  EXPECT(mvfit_fitter_load_pose_prior(NULL, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_fitter_load_pose_prior(fx->fitter, sweep_path(fx, "none.npz")), MVFIT_EIO);
  EXPECT(mvfit_fitter_load_pose_prior(fx->fitter, sweep_path(fx, "truth.json")), MVFIT_EFORMAT);
}

static void fitter_reset(const sweep_fixture *fx) {
  (void)fx;
  EXPECT(mvfit_fitter_reset(NULL), MVFIT_EINVAL);
}

static void fitter_fit_2d(const sweep_fixture *fx) {
  double kp[2 * 24 * 3] = {0};
  mvfit_fit_result *r = (mvfit_fit_result *)fx; /* must come back NULL */
  EXPECT(mvfit_fitter_fit_2d(&r, NULL, fx->rig, kp, 2, 24), MVFIT_EINVAL);
  assert_null(r);
  EXPECT(mvfit_fitter_fit_2d(&r, fx->fitter, NULL, kp, 2, 24), MVFIT_EINVAL);
  EXPECT(mvfit_fitter_fit_2d(&r, fx->fitter, fx->rig, NULL, 2, 24), MVFIT_EINVAL);
  EXPECT(mvfit_fitter_fit_2d(&r, fx->fitter, fx->rig, kp, 3, 24), MVFIT_EINVAL);
  EXPECT(mvfit_fitter_fit_2d(&r, fx->fitter, fx->rig, kp, 2, 25), MVFIT_ESHAPE);
  /* All missing (and NaN is absent, not an error): nothing to fit. */
  kp[0] = NAN;
  kp[5] = NAN;
  EXPECT(mvfit_fitter_fit_2d(&r, fx->fitter, fx->rig, kp, 2, 24), MVFIT_ENODATA);
  assert_null(r);
}

static void fitter_fit_3d(const sweep_fixture *fx) {
  double kp[72], conf[24];
  mvfit_fit_result *r = (mvfit_fit_result *)fx;
  memcpy(kp, fx->joints, sizeof kp);
  for (int i = 0; i < 24; ++i) conf[i] = 1;
  EXPECT(mvfit_fitter_fit_3d(&r, NULL, kp, conf, 24), MVFIT_EINVAL);
  assert_null(r);
  EXPECT(mvfit_fitter_fit_3d(&r, fx->fitter, NULL, conf, 24), MVFIT_EINVAL);
  EXPECT(mvfit_fitter_fit_3d(&r, fx->fitter, kp, conf, 23), MVFIT_ESHAPE);
  kp[10] = NAN;
  EXPECT(mvfit_fitter_fit_3d(&r, fx->fitter, kp, conf, 24), MVFIT_ENONFINITE);
  kp[10] = INFINITY;
  EXPECT(mvfit_fitter_fit_3d(&r, fx->fitter, kp, NULL, 24), MVFIT_ENONFINITE);
  kp[10] = fx->joints[10];
  conf[2] = NAN;
  EXPECT(mvfit_fitter_fit_3d(&r, fx->fitter, kp, conf, 24), MVFIT_ENONFINITE);
  conf[2] = INFINITY;
  EXPECT(mvfit_fitter_fit_3d(&r, fx->fitter, kp, conf, 24), MVFIT_ENONFINITE);
  for (int i = 0; i < 24; ++i) conf[i] = i < 2; /* two keypoints are not enough */
  EXPECT(mvfit_fitter_fit_3d(&r, fx->fitter, kp, conf, 24), MVFIT_ENODATA);
  assert_null(r);
}

static void fitter_last_result(const sweep_fixture *fx) {
  const mvfit_fit_result *r = NULL;
  mvfit_fitter *fresh = NULL;
  EXPECT(mvfit_fitter_last_result(NULL, fx->fitter), MVFIT_EINVAL);
  EXPECT(mvfit_fitter_last_result(&r, NULL), MVFIT_EINVAL);
  assert_int_equal(mvfit_fitter_new(&fresh, fx->model, NULL), MVFIT_OK);
  EXPECT(mvfit_fitter_last_result(&r, fresh), MVFIT_ENODATA);
  mvfit_fitter_free(fresh);
  assert_null(r);
}

static void layout_keypoints(const sweep_fixture *fx) {
  double out[75], betas[11] = {0}, pose[72] = {0}, trans[3] = {0};
  size_t n = 0;
  sweep_fill(out, 75);
  EXPECT(mvfit_layout_keypoints(out, 25, &n, NULL, fx->model, NULL, 0, NULL, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_layout_keypoints(out, 25, &n, fx->layout, NULL, NULL, 0, NULL, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_layout_keypoints(out, 25, &n, fx->layout, fx->model, betas, 11, NULL, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_layout_keypoints(out, 25, &n, fx->layout, fx->model, NULL, 3, NULL, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_layout_keypoints(out, 24, &n, fx->layout, fx->model, NULL, 0, NULL, NULL), MVFIT_EBUFSIZE);
  assert_int_equal(n, 25);
  betas[9] = NAN;
  EXPECT(mvfit_layout_keypoints(out, 25, &n, fx->layout, fx->model, betas, 10, NULL, NULL), MVFIT_ENONFINITE);
  pose[71] = NAN;
  EXPECT(mvfit_layout_keypoints(out, 25, &n, fx->layout, fx->model, NULL, 0, pose, NULL), MVFIT_ENONFINITE);
  trans[0] = INFINITY;
  EXPECT(mvfit_layout_keypoints(out, 25, &n, fx->layout, fx->model, NULL, 0, NULL, trans), MVFIT_ENONFINITE);
  UNTOUCHED(out, 75);
}

static void fit_result_free(const sweep_fixture *fx) {
  (void)fx;
  mvfit_fit_result_free(NULL);
}

static void fit_result_params(const sweep_fixture *fx) {
  double betas[10], pose[72];
  size_t nb = 0;
  sweep_fill(betas, 10);
  EXPECT(mvfit_fit_result_params(NULL, betas, 10, &nb, pose, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_fit_result_params(fx->result, betas, 9, &nb, NULL, NULL), MVFIT_EBUFSIZE);
  UNTOUCHED(betas, 10);
  EXPECT_OK(mvfit_fit_result_params(fx->result, NULL, 0, NULL, NULL, NULL)); /* every output may be NULL */
}

static void fit_result_pose(const sweep_fixture *fx) {
  double pose[72];
  size_t n = 0;
  sweep_fill(pose, 72);
  EXPECT(mvfit_fit_result_pose(pose, 24, &n, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_fit_result_pose(NULL, 24, &n, fx->result), MVFIT_EINVAL);
  EXPECT(mvfit_fit_result_pose(pose, 23, &n, fx->result), MVFIT_EBUFSIZE);
  assert_int_equal(n, 24);
  UNTOUCHED(pose, 72);
  n = 0;
  EXPECT_OK(mvfit_fit_result_pose(NULL, 0, &n, fx->result)); /* the count */
  assert_int_equal(n, 24);
}

static void fit_result_expression(const sweep_fixture *fx) {
  double e[4];
  size_t n = 9;
  sweep_fill(e, 4);
  EXPECT(mvfit_fit_result_expression(e, 4, &n, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_fit_result_expression(NULL, 4, &n, fx->result), MVFIT_EINVAL);
  EXPECT(mvfit_fit_result_expression(NULL, 0, NULL, fx->result), MVFIT_EINVAL); /* a count query needs out_count */
  EXPECT_OK(mvfit_fit_result_expression(NULL, 0, &n, fx->result));
  assert_int_equal(n, 0); /* the default body has no expressions */
  UNTOUCHED(e, 4);
}

static void fit_result_easymocap(const sweep_fixture *fx) {
  double rh[3];
  EXPECT(mvfit_fit_result_easymocap(NULL, rh, NULL, NULL), MVFIT_EINVAL);
  EXPECT_OK(mvfit_fit_result_easymocap(fx->result, NULL, NULL, NULL));
}

static void params_to_easymocap(const sweep_fixture *fx) {
  double rh[3], th[3], betas[11] = {0}, pose[72] = {0}, trans[3] = {0};
  sweep_fill(rh, 3);
  sweep_fill(th, 3);
  EXPECT(mvfit_params_to_easymocap(rh, th, NULL, betas, 10, pose, trans), MVFIT_EINVAL);
  EXPECT(mvfit_params_to_easymocap(rh, th, fx->model, NULL, 10, pose, trans), MVFIT_EINVAL);
  EXPECT(mvfit_params_to_easymocap(rh, th, fx->model, betas, 11, pose, trans), MVFIT_EINVAL);
  EXPECT(mvfit_params_to_easymocap(rh, th, fx->model, betas, 10, NULL, trans), MVFIT_EINVAL);
  EXPECT(mvfit_params_to_easymocap(rh, th, fx->model, betas, 10, pose, NULL), MVFIT_EINVAL);
  pose[1] = NAN;
  EXPECT(mvfit_params_to_easymocap(rh, th, fx->model, betas, 10, pose, trans), MVFIT_ENONFINITE);
  pose[1] = 0;
  betas[0] = NAN;
  EXPECT(mvfit_params_to_easymocap(rh, th, fx->model, betas, 10, pose, trans), MVFIT_ENONFINITE);
  betas[0] = 0;
  trans[1] = INFINITY;
  EXPECT(mvfit_params_to_easymocap(rh, th, fx->model, betas, 10, pose, trans), MVFIT_ENONFINITE);
  UNTOUCHED(rh, 3);
  UNTOUCHED(th, 3);
}

static void fit_result_summary(const sweep_fixture *fx) {
  mvfit_fit_summary s;
  EXPECT(mvfit_fit_result_summary(NULL, fx->result), MVFIT_EINVAL);
  EXPECT(mvfit_fit_result_summary(&s, NULL), MVFIT_EINVAL);
}

static void fit_result_keypoints(const sweep_fixture *fx) {
  double out[72];
  size_t n = 0;
  sweep_fill(out, 72);
  EXPECT(mvfit_fit_result_keypoints(NULL, out, 72, &n), MVFIT_EINVAL);
  EXPECT(mvfit_fit_result_keypoints(fx->result, out, 71, &n), MVFIT_EBUFSIZE);
  assert_int_equal(n, 24);
  n = 0;
  EXPECT_OK(mvfit_fit_result_keypoints(fx->result, NULL, 0, &n)); /* out NULL: the count only */
  assert_int_equal(n, 24);
  UNTOUCHED(out, 72);
}

static void fit_result_targets(const sweep_fixture *fx) {
  double pts[72], conf[24];
  size_t n = 0;
  sweep_fill(pts, 72);
  sweep_fill(conf, 24);
  EXPECT(mvfit_fit_result_targets(NULL, pts, conf, 24, &n), MVFIT_EINVAL);
  EXPECT(mvfit_fit_result_targets(fx->result, pts, conf, 23, &n), MVFIT_EBUFSIZE);
  EXPECT(mvfit_fit_result_targets(fx->result, NULL, conf, 23, &n), MVFIT_EBUFSIZE);
  UNTOUCHED(pts, 72);
  UNTOUCHED(conf, 24);
}

static void fit_result_joints(const sweep_fixture *fx) {
  double j[72];
  sweep_fill(j, 72);
  EXPECT(mvfit_fit_result_joints(NULL, j, 72), MVFIT_EINVAL);
  EXPECT(mvfit_fit_result_joints(fx->result, NULL, 72), MVFIT_EINVAL);
  EXPECT(mvfit_fit_result_joints(fx->result, j, 71), MVFIT_EBUFSIZE);
  UNTOUCHED(j, 72);
}

static void fit_result_vertices(const sweep_fixture *fx) {
  double v[30];
  size_t n = 0;
  sweep_fill(v, 30);
  EXPECT(mvfit_fit_result_vertices(NULL, v, 30, &n), MVFIT_EINVAL);
  EXPECT(mvfit_fit_result_vertices(fx->result, v, 30, &n), MVFIT_EBUFSIZE);
  assert_int_equal(n, (size_t)mvfit_model_num_vertices(fx->model));
  UNTOUCHED(v, 30);
}

const sweep_entry sweep_fit[] = {
    {"mvfit_fitter_options_init", fitter_options_init},
    {"mvfit_fitter_set_param", fitter_set_param},
    {"mvfit_fitter_get_param", fitter_get_param},
    {"mvfit_fitter_param_bounds", fitter_param_bounds},
    {"mvfit_fitter_new", fitter_new},
    {"mvfit_fitter_free", fitter_free},
    {"mvfit_fitter_set_layout", fitter_set_layout},
    {"mvfit_fitter_num_keypoints", fitter_num_keypoints},
    {"mvfit_fitter_load_pose_prior", fitter_load_pose_prior},
    {"mvfit_fitter_reset", fitter_reset},
    {"mvfit_fitter_fit_2d", fitter_fit_2d},
    {"mvfit_fitter_fit_3d", fitter_fit_3d},
    {"mvfit_fitter_last_result", fitter_last_result},
    {"mvfit_layout_keypoints", layout_keypoints},
    {"mvfit_fit_result_free", fit_result_free},
    {"mvfit_fit_result_params", fit_result_params},
    {"mvfit_fit_result_pose", fit_result_pose},
    {"mvfit_fit_result_expression", fit_result_expression},
    {"mvfit_fit_result_easymocap", fit_result_easymocap},
    {"mvfit_params_to_easymocap", params_to_easymocap},
    {"mvfit_fit_result_summary", fit_result_summary},
    {"mvfit_fit_result_keypoints", fit_result_keypoints},
    {"mvfit_fit_result_targets", fit_result_targets},
    {"mvfit_fit_result_joints", fit_result_joints},
    {"mvfit_fit_result_vertices", fit_result_vertices},
    {NULL, NULL},
};
