/* Fitting the jaw and the expression through the C API: make_hands.py's
 * SMPL-X-like body with a face (--smplx --face: 70 face landmarks, the lower
 * face skinned to the jaw, 10 expression directions in shapedirs' SMPL-X
 * columns) posed with an open jaw and a known expression, its
 * BODY_25_HANDS_FACE keypoints projected into 4 cameras with 1.5 px Gaussian
 * noise and fitted. Checked: the jaw and the expression come back, the face
 * keypoints are near the triangulation's own error, the body is the BODY_25 fit's
 * (the face stage holds it), and with the face stage off the face is worse.
 * argv[1]: the folder of make_hands.py's smplx_face.npz. */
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

enum { K = 137, KB = 25, KF0 = 67, VIEWS = 4, NJ = 55, NE = 10, JAW = 22 };
static const char *g_dir;
static uint64_t g_rng = 1515;

static mvfit_layout *layout(const char *name) {
  mvfit_layout *l = NULL;
  assert_int_equal(mvfit_layout_builtin(&l, name), MVFIT_OK);
  return l;
}

/* The truth: the layout's keypoints (body and hands do not depend on the
 * expression here), the face rows from the expression-shaped mesh. */
static void truth_keypoints(double *truth, const mvfit_model *m, const mvfit_layout *whole, const double *betas,
                            const double *expr, const double *pose, const double *trans) {
  static double verts[3 * 20000];
  assert_int_equal(mvfit_layout_keypoints(truth, K, NULL, whole, m, betas, 2, pose, trans), MVFIT_OK);
  if (scene_face_truth(truth, KF0, verts, 20000, m, betas, 2, expr, NE, pose, trans) != 0)
    fail_msg("face truth: %s", mvfit_error_last()->message);
}

typedef struct {
  double kp[3 * K], tri[3 * K], pose[3 * NJ], expr[NE];
  size_t ne;
} Fit;

static void read_result(Fit *o, const mvfit_fit_result *r, size_t k) {
  assert_int_equal(mvfit_fit_result_keypoints(r, o->kp, 3 * k, NULL), MVFIT_OK);
  assert_int_equal(mvfit_fit_result_targets(r, o->tri, NULL, k, NULL), MVFIT_OK);
  size_t nj = 0;
  assert_int_equal(mvfit_fit_result_pose(o->pose, NJ, &nj, r), MVFIT_OK);
  assert_int_equal(mvfit_fit_result_expression(NULL, 0, &o->ne, r), MVFIT_OK);
  assert_true(o->ne <= NE);
  assert_int_equal(mvfit_fit_result_expression(o->expr, NE, &o->ne, r), MVFIT_OK);
}

/* take: NULL, or a take the result (and obs) is added to. */
static void fit(Fit *o, mvfit_fitter *f, const mvfit_rig *rig, const double *obs, size_t k, mvfit_take *take) {
  mvfit_fit_result *r = NULL;
  if (mvfit_fitter_fit_2d(&r, f, rig, obs, VIEWS, k) != MVFIT_OK) fail_msg("fit: %s", mvfit_error_last()->message);
  read_result(o, r, k);
  if (take) assert_int_equal(mvfit_take_add_frame(take, r, obs, VIEWS, k), MVFIT_OK);
  mvfit_fit_result_free(r);
}

/* One run of 4 frames at sigma px of detector noise on make_hands.py's model
 * `file` (smplx_face.npz: face vertices; smplx_face_official.npz: SMPL-X's
 * triangle embedding). */
static void run(double sigma, const char *file, double expr_noisy) {
  char path[4096];
  snprintf(path, sizeof path, "%s/%s", g_dir, file);
  mvfit_model *m = NULL;
  if (mvfit_model_load(&m, path) != MVFIT_OK) fail_msg("%s", mvfit_error_last()->message);
  size_t ne = 0;
  assert_int_equal(mvfit_model_num_expression(&ne, m), MVFIT_OK);
  assert_int_equal(ne, NE);
  assert_int_equal(mvfit_model_num_betas(m), 10); /* the expression columns are not shape */
  mvfit_rig *rig = ring_rig(VIEWS, 3.0, 1.4, 1200.0, 0.4);
  mvfit_layout *whole = layout("BODY_25_HANDS_FACE"), *body = layout("BODY_25");
  mvfit_fitter *fw = NULL, *fb = NULL, *fo = NULL;
  assert_int_equal(mvfit_fitter_new(&fw, m, NULL), MVFIT_OK);
  assert_int_equal(mvfit_fitter_new(&fb, m, NULL), MVFIT_OK);
  assert_int_equal(mvfit_fitter_new(&fo, m, NULL), MVFIT_OK);
  assert_int_equal(mvfit_fitter_set_layout(fw, whole), MVFIT_OK);
  assert_int_equal(mvfit_fitter_set_layout(fb, body), MVFIT_OK);
  assert_int_equal(mvfit_fitter_set_layout(fo, whole), MVFIT_OK);
  assert_int_equal(mvfit_fitter_set_param(fo, MVFIT_PARAM_FACE, 0), MVFIT_OK);
  double v = 0;
  assert_int_equal(mvfit_fitter_get_param(&v, fw, MVFIT_PARAM_FACE_EXPRESSIONS), MVFIT_OK);
  assert_true(v == 10.0);
  static double pose[3 * NJ], truth[3 * K], obs[VIEWS * K * 3], obs_b[VIEWS * KB * 3];
  static Fit w, b, off, per_frame[4];
  mvfit_take *take = NULL;
  assert_int_equal(mvfit_take_new(&take, fw, rig, NULL), MVFIT_OK);
  const double trans[3] = {0.1, 0.95, -0.1}, betas[2] = {0.5, -0.3};
  double worst_jaw = 0, worst_expr = 0, worst_ratio = 0, worst_body = 0, face_on = 0, face_off = 0;
  for (int frame = 0; frame < 4; ++frame) {
    memset(pose, 0, sizeof pose);
    scene_pose(pose, 22, 0.0, 0.4 * frame - 0.6, 0.5 * frame);
    pose[3 * JAW] = 0.08 + 0.07 * frame; /* the mouth opening, 0.08 .. 0.29 rad */
    pose[3 * JAW + 1] = 0.03 * (frame - 1.5);
    double expr[NE];
    for (int e = 0; e < NE; ++e) expr[e] = 0.9 * sin(1.7 * e + frame); /* within the prior's 1 sigma */
    truth_keypoints(truth, m, whole, betas, expr, pose, trans);
    scene_observe(obs, rig, VIEWS, truth, K, sigma, &g_rng);
    for (int vw = 0; vw < VIEWS; ++vw) memcpy(obs_b + (size_t)vw * KB * 3, obs + (size_t)vw * K * 3, sizeof(double) * KB * 3);
    assert_int_equal(mvfit_fitter_reset(fw), MVFIT_OK);
    assert_int_equal(mvfit_fitter_reset(fb), MVFIT_OK);
    assert_int_equal(mvfit_fitter_reset(fo), MVFIT_OK);
    fit(&w, fw, rig, obs, K, take);
    fit(&b, fb, rig, obs_b, KB, NULL);
    fit(&off, fo, rig, obs, K, NULL);
    per_frame[frame] = w;
    assert_int_equal(w.ne, NE);
    double jaw = 0, ex = 0;
    for (int c = 0; c < 3; ++c) jaw += pow(w.pose[3 * JAW + c] - pose[3 * JAW + c], 2);
    jaw = sqrt(jaw);
    for (int e = 0; e < NE; ++e) ex = fmax(ex, fabs(w.expr[e] - expr[e]));
    for (int e = 0; e < NE; ++e) assert_true(off.expr[e] == 0.0); /* not fitted: the neutral face */
    const double fe = scene_error(w.kp, truth, KF0, K), noise3d = scene_error(w.tri, truth, KF0, K);
    const double fo_err = scene_error(off.kp, truth, KF0, K);
    const double body_w = scene_error(w.kp, truth, 0, KB), body_b = scene_error(b.kp, truth, 0, KB);
    printf("frame %d: jaw %.4f rad off (true %.2f), expression max %.3f off; face %.2f mm (triangulated %.2f, "
           "face stage off %.2f); body %.4f mm with face, %.4f mm without\n",
           frame, jaw, pose[3 * JAW], ex, 1e3 * fe, 1e3 * noise3d, 1e3 * fo_err, 1e3 * body_w, 1e3 * body_b);
    worst_jaw = fmax(worst_jaw, jaw);
    worst_expr = fmax(worst_expr, ex);
    worst_ratio = fmax(worst_ratio, fe / noise3d);
    worst_body = fmax(worst_body, fabs(body_w - body_b));
    face_on += fe / 4, face_off += fo_err / 4;
  }
  printf("%.1f px, worst: jaw %.4f rad, expression %.3f, face %.2f x the triangulation's error (noise-free: none), "
         "body change %.5f mm; face mean %.2f mm on, %.2f mm off\n", sigma, worst_jaw, worst_expr,
         sigma > 0 ? worst_ratio : NAN, 1e3 * worst_body, 1e3 * face_on, 1e3 * face_off);
  /* Bounds (achieved figures in the printout; docs/fitting.md, "Face"): the body
   * stages see the same keypoints with or without the face and the face stage
   * holds the body, so the body is the BODY_25 fit's to rounding (0.00000 mm).
   * Noise-free (achieved: jaw 0.016 rad, expression 0.046, the prior's pull)
   * the parameters come back; at 1.5 px (0.054 rad, 0.54: the head's
   * orientation comes from the body's five head points, ~3 degrees at this
   * noise, and the jaw and expression absorb it) less well, while the face
   * keypoints are at 0.47 x the triangulation's error (the target:
   * 1.5 x). Margins ~30 % for other platforms' rounding and solver paths. */
  assert_true(worst_body < 1e-4);
  assert_true(worst_ratio < (sigma > 0 ? 0.7 : 1e30)); /* noise-free: no triangulation error to compare with */
  assert_true(worst_jaw < (sigma > 0 ? 0.12 : 0.025));       /* rad */
  assert_true(worst_expr < (sigma > 0 ? expr_noisy : 0.07)); /* unit-variance coefficients */
  assert_true(face_on < (sigma > 0 ? 0.4 : 0.06) * face_off); /* the neutral face is ~5 mm off */

  /* The take refinement (the CLI's default) keeps each frame's face: the jaw
   * and the expression exactly as the per-frame face stage left them (the
   * refinement has no expression, so the face keypoints stay out of it), and
   * the reported face keypoints are those of the expression-shaped mesh. */
  assert_int_equal(mvfit_take_refine(NULL, take, 0, 4), MVFIT_OK);
  double worst_consistency = 0;
  for (int frame = 0; frame < 4; ++frame) {
    mvfit_fit_result *r = NULL;
    assert_int_equal(mvfit_take_result(&r, take, (size_t)frame), MVFIT_OK);
    static Fit t;
    read_result(&t, r, K);
    double tb[10], tt[3], own[3 * K];
    size_t nb = 0;
    assert_int_equal(mvfit_fit_result_params(r, tb, 10, &nb, NULL, tt), MVFIT_OK);
    mvfit_fit_result_free(r);
    assert_int_equal(t.ne, NE);
    for (int e = 0; e < NE; ++e) assert_true(t.expr[e] == per_frame[frame].expr[e]);
    for (int c = 0; c < 3; ++c) assert_true(t.pose[3 * JAW + c] == per_frame[frame].pose[3 * JAW + c]);
    static double verts[3 * 20000];
    assert_int_equal(mvfit_layout_keypoints(own, K, NULL, whole, m, tb, nb, t.pose, tt), MVFIT_OK);
    assert_int_equal(scene_face_truth(own, KF0, verts, 20000, m, tb, nb, t.expr, NE, t.pose, tt), 0);
    worst_consistency = fmax(worst_consistency, scene_error(t.kp, own, KF0, K));
  }
  printf("take: jaw and expression kept; face keypoints vs the expression mesh of the refined parameters %.2g m\n",
         worst_consistency);
  assert_true(worst_consistency < 1e-9);
  mvfit_take_free(take);
  mvfit_fitter_free(fw);
  mvfit_fitter_free(fb);
  mvfit_fitter_free(fo);
  mvfit_layout_free(whole);
  mvfit_layout_free(body);
  mvfit_rig_free(rig);
  mvfit_model_free(m);
}

static void test_jaw_and_expression(void **state) {
  (void)state;
  run(0.0, "smplx_face.npz", 0.7);
  run(1.5, "smplx_face.npz", 0.7);
}

/* The same fit on SMPL-X's own face embedding (lmk_faces_idx, lmk_bary_coords,
 * the dynamic contour's frontal row): the face stage runs on triangle landmarks,
 * 68 points (no pupils). Achieved at 1.5 px: jaw 0.074 rad, expression 0.78 (the
 * noise's draw on other points than the vertex face's), face 0.46 x the
 * triangulation; noise-free as the vertex face (0.017 rad, 0.065). */
static void test_official_embedding_fit(void **state) {
  (void)state;
  run(0.0, "smplx_face_official.npz", 0.0);
  run(1.5, "smplx_face_official.npz", 1.0);
}

/* The embedding as read: face_0..face_67 and no pupils; at rest each landmark
 * is numpy's sum of weights times its triangle's vertices (make_hands.py's
 * .landmarks.txt, as smplx's vertices2landmarks), and posed the layout's face
 * keypoints are that sum over the posed mesh. */
static void test_official_embedding_points(void **state) {
  (void)state;
  char path[4096];
  snprintf(path, sizeof path, "%s/smplx_face_official.npz", g_dir);
  mvfit_model *m = NULL;
  if (mvfit_model_load(&m, path) != MVFIT_OK) fail_msg("%s", mvfit_error_last()->message);
  int32_t idx = -1, tri[3];
  double w[3];
  assert_int_equal(mvfit_model_landmark_find(m, "face_68", &idx), MVFIT_ENOTFOUND);
  assert_int_equal(mvfit_model_landmark_find(m, "face_40", &idx), MVFIT_OK);
  assert_int_equal(mvfit_model_landmark_triangle(tri, w, m, (size_t)idx), MVFIT_OK);
  assert_true(fabs(w[0] + w[1] + w[2] - 1.0) < 1e-12 && w[1] > 0 && w[2] > 0);
  int32_t heaviest = -1;
  assert_int_equal(mvfit_model_landmark_vertex(m, idx, &heaviest), MVFIT_OK);
  assert_true(heaviest == tri[w[0] >= w[1] && w[0] >= w[2] ? 0 : w[1] >= w[2] ? 1 : 2]);
  assert_int_equal(mvfit_model_landmark_triangle(NULL, w, m, 0), MVFIT_EINVAL);
  assert_int_equal(mvfit_model_landmark_triangle(tri, w, NULL, 0), MVFIT_EINVAL);
  assert_int_equal(mvfit_model_landmark_triangle(tri, w, m, (size_t)mvfit_model_num_landmarks(m)), MVFIT_EINVAL);
  assert_int_equal(mvfit_model_landmark_find(m, "nose", &idx), MVFIT_OK); /* a vertex landmark */
  assert_int_equal(mvfit_model_landmark_triangle(tri, w, m, (size_t)idx), MVFIT_OK);
  assert_true(tri[0] == tri[1] && tri[1] == tri[2] && w[0] == 1.0 && w[1] == 0.0 && w[2] == 0.0);

  snprintf(path, sizeof path, "%s/smplx_face_official.landmarks.txt", g_dir);
  FILE *f = fopen(path, "r");
  assert_non_null(f);
  static double rest[3 * 68], kp[3 * K], truth[3 * K], pose[3 * NJ], verts[3 * 20000];
  for (int i = 0; i < 3 * 68; ++i) assert_int_equal(fscanf(f, "%lf", &rest[i]), 1);
  fclose(f);
  mvfit_layout *whole = layout("BODY_25_HANDS_FACE");
  const double zero3[3] = {0, 0, 0};
  assert_int_equal(mvfit_layout_keypoints(kp, K, NULL, whole, m, NULL, 0, pose, zero3), MVFIT_OK);
  double worst = 0;
  for (int i = 0; i < 3 * 68; ++i) worst = fmax(worst, fabs(kp[3 * KF0 + i] - rest[i]));
  for (int i = 68; i < 70; ++i) assert_true(isnan(kp[3 * (KF0 + i)])); /* the pupils: unattached */
  printf("official embedding at rest: %.2g m from numpy's landmarks\n", worst);
  assert_true(worst < 1e-12);
  scene_pose_smplx(pose, 0.2, 0.5, 1.0);
  pose[3 * JAW] = 0.2;
  const double betas[2] = {0.5, -0.3}, trans[3] = {0.1, 0.9, -0.2};
  assert_int_equal(mvfit_layout_keypoints(kp, K, NULL, whole, m, betas, 2, pose, trans), MVFIT_OK);
  assert_int_equal(scene_face_truth(truth, KF0, verts, 20000, m, betas, 2, NULL, 0, pose, trans), 0);
  worst = 0;
  for (int i = 0; i < 3 * 68; ++i) worst = fmax(worst, fabs(kp[3 * KF0 + i] - truth[3 * KF0 + i]));
  printf("official embedding posed: %.2g m from the weighted posed triangles\n", worst);
  assert_true(worst < 1e-12);
  mvfit_layout_free(whole);
  mvfit_model_free(m);
}

/* Bad input to the new functions: clear codes, nothing written. */
static void test_expression_calls(void **state) {
  (void)state;
  mvfit_model *m = NULL;
  assert_int_equal(mvfit_model_new_default(&m), MVFIT_OK);
  size_t ne = 7;
  assert_int_equal(mvfit_model_num_expression(&ne, m), MVFIT_OK);
  assert_int_equal(ne, 0); /* the default body has no expressions */
  assert_int_equal(mvfit_model_num_expression(NULL, m), MVFIT_EINVAL);
  assert_int_equal(mvfit_model_num_expression(&ne, NULL), MVFIT_EINVAL);
  const double e[1] = {1.0};
  double j[3 * 24];
  assert_int_equal(mvfit_model_forward_expression(NULL, 0, j, 24, m, NULL, 0, e, 1, NULL, NULL), MVFIT_EINVAL);
  assert_int_equal(mvfit_model_forward_expression(NULL, 0, j, 23, m, NULL, 0, NULL, 0, NULL, NULL), MVFIT_EBUFSIZE);
  assert_int_equal(mvfit_model_forward_expression(NULL, 0, j, 24, m, NULL, 0, NULL, 0, NULL, NULL), MVFIT_OK);
  assert_int_equal(mvfit_fit_result_expression(NULL, 0, &ne, NULL), MVFIT_EINVAL);
  mvfit_model_free(m);
}

int main(int argc, char **argv) {
  if (argc < 2) {
    fprintf(stderr, "usage: %s MODELS_DIR\n", argv[0]);
    return 2;
  }
  g_dir = argv[1];
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_jaw_and_expression),
      cmocka_unit_test(test_official_embedding_points),
      cmocka_unit_test(test_official_embedding_fit),
      cmocka_unit_test(test_expression_calls),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
