/* Fitting hands through the C API: a human-shaped SMPL-H (make_hands.py: the
 * default body with 30 finger joints and fingertip vertices) posed with bent
 * fingers, its BODY_25_HANDS_FACE keypoints projected into 4 cameras with
 * 1.5 px Gaussian noise, fitted with that layout and with BODY_25 alone. The
 * body keypoints must come out as with BODY_25 (the hand stage holds the body),
 * the finger keypoints near the triangulation's own error; on the 24-joint
 * default body the same layout fits with the hands unattached.
 * argv[1]: the folder of make_hands.py's smplh_hands.npz. */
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
#define fail_scene fail_msg
#include "hands_scene.h"

enum { K = 137, KB = 25, VIEWS = 4, NJ = 52 };
static const char *g_dir;
static uint64_t g_rng = 15;

static mvfit_layout *layout(const char *name) {
  mvfit_layout *l = NULL;
  assert_int_equal(mvfit_layout_builtin(&l, name), MVFIT_OK);
  return l;
}

static void fit(double *out, double *targets, mvfit_fitter *f, const mvfit_rig *rig, const double *obs, size_t k) {
  mvfit_fit_result *r = NULL;
  int rc = mvfit_fitter_fit_2d(&r, f, rig, obs, VIEWS, k);
  if (rc != MVFIT_OK) fail_msg("fit: %s", mvfit_error_last()->message);
  assert_int_equal(mvfit_fit_result_keypoints(r, out, 3 * k, NULL), MVFIT_OK);
  if (targets) assert_int_equal(mvfit_fit_result_targets(r, targets, NULL, k, NULL), MVFIT_OK);
  mvfit_fit_result_free(r);
}

static void test_fingers_fitted_body_unchanged(void **state) {
  (void)state;
  char path[4096];
  snprintf(path, sizeof path, "%s/smplh_hands.npz", g_dir);
  mvfit_model *m = NULL;
  if (mvfit_model_load(&m, path) != MVFIT_OK) fail_msg("%s", mvfit_error_last()->message);
  assert_int_equal(mvfit_model_num_joints(m), NJ);
  mvfit_rig *rig = ring_rig(VIEWS, 3.0, 1.4, 1200.0, 0.4);
  mvfit_layout *whole = layout("BODY_25_HANDS_FACE"), *body = layout("BODY_25");
  mvfit_fitter *fw = NULL, *fb = NULL;
  assert_int_equal(mvfit_fitter_new(&fw, m, NULL), MVFIT_OK);
  assert_int_equal(mvfit_fitter_new(&fb, m, NULL), MVFIT_OK);
  assert_int_equal(mvfit_fitter_set_layout(fw, whole), MVFIT_OK);
  assert_int_equal(mvfit_fitter_set_layout(fb, body), MVFIT_OK);
  static double pose[3 * NJ], truth[3 * K], obs[VIEWS * K * 3], obs_b[VIEWS * KB * 3];
  static double got[3 * K], tri[3 * K], got_b[3 * KB];
  const double trans[3] = {0.1, 0.95, -0.1}, betas[2] = {0.5, -0.3};
  double worst_finger = 0, worst_ratio = 0, worst_body = 0;
  for (int frame = 0; frame < 4; ++frame) {
    scene_pose(pose, NJ, 0.15 + 0.15 * frame, 0.4 * frame - 0.6, 0.0);
    assert_int_equal(mvfit_layout_keypoints(truth, K, NULL, whole, m, betas, 2, pose, trans), MVFIT_OK);
    scene_observe(obs, rig, VIEWS, truth, K, 1.5, &g_rng);
    for (int v = 0; v < VIEWS; ++v) memcpy(obs_b + (size_t)v * KB * 3, obs + (size_t)v * K * 3, sizeof(double) * KB * 3);
    assert_int_equal(mvfit_fitter_reset(fw), MVFIT_OK);
    assert_int_equal(mvfit_fitter_reset(fb), MVFIT_OK);
    fit(got, tri, fw, rig, obs, K);
    fit(got_b, NULL, fb, rig, obs_b, KB);
    /* fingers: the hand points past the roots (25: left root, 46: right root) */
    const double finger = scene_finger_error(got, truth), noise3d = scene_finger_error(tri, truth);
    const double body_w = scene_error(got, truth, 0, KB), body_b = scene_error(got_b, truth, 0, KB);
    printf("frame %d: fingers %.2f mm (triangulated %.2f mm), body %.3f mm with hands, %.3f mm without\n",
           frame, 1e3 * finger, 1e3 * noise3d, 1e3 * body_w, 1e3 * body_b);
    if (finger > worst_finger) worst_finger = finger;
    if (finger / noise3d > worst_ratio) worst_ratio = finger / noise3d;
    if (fabs(body_w - body_b) > worst_body) worst_body = fabs(body_w - body_b);
    assert_true(isnan(got[3 * (K - 1)])); /* the face: no landmarks on this model */
  }
  printf("worst: fingers %.2f mm, %.2f x the triangulation's error; body change %.4f mm\n", 1e3 * worst_finger,
         worst_ratio, 1e3 * worst_body);
  /* The body stages see the same keypoints either way, and the hand stage holds
   * the body: equal to rounding (0.0000 mm achieved). Fingers: 3.2 mm and 0.91 x
   * the triangulation's error achieved; the bounds leave ~40 % / ~30 % for other
   * platforms' rounding and Ipopt paths (the target is 1.5 x). A hand
   * stage that did not run would leave the fingers at the prior's curl, cm off. */
  assert_true(worst_body < 1e-5);
  assert_true(worst_ratio < 1.2);
  assert_true(worst_finger < 0.0045);
  mvfit_fitter_free(fw);
  mvfit_fitter_free(fb);
  mvfit_layout_free(whole);
  mvfit_layout_free(body);
  mvfit_rig_free(rig);
  mvfit_model_free(m);
}

/* The 24-joint default body with the whole-body layout: fingers and face
 * unattached, the fit runs on the body as with BODY_25. */
static void test_default_body_ignores_hands(void **state) {
  (void)state;
  mvfit_model *m = NULL;
  assert_int_equal(mvfit_model_new_default(&m), MVFIT_OK);
  mvfit_rig *rig = ring_rig(VIEWS, 3.0, 1.4, 1200.0, 0.4);
  mvfit_layout *whole = layout("BODY_25_HANDS_FACE");
  mvfit_fitter *f = NULL;
  assert_int_equal(mvfit_fitter_new(&f, m, NULL), MVFIT_OK);
  assert_int_equal(mvfit_fitter_set_layout(f, whole), MVFIT_OK);
  static double pose[3 * 24], truth[3 * K], obs[VIEWS * K * 3], got[3 * K];
  const double trans[3] = {0.0, 0.95, 0.0};
  scene_pose(pose, 24, 0.0, 0.3, 0.0);
  assert_int_equal(mvfit_layout_keypoints(truth, K, NULL, whole, m, NULL, 0, pose, trans), MVFIT_OK);
  for (int k = 26; k < K; ++k)
    if (k != 46) assert_true(isnan(truth[3 * k])); /* only the roots (the wrists) attach */
  scene_observe(obs, rig, VIEWS, truth, K, 1.5, &g_rng);
  fit(got, NULL, f, rig, obs, K);
  const double body = scene_error(got, truth, 0, KB);
  printf("default body, whole-body layout: body %.2f mm\n", 1e3 * body);
  assert_true(body < 0.015); /* noise-free shape and pose space: a few mm */
  mvfit_fitter_free(f);
  mvfit_layout_free(whole);
  mvfit_rig_free(rig);
  mvfit_model_free(m);
}

int main(int argc, char **argv) {
  if (argc < 2) {
    fprintf(stderr, "usage: %s MODELS_DIR\n", argv[0]);
    return 2;
  }
  g_dir = argv[1];
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_fingers_fitted_body_unchanged),
      cmocka_unit_test(test_default_body_ignores_hands),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
