/* Models of other skeletons through the C API, black-box: synthetic files with
 * the structure of the official SMPL-H (52 joints) and SMPL-X (55 joints,
 * 300 + 100 shape/expression columns, hand PCA, landmark embedding, object and
 * string members) .npz files load; joint counts, names and parents are queried;
 * forward matches numpy's LBS (make_models.py) to 1e-9 m; a malformed tree of
 * 52 joints is a clear MVFIT_ETREE / MVFIT_ESHAPE; a 3D fit of a posed SMPL-H
 * body's 52 joints recovers them. argv[1]: the files of make_models.py. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include <mvfit/mvfit.h>

#include "common/capi_test.h"

static const char *g_dir;

static const char *in_dir(const char *name) { return fixture_path(g_dir, name); }

static mvfit_model *load(const char *file) { return fixture_model(g_dir, file); }

/* n doubles of a numpy savetxt file. */
static void numbers(const char *file, double *out, int n) {
  FILE *f = fopen(in_dir(file), "r");
  if (!f) fail_msg("cannot open %s", file);
  for (int i = 0; i < n; ++i)
    if (fscanf(f, "%lf", &out[i]) != 1) fail_msg("%s: value %d missing", file, i);
  fclose(f);
}

static void expect_name(const mvfit_model *m, int32_t j, const char *want) {
  const char *n = NULL;
  assert_int_equal(mvfit_model_joint_name(m, j, &n), MVFIT_OK);
  assert_string_equal(n, want);
  int32_t back = -1;
  assert_int_equal(mvfit_model_joint_find(m, want, &back), MVFIT_OK);
  assert_int_equal(back, j);
}

/* Forward of the reference pose and shape against numpy's joints. */
static void expect_forward(const mvfit_model *m, const char *name, int nj, int nb) {
  double *pose = malloc(sizeof(double) * 3 * nj), *betas = malloc(sizeof(double) * nb);
  double *want = malloc(sizeof(double) * 3 * nj), *got = malloc(sizeof(double) * 3 * nj);
  char f[64];
  snprintf(f, sizeof f, "%s.pose.txt", name);
  numbers(f, pose, 3 * nj);
  snprintf(f, sizeof f, "%s.betas.txt", name);
  numbers(f, betas, nb);
  snprintf(f, sizeof f, "%s.joints.txt", name);
  numbers(f, want, 3 * nj);
  assert_int_equal(mvfit_model_forward(m, betas, nb, pose, NULL, NULL, 0, got, 3 * (size_t)nj), MVFIT_OK);
  double worst = 0;
  for (int i = 0; i < 3 * nj; ++i) worst = fmax(worst, fabs(got[i] - want[i]));
  printf("%s: forward joints within %.2e m of numpy's LBS\n", name, worst);
  assert_true(worst < 1e-9); /* the same arithmetic in another order: ~1e-15 */
  /* A buffer for 24 joints is too small for this model. */
  assert_int_equal(mvfit_model_forward(m, betas, nb, pose, NULL, NULL, 0, got, 72), MVFIT_EBUFSIZE);
  free(pose);
  free(betas);
  free(want);
  free(got);
}

static void test_smplh(void **state) {
  (void)state;
  mvfit_model *m = load("smplh.npz");
  assert_int_equal(mvfit_model_num_joints(m), 52);
  assert_int_equal(mvfit_model_num_betas(m), 16);
  mvfit_model_info info;
  memset(&info, 0, sizeof info);
  info.version = MVFIT_MODEL_INFO_VERSION;
  assert_int_equal(mvfit_model_get_info(m, &info), MVFIT_OK);
  assert_int_equal(info.num_pose_params, 156);
  expect_name(m, 0, "pelvis");
  expect_name(m, 21, "right_wrist");
  expect_name(m, 22, "left_index1");
  expect_name(m, 36, "left_thumb3");
  expect_name(m, 37, "right_index1");
  expect_name(m, 51, "right_thumb3");
  int32_t parents[52];
  size_t n = 0;
  assert_int_equal(mvfit_model_joint_parents(NULL, 0, &n, m), MVFIT_OK);
  assert_int_equal(n, 52);
  assert_int_equal(mvfit_model_joint_parents(parents, 51, &n, m), MVFIT_EBUFSIZE);
  assert_int_equal(mvfit_model_joint_parents(parents, 52, &n, m), MVFIT_OK);
  assert_int_equal(parents[0], -1);
  assert_int_equal(parents[22], 20); /* left index1 on the left wrist */
  assert_int_equal(parents[24], 23);
  assert_int_equal(parents[37], 21);
  expect_forward(m, "smplh", 52, 16);
  mvfit_model_free(m);
}

static void test_smplx(void **state) {
  (void)state;
  mvfit_model *m = load("smplx.npz");
  assert_int_equal(mvfit_model_num_joints(m), 55);
  assert_int_equal(mvfit_model_num_betas(m), 300); /* the 100 expression columns are not shape */
  expect_name(m, 22, "jaw");
  expect_name(m, 23, "left_eye_smplhf");
  expect_name(m, 24, "right_eye_smplhf");
  expect_name(m, 25, "left_index1");
  expect_name(m, 54, "right_thumb3");
  expect_forward(m, "smplx", 55, 300);
  mvfit_model_free(m);
  m = load("smplx10.npz"); /* SMPL-X v1.0: 10 shape + 10 expression columns */
  assert_int_equal(mvfit_model_num_betas(m), 10);
  mvfit_model_free(m);
}

static void expect_load_error(const char *file, int code, const char *needle) {
  mvfit_model *m = (mvfit_model *)&code;
  int rc = mvfit_model_load(&m, in_dir(file));
  const mvfit_error *e = mvfit_error_last();
  if (rc != code || !strstr(e->message, needle))
    fail_msg("%s: got %s '%s', expected %s with '%s'", file, mvfit_error_code_name(rc), e->message,
             mvfit_error_code_name(code), needle);
  assert_null(m);
}

static void test_bad_trees(void **state) {
  (void)state;
  expect_load_error("tree_second_root.npz", MVFIT_ETREE, "joint 30 is a second root");
  expect_load_error("tree_cycle.npz", MVFIT_ETREE, "is on a cycle");
  expect_load_error("tree_self.npz", MVFIT_ETREE, "joint 40 is its own parent");
  expect_load_error("tree_range.npz", MVFIT_ETREE, "joint 51 has out-of-range parent 52 (valid: 0..51)");
  expect_load_error("tree_short.npz", MVFIT_ESHAPE,
                    "'J_regressor' must have shape (J, N) = (51, 300) (J from kintree_table), got (52, 300)");
}

static void test_fit_smplh_joints(void **state) {
  (void)state;
  mvfit_model *m = load("smplh.npz");
  double pose[156] = {0}, trans[3] = {0.1, 0.05, -0.2}, betas[16] = {0}, truth[156], fitted[156];
  /* A pose within the default limits: bent elbows and knees, curled fingers. */
  pose[3 * 4] = 0.4;
  pose[3 * 5] = 0.3;
  pose[3 * 18 + 1] = -0.6;
  pose[3 * 19 + 1] = 0.6;
  for (int j = 22; j < 52; ++j) pose[3 * j + 2] = (j < 37 ? 0.3 : -0.3);
  betas[0] = 0.5;
  assert_int_equal(mvfit_model_forward(m, betas, 16, pose, trans, NULL, 0, truth, 156), MVFIT_OK);
  mvfit_fitter *f = NULL;
  assert_int_equal(mvfit_fitter_new(&f, m, NULL), MVFIT_OK);
  size_t k = 0;
  assert_int_equal(mvfit_fitter_num_keypoints(&k, f), MVFIT_OK);
  assert_int_equal(k, 52); /* the default layout: the model's own joints */
  mvfit_fit_result *r = NULL;
  int rc = mvfit_fitter_fit_3d(&r, f, truth, NULL, 52);
  if (rc != MVFIT_OK) fail_msg("fit: %s", mvfit_error_last()->message);
  assert_int_equal(mvfit_fit_result_joints(r, fitted, 156), MVFIT_OK);
  assert_int_equal(mvfit_fit_result_joints(r, fitted, 72), MVFIT_EBUFSIZE);
  double body = 0, hands = 0;
  for (int j = 0; j < 52; ++j) {
    double d = 0;
    for (int c = 0; c < 3; ++c) d += (fitted[3 * j + c] - truth[3 * j + c]) * (fitted[3 * j + c] - truth[3 * j + c]);
    if (j < 22) body += sqrt(d) / 22;
    else hands += sqrt(d) / 30;
  }
  printf("3D fit of SMPL-H's 52 joints: body %.2f mm, hands %.2f mm\n", 1e3 * body, 1e3 * hands);
  assert_true(body < 0.002 && hands < 0.002); /* 0.6 mm achieved: the solver tolerance and the prior */
  size_t np = 0;
  double fp[156];
  assert_int_equal(mvfit_fit_result_pose(fp, 52, &np, r), MVFIT_OK);
  assert_int_equal(np, 52);
  assert_int_equal(mvfit_fit_result_params(r, NULL, 0, NULL, fp, NULL), MVFIT_EBUFSIZE); /* 72 values only */
  {
    /* The message names the function once and says what to call instead (no C++ lambda names). */
    const char* msg = mvfit_error_last()->message;
    assert_non_null(strstr(msg, "mvfit_fit_result_params: the model's pose has 156 values"));
    assert_non_null(strstr(msg, "use mvfit_fit_result_pose"));
    assert_null(strstr(msg, "operator"));
  }
  mvfit_fit_result_free(r);
  mvfit_fitter_free(f);
  mvfit_model_free(m);
}

int main(int argc, char **argv) {
  if (argc < 2) {
    fprintf(stderr, "usage: %s MODELS_DIR\n", argv[0]);
    return 2;
  }
  g_dir = argv[1];
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_smplh),
      cmocka_unit_test(test_smplx),
      cmocka_unit_test(test_bad_trees),
      cmocka_unit_test(test_fit_smplh_joints),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
