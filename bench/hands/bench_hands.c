/* Whole-body fitting: a synthetic capture of a human-shaped SMPL-H
 * (tests/whole_body/make_hands.py) walking through a motion with moving
 * fingers, BODY_25_HANDS_FACE keypoints projected into 4 cameras with
 * Gaussian noise, fitted frame by frame (warm starts, the defaults) with that
 * layout and with BODY_25 alone. Prints per part the mean keypoint error
 * against the truth, the triangulation's own finger error (the detector noise
 * projected into 3D) and the thread CPU time per frame of each fit.
 * On a model with expression directions and face landmarks (make_hands.py
 * --smplx --face) the jaw opens and closes and the expression changes too, and
 * the face is reported as well: its keypoint error, the jaw's and the
 * expression's, and the cost of the face stage (against the same layout fed
 * no face detections).
 * Usage: bench_hands MODEL.npz [FRAMES=300] [SIGMA_PX=1.5] [--md FILE]
 *   --md FILE: also writes the figures as a markdown table (scripts/bench's
 *   "Whole body: hands" block)
 *        bench_hands --export-default OUT.npz
 *   writes the default body (make_hands.py's input) and exits. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <mvfit/mvfit.h>

/* tests/common/capi_test.h's ring of cameras, outside cmocka. */
#define assert_true(c) ((c) ? (void)0 : (fprintf(stderr, "failed: %s\n", #c), exit(1)))
#define assert_int_equal(a, b) assert_true((a) == (b))
#define assert_non_null(p) assert_true((p) != NULL)
#define fail_scene(...) (fprintf(stderr, __VA_ARGS__), fprintf(stderr, "\n"), exit(1))
#define fail_msg fail_scene
#include "common/capi_test.h"
#include "hands_scene.h"

enum { K = 137, KB = 25, KF0 = 67, VIEWS = 4, NE_MAX = 10 };

static double cpu_now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static mvfit_fitter *fitter(const mvfit_model *m, const char *layout) {
  mvfit_layout *l = NULL;
  mvfit_fitter *f = NULL;
  if (mvfit_layout_builtin(&l, layout) || mvfit_fitter_new(&f, m, NULL) || mvfit_fitter_set_layout(f, l))
    fail_scene("%s: %s", layout, mvfit_error_last()->message);
  mvfit_layout_free(l);
  return f;
}

/* The fitter's last result (borrowed). */
static const mvfit_fit_result *mvfit_last(const mvfit_fitter *f) {
  const mvfit_fit_result *r = NULL;
  if (mvfit_fitter_last_result(&r, f) != MVFIT_OK) fail_scene("last result: %s", mvfit_error_last()->message);
  return r;
}

/* One fit; keypoints (and targets) out; returns its thread CPU seconds. */
static double fit(double *kp, double *tri, mvfit_fitter *f, const mvfit_rig *rig, const double *obs, size_t k) {
  mvfit_fit_result *r = NULL;
  const double t0 = cpu_now();
  if (mvfit_fitter_fit_2d(&r, f, rig, obs, VIEWS, k) != MVFIT_OK) fail_scene("fit: %s", mvfit_error_last()->message);
  const double dt = cpu_now() - t0;
  mvfit_fit_result_keypoints(r, kp, 3 * k, NULL);
  if (tri) mvfit_fit_result_targets(r, tri, NULL, k, NULL);
  mvfit_fit_result_free(r);
  return dt;
}

int main(int argc, char **argv) {
  const char *md = NULL, *pos[3] = {NULL, NULL, NULL};
  int npos = 0;
  for (int i = 1; i < argc; ++i) {
    if (!strcmp(argv[i], "--export-default") && i + 1 < argc) {
      mvfit_model *d = NULL;
      if (mvfit_model_new_default(&d) || mvfit_model_save_npz(d, argv[i + 1]))
        fail_scene("--export-default: %s", mvfit_error_last()->message);
      mvfit_model_free(d);
      return 0;
    }
    if (!strcmp(argv[i], "--md") && i + 1 < argc)
      md = argv[++i];
    else if (npos < 3 && argv[i][0] != '-')
      pos[npos++] = argv[i];
    else
      npos = -100;
  }
  if (npos < 1) {
    fprintf(stderr, "usage: %s SMPLH_HANDS.npz [FRAMES] [SIGMA_PX] [--md FILE] | --export-default OUT.npz\n", argv[0]);
    return 2;
  }
  const int frames = pos[1] ? atoi(pos[1]) : 300;
  const double sigma = pos[2] ? atof(pos[2]) : 1.5;
  if (frames < 1 || !(sigma >= 0.0)) fail_scene("FRAMES must be >= 1 and SIGMA_PX >= 0");
  mvfit_model *m = NULL;
  if (mvfit_model_load(&m, pos[0]) != MVFIT_OK) fail_scene("%s", mvfit_error_last()->message);
  const int nj = mvfit_model_num_joints(m);
  size_t ne = 0;
  mvfit_model_num_expression(&ne, m);
  if (ne > NE_MAX) ne = NE_MAX;
  const int face = ne > 0 && nj == 55; /* make_hands.py --smplx --face */
  const size_t nv = (size_t)mvfit_model_num_vertices(m);
  double *verts = malloc(3 * nv * sizeof(double));
  mvfit_log_set_callback(NULL, NULL, MVFIT_LOG_ERROR); /* the face's unattached warning, once per fitter */
  mvfit_rig *rig = ring_rig(VIEWS, 3.0, 1.4, 1200.0, 0.4);
  mvfit_fitter *fw = fitter(m, "BODY_25_HANDS_FACE"), *fb = fitter(m, "BODY_25");
  mvfit_fitter *fn = fitter(m, "BODY_25_HANDS_FACE"); /* fed no hand detections: the hand stage skipped */
  mvfit_fitter *fh = fitter(m, "BODY_25_HANDS_FACE"); /* fed no face detections: the face stage skipped */
  mvfit_layout *whole = NULL;
  mvfit_layout_builtin(&whole, "BODY_25_HANDS_FACE");
  double *pose = calloc(3 * (size_t)nj, sizeof(double));
  static double truth[3 * K], obs[VIEWS * K * 3], obs_b[VIEWS * KB * 3], obs_n[VIEWS * K * 3], kw[3 * K], tri[3 * K], kb[3 * KB];
  const double trans[3] = {0.1, 0.95, -0.1}, betas[2] = {0.5, -0.3};
  uint64_t rng = 2026;
  double e_body_w = 0, e_body_b = 0, e_fing = 0, e_tri = 0, t_w = 0, t_b = 0, t_n = 0, t_h = 0, body_diff = 0;
  double e_face = 0, e_face_tri = 0, e_jaw = 0, e_expr = 0, expr[NE_MAX] = {0}, got_pose[3 * 55], got_expr[NE_MAX];
  for (int f = 0; f < frames; ++f) {
    const double t = f / 30.0;
    if (nj == 55) {
      scene_pose_smplx(pose, 0.35 + 0.2 * sin(0.9 * t), 0.6 * sin(0.25 * t), t);
      pose[3 * 22] = 0.15 + 0.12 * sin(1.3 * t); /* the jaw: 0.03 .. 0.27 rad open */
      for (size_t e = 0; e < ne; ++e) expr[e] = 0.8 * sin(0.7 * t + 1.3 * e);
    } else {
      scene_pose(pose, nj, 0.35 + 0.2 * sin(0.9 * t), 0.6 * sin(0.25 * t), t);
    }
    if (mvfit_layout_keypoints(truth, K, NULL, whole, m, betas, 2, pose, trans) != MVFIT_OK)
      fail_scene("truth: %s", mvfit_error_last()->message);
    if (face && scene_face_truth(truth, KF0, verts, nv, m, betas, 2, expr, ne, pose, trans) != 0)
      fail_scene("face truth: %s", mvfit_error_last()->message);
    scene_observe(obs, rig, VIEWS, truth, K, sigma, &rng);
    for (int v = 0; v < VIEWS; ++v) memcpy(obs_b + (size_t)v * KB * 3, obs + (size_t)v * K * 3, sizeof(double) * KB * 3);
    memcpy(obs_n, obs, sizeof obs);
    for (int v = 0; v < VIEWS; ++v)
      for (int k = KB; k < K; ++k) obs_n[((size_t)v * K + k) * 3 + 2] = 0.0;
    t_n += fit(kw, NULL, fn, rig, obs_n, K);
    if (face) {
      memcpy(obs_n, obs, sizeof obs);
      for (int v = 0; v < VIEWS; ++v)
        for (int k = KF0; k < K; ++k) obs_n[((size_t)v * K + k) * 3 + 2] = 0.0;
      t_h += fit(kw, NULL, fh, rig, obs_n, K);
    }
    t_w += fit(kw, tri, fw, rig, obs, K);
    if (face) {
      mvfit_fit_result_pose(got_pose, 55, NULL, mvfit_last(fw));
      mvfit_fit_result_expression(got_expr, NE_MAX, NULL, mvfit_last(fw));
      e_face += scene_error(kw, truth, KF0, K);
      e_face_tri += scene_error(tri, truth, KF0, K);
      e_jaw += sqrt(pow(got_pose[66] - pose[66], 2) + pow(got_pose[67] - pose[67], 2) + pow(got_pose[68] - pose[68], 2));
      double ex = 0;
      for (size_t e = 0; e < ne; ++e) ex += fabs(got_expr[e] - expr[e]) / (double)ne;
      e_expr += ex;
    }
    t_b += fit(kb, NULL, fb, rig, obs_b, KB);
    const double bw = scene_error(kw, truth, 0, KB), bb = scene_error(kb, truth, 0, KB);
    e_body_w += bw, e_body_b += bb;
    e_fing += scene_finger_error(kw, truth);
    e_tri += scene_finger_error(tri, truth);
    if (fabs(bw - bb) > body_diff) body_diff = fabs(bw - bb);
  }
  const double n = frames;
  printf("whole-body capture: %d frames, %d views, %.1f px noise, model %s (%d joints)\n", frames, VIEWS, sigma,
         pos[0], nj);
  printf("body keypoints (25)       BODY_25 %.2f mm   BODY_25_HANDS_FACE %.2f mm   (largest per-frame difference %.4f mm)\n",
         1e3 * e_body_b / n, 1e3 * e_body_w / n, 1e3 * body_diff);
  printf("finger keypoints (2 x 20) fitted %.2f mm   triangulated %.2f mm   ratio %.2f\n", 1e3 * e_fing / n,
         1e3 * e_tri / n, e_fing / e_tri);
  printf("CPU per frame (triangulation + fit, one thread)   BODY_25 %.2f ms   BODY_25_HANDS_FACE %.2f ms   ratio %.2f\n",
         1e3 * t_b / n, 1e3 * t_w / n, t_w / t_b);
  printf("  of which the 137-point layout without hand detections (no hand stage%s) %.2f ms\n",
         face ? "; the face stage runs" : "", 1e3 * t_n / n);
  if (face) {
    printf("face keypoints (70)       fitted %.2f mm   triangulated %.2f mm   ratio %.2f\n", 1e3 * e_face / n,
           1e3 * e_face_tri / n, e_face / e_face_tri);
    printf("jaw %.4f rad (mean error)   expression %.3f (mean |error| over %zu coefficients)\n", e_jaw / n, e_expr / n,
           ne);
    printf("CPU per frame: without face detections (no face stage) %.2f ms, with %.2f ms: the face costs %.2f ms\n",
           1e3 * t_h / n, 1e3 * t_w / n, 1e3 * (t_w - t_h) / n);
  }
  if (md) {
    FILE *f = fopen(md, "w");
    if (!f) fail_scene("cannot write %s", md);
    fprintf(f, "| noise | body, BODY_25 / with hands | fingers fitted / triangulated | CPU BODY_25 | CPU with hands | ratio "
               "| 137-point layout, no hand stage |\n|---:|---:|---:|---:|---:|---:|---:|\n");
    fprintf(f, "| %.1f px | %.2f / %.2f mm (%.4f) | %.2f / %.2f mm (%.2f) | %.2f ms | %.2f ms | %.2f | %.2f ms |\n", sigma,
            1e3 * e_body_b / n, 1e3 * e_body_w / n, 1e3 * body_diff, 1e3 * e_fing / n, 1e3 * e_tri / n, e_fing / e_tri,
            1e3 * t_b / n, 1e3 * t_w / n, t_w / t_b, 1e3 * t_n / n);
    if (face)
      fprintf(f, "\nface fitted / triangulated %.2f / %.2f mm; the face stage's cost %.2f ms per frame\n", 1e3 * e_face / n,
              1e3 * e_face_tri / n, 1e3 * (t_w - t_h) / n);
    if (fclose(f) != 0) fail_scene("cannot write %s", md);
  }
  free(pose);
  free(verts);
  mvfit_fitter_free(fh);
  mvfit_layout_free(whole);
  mvfit_fitter_free(fw);
  mvfit_fitter_free(fb);
  mvfit_fitter_free(fn);
  mvfit_rig_free(rig);
  mvfit_model_free(m);
  return 0;
}
