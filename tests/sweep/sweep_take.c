/* Sweep entries of mvfit/take.h (the fixture's take: 3D only, one frame). */
#include "sweep/sweep.h"

static void take_options_init(const sweep_fixture *fx) {
  (void)fx;
  mvfit_take_options o;
  EXPECT(mvfit_take_options_init(NULL, MVFIT_TAKE_OPTIONS_VERSION), MVFIT_EINVAL);
  EXPECT(mvfit_take_options_init(&o, 0), MVFIT_EVERSION);
  EXPECT(mvfit_take_options_init(&o, MVFIT_TAKE_OPTIONS_VERSION + 1), MVFIT_EVERSION);
}

static void take_set_param(const sweep_fixture *fx) {
  double before = 0, after = 0;
  assert_int_equal(mvfit_take_get_param(&before, fx->take, MVFIT_TAKE_PARAM_POSE_PRIOR), MVFIT_OK);
  EXPECT(mvfit_take_set_param(NULL, MVFIT_TAKE_PARAM_POSE_PRIOR, 1), MVFIT_EINVAL);
  EXPECT(mvfit_take_set_param(fx->take, -1, 1), MVFIT_EINVAL);
  EXPECT(mvfit_take_set_param(fx->take, 20, 1), MVFIT_EINVAL); /* past the last */
  EXPECT(mvfit_take_set_param(fx->take, MVFIT_TAKE_PARAM_LEARN_OFFSETS, 0.5), MVFIT_EINVAL);
  EXPECT(mvfit_take_set_param(fx->take, MVFIT_TAKE_PARAM_POSE_PRIOR, NAN), MVFIT_EINVAL);
  EXPECT(mvfit_take_set_param(fx->take, MVFIT_TAKE_PARAM_POSE_PRIOR, -INFINITY), MVFIT_EINVAL);
  EXPECT(mvfit_take_set_param(fx->take, MVFIT_TAKE_PARAM_POSE_PRIOR, -1), MVFIT_EINVAL);
  EXPECT(mvfit_take_set_param(fx->take, MVFIT_TAKE_PARAM_KEYPOINTS, 0), MVFIT_EINVAL); /* > 0 */
  EXPECT(mvfit_take_set_param(fx->take, MVFIT_TAKE_PARAM_MAX_ITER, 2.5), MVFIT_EINVAL);
  EXPECT(mvfit_take_set_param(fx->take, MVFIT_TAKE_PARAM_IRLS_ROUNDS, 0.5), MVFIT_EINVAL);
  assert_int_equal(mvfit_take_get_param(&after, fx->take, MVFIT_TAKE_PARAM_POSE_PRIOR), MVFIT_OK);
  assert_true(after == before);
}

static void take_get_param(const sweep_fixture *fx) {
  double v = -3;
  EXPECT(mvfit_take_get_param(NULL, fx->take, 0), MVFIT_EINVAL);
  EXPECT(mvfit_take_get_param(&v, NULL, 0), MVFIT_EINVAL);
  EXPECT(mvfit_take_get_param(&v, fx->take, 99), MVFIT_EINVAL);
  assert_true(v == -3);
}

static void take_param_bounds(const sweep_fixture *fx) {
  (void)fx;
  double lo = 7, hi = 7;
  EXPECT(mvfit_take_param_bounds(&lo, &hi, -1), MVFIT_EINVAL);
  EXPECT(mvfit_take_param_bounds(&lo, &hi, 20), MVFIT_EINVAL);
  assert_true(lo == 7 && hi == 7);
  EXPECT_OK(mvfit_take_param_bounds(NULL, NULL, MVFIT_TAKE_PARAM_TOL));
}

static void take_new(const sweep_fixture *fx) {
  mvfit_take *t = NULL;
  mvfit_take_options o = MVFIT_TAKE_OPTIONS_INIT;
  EXPECT(mvfit_take_new(NULL, fx->fitter, NULL, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_take_new(&t, NULL, NULL, NULL), MVFIT_EINVAL);
  o.version = 0;
  EXPECT(mvfit_take_new(&t, fx->fitter, NULL, &o), MVFIT_EVERSION);
  o = (mvfit_take_options)MVFIT_TAKE_OPTIONS_INIT;
  o.fps = 0;
  EXPECT(mvfit_take_new(&t, fx->fitter, NULL, &o), MVFIT_EINVAL);
  o.fps = NAN;
  EXPECT(mvfit_take_new(&t, fx->fitter, NULL, &o), MVFIT_EINVAL);
  o.fps = INFINITY;
  EXPECT(mvfit_take_new(&t, fx->fitter, NULL, &o), MVFIT_EINVAL);
  o = (mvfit_take_options)MVFIT_TAKE_OPTIONS_INIT;
  o.refine_shape = 2;
  EXPECT(mvfit_take_new(&t, fx->fitter, NULL, &o), MVFIT_EINVAL);
  assert_null(t);
}

static void take_free(const sweep_fixture *fx) {
  (void)fx;
  mvfit_take_free(NULL);
}

static void take_add_frame(const sweep_fixture *fx) {
  static double kp[2 * 24 * 3];
  mvfit_take *t = NULL;
  assert_int_equal(mvfit_take_new(&t, fx->fitter, fx->rig, NULL), MVFIT_OK);
  for (int i = 0; i < 2 * 24 * 3; i += 3) kp[i] = 900, kp[i + 1] = 500, kp[i + 2] = 0.8;
  EXPECT(mvfit_take_add_frame(NULL, fx->result, kp, 2, 24), MVFIT_EINVAL);
  EXPECT(mvfit_take_add_frame(fx->take, fx->result, kp, 2, 24), MVFIT_EINVAL); /* keypoints, no rig */
  EXPECT(mvfit_take_add_frame(t, fx->result, kp, 3, 24), MVFIT_EINVAL);
  EXPECT(mvfit_take_add_frame(t, fx->result, kp, 2, 25), MVFIT_EINVAL);
  size_t first = 9, end = 9;
  assert_int_equal(mvfit_take_frames(&first, &end, t), MVFIT_OK);
  assert_true(first == 0 && end == 0); /* no frame was added */
  /* A detection at infinity or NaN is absent, as in triangulate.h: the frame is added. */
  kp[4] = INFINITY;
  kp[9] = NAN;
  EXPECT_OK(mvfit_take_add_frame(t, fx->result, kp, 2, 24));
  assert_int_equal(mvfit_take_frames(&first, &end, t), MVFIT_OK);
  assert_true(first == 0 && end == 1);
  mvfit_take_free(t);
}

static void take_frames(const sweep_fixture *fx) {
  size_t a = 0, b = 0;
  EXPECT(mvfit_take_frames(&a, &b, NULL), MVFIT_EINVAL);
  EXPECT_OK(mvfit_take_frames(NULL, NULL, fx->take)); /* either output may be NULL */
}

static void take_refine(const sweep_fixture *fx) {
  mvfit_take_summary s;
  memset(&s, 0, sizeof s);
  s.version = MVFIT_TAKE_SUMMARY_VERSION;
  EXPECT(mvfit_take_refine(&s, NULL, 0, 1), MVFIT_EINVAL);
  EXPECT(mvfit_take_refine(&s, fx->take, 0, 0), MVFIT_EINVAL);
  EXPECT(mvfit_take_refine(&s, fx->take, 0, 2), MVFIT_EINVAL);
  EXPECT(mvfit_take_refine(&s, fx->take, 1, 1), MVFIT_EINVAL);
  EXPECT(mvfit_take_refine(&s, fx->take, SIZE_MAX, 2), MVFIT_EINVAL); /* first + count overflows */
  s.version = 0;
  EXPECT(mvfit_take_refine(&s, fx->take, 0, 1), MVFIT_EVERSION);
}

static void take_hold_shape(const sweep_fixture *fx) {
  (void)fx;
  EXPECT(mvfit_take_hold_shape(NULL), MVFIT_EINVAL);
}

static void take_betas(const sweep_fixture *fx) {
  double b[10];
  size_t n = 0;
  sweep_fill(b, 10);
  EXPECT(mvfit_take_betas(b, 10, &n, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_take_betas(b, 9, &n, fx->take), MVFIT_EBUFSIZE);
  assert_int_equal(n, 10);
  EXPECT(mvfit_take_betas(NULL, 10, &n, fx->take), MVFIT_EINVAL);
  UNTOUCHED(b, 10);
}

static void take_keypoint_offsets(const sweep_fixture *fx) {
  double o[3 * 64];
  size_t n = 0;
  sweep_fill(o, 3 * 64);
  EXPECT(mvfit_take_keypoint_offsets(o, 64, &n, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_take_keypoint_offsets(NULL, 0, NULL, fx->take), MVFIT_EINVAL);
  EXPECT_OK(mvfit_take_keypoint_offsets(NULL, 0, &n, fx->take));
  assert_true(n > 0 && n < 64);
  EXPECT(mvfit_take_keypoint_offsets(o, n - 1, &n, fx->take), MVFIT_EBUFSIZE);
  EXPECT(mvfit_take_keypoint_offsets(NULL, n, &n, fx->take), MVFIT_EINVAL);
  UNTOUCHED(o, 3 * 64);
}

static void take_result(const sweep_fixture *fx) {
  mvfit_fit_result *r = (mvfit_fit_result *)fx;
  EXPECT(mvfit_take_result(NULL, fx->take, 0), MVFIT_EINVAL);
  EXPECT(mvfit_take_result(&r, NULL, 0), MVFIT_EINVAL);
  EXPECT(mvfit_take_result(&r, fx->take, 1), MVFIT_EINVAL);
  EXPECT(mvfit_take_result(&r, fx->take, SIZE_MAX), MVFIT_EINVAL);
}

static void take_release(const sweep_fixture *fx) {
  (void)fx;
  EXPECT(mvfit_take_release(NULL, 0), MVFIT_EINVAL);
}

const sweep_entry sweep_take[] = {
    {"mvfit_take_options_init", take_options_init},
    {"mvfit_take_set_param", take_set_param},
    {"mvfit_take_get_param", take_get_param},
    {"mvfit_take_param_bounds", take_param_bounds},
    {"mvfit_take_new", take_new},
    {"mvfit_take_free", take_free},
    {"mvfit_take_add_frame", take_add_frame},
    {"mvfit_take_frames", take_frames},
    {"mvfit_take_refine", take_refine},
    {"mvfit_take_hold_shape", take_hold_shape},
    {"mvfit_take_betas", take_betas},
    {"mvfit_take_keypoint_offsets", take_keypoint_offsets},
    {"mvfit_take_result", take_result},
    {"mvfit_take_release", take_release},
    {NULL, NULL},
};
