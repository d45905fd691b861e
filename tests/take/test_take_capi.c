/* Whole-take refinement through the public C API: a synthetic take (a swaying,
 * walking body on the embedded model, 4 cameras, 2 px noise) fitted frame by
 * frame, refined, read back; a gap; windows with release; parameters; and every
 * bad call with its code. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <cmocka.h>

#include <mvfit/mvfit.h>

#include "common/capi_test.h"

#define K 25
#define V 4
#define FRAMES 40

static uint64_t g_rng = 12345;
static double uniform01(void) {
  g_rng = g_rng * 6364136223846793005ull + 1442695040888963407ull;
  return (double)(g_rng >> 11) * (1.0 / 9007199254740992.0);
}
static double gauss(void) {
  double u1 = uniform01(), u2 = uniform01();
  if (u1 < 1e-300) u1 = 1e-300;
  return sqrt(-2.0 * log(u1)) * cos(6.283185307179586 * u2);
}

/* Four cameras on a 4 m circle, 1.4 m high, looking at (0, 0.9, 0). */
static mvfit_rig *make_rig(void) { return ring_rig(V, 4.0, 1.4, 1400, 0.3); }

/* The truth of frame f: arms and legs swinging, a slow turn and walk. */
static void truth(int f, double pose[72], double trans[3], double betas[10]) {
  memset(pose, 0, 72 * sizeof(double));
  const double s = sin(0.25 * f);
  pose[1] = 0.5 + 0.01 * f;
  pose[3 * 1] = -0.4 * s;        /* left hip flexion */
  pose[3 * 2] = 0.4 * s;
  pose[3 * 4] = 0.3 + 0.3 * s;   /* knees */
  pose[3 * 5] = 0.3 - 0.3 * s;
  pose[3 * 16 + 2] = -1.1;       /* arms down, swinging */
  pose[3 * 17 + 2] = 1.1;
  pose[3 * 16 + 1] = 0.3 * s;
  pose[3 * 17 + 1] = 0.3 * s;
  pose[3 * 18 + 1] = -0.4;       /* elbows */
  pose[3 * 19 + 1] = 0.4;
  trans[0] = 0.2 * sin(0.05 * f);
  trans[1] = 0.0;
  trans[2] = 0.012 * f;
  for (int b = 0; b < 10; ++b) betas[b] = 0.6 * sin(1.3 * b + 0.5);
}

typedef struct {
  mvfit_model *model;
  mvfit_layout *layout;
  mvfit_rig *rig;
  mvfit_fitter *fitter;
} setup;

static void make(setup *s) {
  assert_int_equal(mvfit_model_new_default(&s->model), MVFIT_OK);
  assert_int_equal(mvfit_layout_builtin(&s->layout, "BODY_25"), MVFIT_OK);
  s->rig = make_rig();
  assert_int_equal(mvfit_fitter_new(&s->fitter, s->model, NULL), MVFIT_OK);
  assert_int_equal(mvfit_fitter_set_layout(s->fitter, s->layout), MVFIT_OK);
}

static void destroy(setup *s) {
  mvfit_fitter_free(s->fitter);
  mvfit_rig_free(s->rig);
  mvfit_layout_free(s->layout);
  mvfit_model_free(s->model);
}

/* Frame f's detections: truth keypoints projected, 2 px noise, confidence 0.9. */
static void detect(const setup *s, int f, double kp2d[V * K * 3], double truth_kp[K * 3]) {
  double pose[72], trans[3], betas[10], px[2 * K];
  size_t n = 0;
  truth(f, pose, trans, betas);
  assert_int_equal(mvfit_layout_keypoints(truth_kp, K, &n, s->layout, s->model, betas, 10, pose, trans), MVFIT_OK);
  for (int v = 0; v < V; ++v) {
    assert_int_equal(mvfit_rig_project(px, NULL, s->rig, (size_t)v, truth_kp, K), MVFIT_OK);
    for (int k = 0; k < K; ++k) {
      double *o = &kp2d[(v * K + k) * 3];
      o[0] = px[2 * k] + 2.0 * gauss();
      o[1] = px[2 * k + 1] + 2.0 * gauss();
      o[2] = 0.9;
    }
  }
}

static double kp_error(const mvfit_fit_result *r, const double truth_kp[K * 3]) {
  double kp[K * 3], sum = 0;
  size_t n = 0;
  assert_int_equal(mvfit_fit_result_keypoints(r, kp, sizeof kp / sizeof kp[0], &n), MVFIT_OK);
  for (int k = 0; k < K; ++k)
    sum += sqrt(pow(kp[3 * k] - truth_kp[3 * k], 2) + pow(kp[3 * k + 1] - truth_kp[3 * k + 1], 2) +
                pow(kp[3 * k + 2] - truth_kp[3 * k + 2], 2));
  return sum / K;
}

static void test_refine_take(void **state) {
  (void)state;
  setup s;
  make(&s);
  mvfit_take *take = NULL;
  mvfit_take_options o;
  assert_int_equal(mvfit_take_options_init(&o, MVFIT_TAKE_OPTIONS_VERSION), MVFIT_OK);
  o.fps = 30;
  assert_int_equal(mvfit_take_new(&take, s.fitter, s.rig, &o), MVFIT_OK);
  static double kp2d[FRAMES][V * K * 3], truth_kp[FRAMES][K * 3];
  double before = 0;
  int fitted = 0;
  for (int f = 0; f < FRAMES; ++f) {
    detect(&s, f, kp2d[f], truth_kp[f]);
    if (f == 17) { /* a frame the detector lost: a gap */
      assert_int_equal(mvfit_take_add_frame(take, NULL, NULL, 0, 0), MVFIT_OK);
      continue;
    }
    mvfit_fit_result *r = NULL;
    assert_int_equal(mvfit_fitter_fit_2d(&r, s.fitter, s.rig, kp2d[f], V, K), MVFIT_OK);
    before += kp_error(r, truth_kp[f]);
    ++fitted;
    assert_int_equal(mvfit_take_add_frame(take, r, kp2d[f], V, K), MVFIT_OK);
    mvfit_fit_result_free(r);
  }
  size_t first = 9, end = 0;
  assert_int_equal(mvfit_take_frames(&first, &end, take), MVFIT_OK);
  assert_true(first == 0 && end == FRAMES);
  mvfit_take_summary sum;
  memset(&sum, 0, sizeof sum);
  sum.version = MVFIT_TAKE_SUMMARY_VERSION;
  assert_int_equal(mvfit_take_refine(&sum, take, 0, FRAMES), MVFIT_OK);
  assert_true(sum.iterations > 0 && sum.factorizations >= 1);
  assert_true(sum.objective_after < sum.objective_before);
  double after = 0, gap_err = 0;
  for (int f = 0; f < FRAMES; ++f) {
    mvfit_fit_result *r = NULL;
    assert_int_equal(mvfit_take_result(&r, take, (size_t)f), MVFIT_OK);
    mvfit_fit_summary fs;
    assert_int_equal(mvfit_fit_result_summary(&fs, r), MVFIT_OK);
    if (f == 17) {
      assert_int_equal(fs.keypoints_used, 0);
      gap_err = kp_error(r, truth_kp[f]);
    } else {
      assert_true(fs.keypoints_used > 20);
      after += kp_error(r, truth_kp[f]);
    }
    mvfit_fit_result_free(r);
  }
  before /= fitted;
  after /= fitted;
  printf("C API take: %d iterations, %d factorizations, %.1f ms; keypoint error %.2f -> %.2f mm; gap frame %.2f mm\n",
         sum.iterations, sum.factorizations, 1e3 * sum.seconds, 1e3 * before, 1e3 * after, 1e3 * gap_err);
  assert_true(after < 0.95 * before);
  assert_true(gap_err < 0.008); /* measured 3.5 mm: the filled frame lands near where the body was */
  /* One shape for the take. */
  size_t nb = 0;
  assert_int_equal(mvfit_take_betas(NULL, 0, &nb, take), MVFIT_OK);
  assert_int_equal(nb, 10);
  double betas[10];
  expect_error(mvfit_take_betas(betas, 9, &nb, take), MVFIT_EBUFSIZE, "betas");
  assert_int_equal(mvfit_take_betas(betas, 10, NULL, take), MVFIT_OK);
  mvfit_fit_result *r5 = NULL;
  assert_int_equal(mvfit_take_result(&r5, take, 5), MVFIT_OK);
  double b5[10];
  size_t nb5 = 0;
  assert_int_equal(mvfit_fit_result_params(r5, b5, 10, &nb5, NULL, NULL), MVFIT_OK);
  assert_memory_equal(b5, betas, sizeof betas);
  mvfit_fit_result_free(r5);

  /* Release: what is gone cannot be read. */
  assert_int_equal(mvfit_take_release(take, 30), MVFIT_OK);
  assert_int_equal(mvfit_take_frames(&first, &end, take), MVFIT_OK);
  assert_true(first == 28 && end == FRAMES);
  mvfit_fit_result *gone = (mvfit_fit_result *)&first;
  expect_error(mvfit_take_result(&gone, take, 10), MVFIT_EINVAL, "not held");
  assert_null(gone);
  expect_error(mvfit_take_refine(NULL, take, 20, 10), MVFIT_EINVAL, "outside the held frames");
  assert_int_equal(mvfit_take_hold_shape(take), MVFIT_OK);
  assert_int_equal(mvfit_take_refine(NULL, take, 30, 10), MVFIT_OK);
  mvfit_take_free(take);
  destroy(&s);
}

static void test_params_and_errors(void **state) {
  (void)state;
  setup s;
  make(&s);
  mvfit_take *take = NULL;
  expect_error(mvfit_take_new(&take, NULL, s.rig, NULL), MVFIT_EINVAL, "fitter");
  assert_null(take);
  mvfit_take_options o = MVFIT_TAKE_OPTIONS_INIT;
  o.version = 2;
  expect_error(mvfit_take_new(&take, s.fitter, s.rig, &o), MVFIT_EVERSION, "version 2");
  expect_error(mvfit_take_options_init(&o, 0), MVFIT_EVERSION, "version 0");
  expect_error(mvfit_take_options_init(NULL, 1), MVFIT_EINVAL, "opts");
  o = (mvfit_take_options)MVFIT_TAKE_OPTIONS_INIT;
  o.fps = 0;
  expect_error(mvfit_take_new(&take, s.fitter, s.rig, &o), MVFIT_EINVAL, "fps");
  o.fps = 30;
  o.refine_shape = 2;
  expect_error(mvfit_take_new(&take, s.fitter, s.rig, &o), MVFIT_EINVAL, "refine_shape");
  assert_int_equal(mvfit_take_new(&take, s.fitter, NULL, NULL), MVFIT_OK); /* 3D only */

  double v = 0, lo = 0, hi = 0;
  assert_int_equal(mvfit_take_get_param(&v, take, MVFIT_TAKE_PARAM_POSE_ACCELERATION), MVFIT_OK);
  assert_true(v == 1e-2);
  assert_int_equal(mvfit_take_get_param(&v, take, MVFIT_TAKE_PARAM_POSE_PRIOR), MVFIT_OK);
  assert_true(v == 5.0); /* the fitter's stage-2 weight */
  assert_int_equal(mvfit_take_set_param(take, MVFIT_TAKE_PARAM_MAX_ITER, 7), MVFIT_OK);
  assert_int_equal(mvfit_take_get_param(&v, take, MVFIT_TAKE_PARAM_MAX_ITER), MVFIT_OK);
  assert_true(v == 7);
  expect_error(mvfit_take_set_param(take, MVFIT_TAKE_PARAM_MAX_ITER, 2.5), MVFIT_EINVAL, "integer");
  expect_error(mvfit_take_set_param(take, MVFIT_TAKE_PARAM_KEYPOINTS, 0), MVFIT_EINVAL, "outside");
  expect_error(mvfit_take_set_param(take, MVFIT_TAKE_PARAM_TOL, NAN), MVFIT_EINVAL, "outside");
  expect_error(mvfit_take_set_param(take, 99, 1), MVFIT_EINVAL, "unknown take parameter 99");
  expect_error(mvfit_take_set_param(NULL, MVFIT_TAKE_PARAM_TOL, 1e-3), MVFIT_EINVAL, "take");
  assert_int_equal(mvfit_take_param_bounds(&lo, &hi, MVFIT_TAKE_PARAM_SHAPE_BOUND), MVFIT_OK);
  assert_true(lo == 0 && hi == 10);
  expect_error(mvfit_take_param_bounds(&lo, &hi, -1), MVFIT_EINVAL, "unknown");
  assert_int_equal(mvfit_take_get_param(&v, take, MVFIT_TAKE_PARAM_LEARN_OFFSETS), MVFIT_OK);
  assert_true(v == 0); /* off by default */
  assert_int_equal(mvfit_take_set_param(take, MVFIT_TAKE_PARAM_LEARN_OFFSETS, 1), MVFIT_OK);
  assert_int_equal(mvfit_take_get_param(&v, take, MVFIT_TAKE_PARAM_LEARN_OFFSETS), MVFIT_OK);
  assert_true(v == 1);
  expect_error(mvfit_take_set_param(take, MVFIT_TAKE_PARAM_LEARN_OFFSETS, 2), MVFIT_EINVAL, "outside");
  expect_error(mvfit_take_set_param(take, MVFIT_TAKE_PARAM_OFFSET_SIGMA_MM, 0), MVFIT_EINVAL, "outside");
  assert_int_equal(mvfit_take_set_param(take, MVFIT_TAKE_PARAM_OFFSET_BOUND_MM, 30), MVFIT_OK);
  assert_int_equal(mvfit_take_get_param(&v, take, MVFIT_TAKE_PARAM_OFFSET_SIGMA_MM), MVFIT_OK);
  assert_true(v == 5);
  /* Cuts (test_take's test_cut measures what they do): on by default, 0 turns them off. */
  assert_int_equal(mvfit_take_get_param(&v, take, MVFIT_TAKE_PARAM_CUT_SPEED), MVFIT_OK);
  assert_true(v == 12);
  assert_int_equal(mvfit_take_get_param(&v, take, MVFIT_TAKE_PARAM_CUT_TURN), MVFIT_OK);
  assert_true(v == 25);
  assert_int_equal(mvfit_take_set_param(take, MVFIT_TAKE_PARAM_CUT_SPEED, 0), MVFIT_OK);
  expect_error(mvfit_take_set_param(take, MVFIT_TAKE_PARAM_CUT_TURN, -1), MVFIT_EINVAL, "outside");
  expect_error(mvfit_take_set_param(take, MVFIT_TAKE_PARAM_CUT_TURN, INFINITY), MVFIT_EINVAL, "outside");
  /* Which term carries the data (test_take's test_detections_carry_the_data measures it). */
  assert_int_equal(mvfit_take_get_param(&v, take, MVFIT_TAKE_PARAM_KEYPOINTS_WITH_2D), MVFIT_OK);
  assert_true(v == 0.3);
  assert_int_equal(mvfit_take_get_param(&v, take, MVFIT_TAKE_PARAM_REPROJECTION), MVFIT_OK);
  assert_true(v == 3);
  assert_int_equal(mvfit_take_param_bounds(&lo, &hi, MVFIT_TAKE_PARAM_KEYPOINTS_WITH_2D), MVFIT_OK);
  assert_true(lo == 0 && hi == 1);
  assert_int_equal(mvfit_take_set_param(take, MVFIT_TAKE_PARAM_KEYPOINTS_WITH_2D, 1), MVFIT_OK);
  expect_error(mvfit_take_set_param(take, MVFIT_TAKE_PARAM_KEYPOINTS_WITH_2D, 1.5), MVFIT_EINVAL, "outside");
  expect_error(mvfit_take_set_param(take, MVFIT_TAKE_PARAM_KEYPOINTS_WITH_2D, NAN), MVFIT_EINVAL, "outside");

  /* BODY_25's offsets as docs/layouts.md gives them (nothing learned yet):
   * the nose is a landmark (NaN), the hips 5 cm up and 1 cm back in the
   * pelvis's frame, the shoulders 2.5 cm up and 0.5 cm back in the collars'. */
  size_t rows = 0;
  double offs[K * 3];
  assert_int_equal(mvfit_take_keypoint_offsets(NULL, 0, &rows, take), MVFIT_OK);
  assert_int_equal(rows, K);
  assert_int_equal(mvfit_take_keypoint_offsets(offs, K, &rows, take), MVFIT_OK);
  assert_true(isnan(offs[0]) && isnan(offs[1]) && isnan(offs[2]));
  assert_true(fabs(offs[3 * 12 + 1] - 0.05) < 1e-12 && fabs(offs[3 * 12 + 2] + 0.01) < 1e-12); /* LHip */
  assert_true(fabs(offs[3 * 9 + 1] - 0.05) < 1e-12);                                            /* RHip */
  assert_true(fabs(offs[3 * 5 + 1] - 0.025) < 1e-12 && fabs(offs[3 * 5 + 2] + 0.005) < 1e-12); /* LShoulder */
  expect_error(mvfit_take_keypoint_offsets(offs, K - 1, &rows, take), MVFIT_EBUFSIZE, "capacity");
  expect_error(mvfit_take_keypoint_offsets(NULL, 0, NULL, take), MVFIT_EINVAL, "count query");
  expect_error(mvfit_take_keypoint_offsets(NULL, K, &rows, take), MVFIT_EINVAL, "NULL");
  expect_error(mvfit_take_keypoint_offsets(offs, K, &rows, NULL), MVFIT_EINVAL, "take");

  double kp2d[V * K * 3] = {0};
  expect_error(mvfit_take_add_frame(take, NULL, kp2d, V, K), MVFIT_EINVAL, "without a rig");
  expect_error(mvfit_take_refine(NULL, take, 0, 1), MVFIT_EINVAL, "outside the held frames");
  assert_int_equal(mvfit_take_add_frame(take, NULL, NULL, 0, 0), MVFIT_OK);
  expect_error(mvfit_take_refine(NULL, take, 0, 1), MVFIT_ENODATA, "no frame");
  expect_error(mvfit_take_refine(NULL, take, 0, 0), MVFIT_EINVAL, "count");
  mvfit_take_summary bad;
  bad.version = 9;
  expect_error(mvfit_take_refine(&bad, take, 0, 1), MVFIT_EVERSION, "version 9");
  mvfit_take_free(take);
  mvfit_take_free(NULL);

  assert_int_equal(mvfit_take_new(&take, s.fitter, s.rig, NULL), MVFIT_OK);
  expect_error(mvfit_take_add_frame(take, NULL, kp2d, V - 1, K), MVFIT_EINVAL, "num_views 3");
  expect_error(mvfit_take_add_frame(take, NULL, kp2d, V, K - 1), MVFIT_EINVAL, "num_keypoints 24");
  mvfit_take_free(take);
  destroy(&s);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_refine_take),
      cmocka_unit_test(test_params_and_errors),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
