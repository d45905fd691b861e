/* Multi-person capture through the public C API (mvfit/multi.h): three bodies
 * of the embedded model with their own shapes, walking past each other in
 * front of five cameras (2 px noise, the views' people in shuffled order, a
 * false detection per view), tracked with stable ids and fitted one body each;
 * the take refinement per track; frames with nobody, one view, NULL
 * keypoints; association and tracking without fitting; every bad call with its
 * code. */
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
#define V 5
#define P 3
#define FRAMES 36
#define MAXDET (P + 1)

static uint64_t g_rng = 777;
static double uniform01(void) {
  g_rng = g_rng * 6364136223846793005ull + 1442695040888963407ull;
  return (double)(g_rng >> 11) * (1.0 / 9007199254740992.0);
}
static double gauss(void) {
  double u1 = uniform01(), u2 = uniform01();
  if (u1 < 1e-300) u1 = 1e-300;
  return sqrt(-2.0 * log(u1)) * cos(6.283185307179586 * u2);
}

/* Five cameras on a 5 m circle, 1.6 m high, looking at (0, 0.9, 0) (y up). */
static mvfit_rig *make_rig(size_t views) { return ring_rig(views, 5.0, 1.6, 1300, 0.2); }

/* Person p in frame f: walking on its own line (persons 0 and 1 towards each
 * other, passing 0.6 m apart), limbs swinging, its own shape. */
static void truth(int p, int f, double pose[72], double trans[3], double betas[10]) {
  memset(pose, 0, 72 * sizeof(double));
  const double s = sin(0.25 * f + p);
  static const double start[P][2] = {{-1.2, 0.3}, {1.2, -0.3}, {0.0, 1.4}};
  static const double vel[P][2] = {{0.06, 0.0}, {-0.06, 0.0}, {0.0, -0.03}};
  static const double heading[P] = {1.5708, -1.5708, 3.1416};
  pose[1] = heading[p];
  pose[3 * 1] = -0.4 * s;
  pose[3 * 2] = 0.4 * s;
  pose[3 * 4] = 0.3 + 0.3 * s;
  pose[3 * 5] = 0.3 - 0.3 * s;
  pose[3 * 16 + 2] = -1.1;
  pose[3 * 17 + 2] = 1.1;
  pose[3 * 16 + 1] = 0.3 * s;
  pose[3 * 17 + 1] = 0.3 * s;
  pose[3 * 18 + 1] = -0.4;
  pose[3 * 19 + 1] = 0.4;
  trans[0] = start[p][0] + vel[p][0] * f;
  trans[1] = 0.0;
  trans[2] = start[p][1] + vel[p][1] * f;
  for (int b = 0; b < 10; ++b) betas[b] = (p == 0 ? 0.8 : p == 1 ? -0.8 : 0.3) * sin(1.3 * b + 0.5);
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
  s->rig = make_rig(V);
  assert_int_equal(mvfit_fitter_new(&s->fitter, s->model, NULL), MVFIT_OK);
  assert_int_equal(mvfit_fitter_set_layout(s->fitter, s->layout), MVFIT_OK);
}

static void destroy(setup *s) {
  mvfit_fitter_free(s->fitter);
  mvfit_rig_free(s->rig);
  mvfit_layout_free(s->layout);
  mvfit_model_free(s->model);
}

/* Frame f: per view the P people in a shuffled order and a false detection
 * (a person-like shape of random keypoints); who[v][i] = the person of row i
 * (-1 false). */
static void detect(const setup *s, int f, double *kp, size_t counts[V], int who[V][MAXDET], double truth_kp[P][K * 3]) {
  double px[2 * K];
  size_t n = 0;
  for (int p = 0; p < P; ++p) {
    double pose[72], trans[3], betas[10];
    truth(p, f, pose, trans, betas);
    assert_int_equal(mvfit_layout_keypoints(truth_kp[p], K, &n, s->layout, s->model, betas, 10, pose, trans), MVFIT_OK);
  }
  size_t row = 0;
  for (int v = 0; v < V; ++v) {
    int order[MAXDET];
    for (int i = 0; i < MAXDET; ++i) order[i] = i < P ? i : -1;
    for (int i = MAXDET - 1; i > 0; --i) {
      const int j = (int)(uniform01() * (i + 1)) % (i + 1), t = order[i];
      order[i] = order[j];
      order[j] = t;
    }
    counts[v] = MAXDET;
    for (int i = 0; i < MAXDET; ++i, ++row) {
      double *o = kp + row * K * 3;
      who[v][i] = order[i];
      if (order[i] < 0) {
        const double cx = 300 + 1300 * uniform01(), cy = 200 + 600 * uniform01();
        for (int k = 0; k < K; ++k)
          o[3 * k] = cx + 150 * gauss(), o[3 * k + 1] = cy + 250 * gauss(), o[3 * k + 2] = 0.5;
        continue;
      }
      assert_int_equal(mvfit_rig_project(px, NULL, s->rig, (size_t)v, truth_kp[order[i]], K), MVFIT_OK);
      for (int k = 0; k < K; ++k) {
        o[3 * k] = px[2 * k] + 2.0 * gauss();
        o[3 * k + 1] = px[2 * k + 1] + 2.0 * gauss();
        o[3 * k + 2] = 0.9;
      }
    }
  }
}

static double kp_error(const mvfit_fit_result *r, const double truth_kp[K * 3]) {
  double kp[K * 3], sum = 0;
  size_t n = 0;
  assert_int_equal(mvfit_fit_result_keypoints(r, kp, K * 3, &n), MVFIT_OK);
  for (int k = 0; k < K; ++k)
    sum += sqrt(pow(kp[3 * k] - truth_kp[3 * k], 2) + pow(kp[3 * k + 1] - truth_kp[3 * k + 1], 2) +
                pow(kp[3 * k + 2] - truth_kp[3 * k + 2], 2));
  return sum / K;
}

static mvfit_tracker_frame_summary summary(void) {
  mvfit_tracker_frame_summary s;
  memset(&s, 0, sizeof s);
  s.version = MVFIT_TRACKER_FRAME_SUMMARY_VERSION;
  return s;
}

static void test_three_people(void **state) {
  (void)state;
  setup s;
  make(&s);
  mvfit_tracker_options o;
  assert_int_equal(mvfit_tracker_options_init(&o, MVFIT_TRACKER_OPTIONS_VERSION), MVFIT_OK);
  o.fps = 30;
  mvfit_tracker *t = NULL;
  assert_int_equal(mvfit_tracker_new(&t, s.rig, s.fitter, &o), MVFIT_OK);
  static double kp[V * MAXDET * K * 3], truth_kp[FRAMES][P][K * 3];
  size_t counts[V];
  int who[V][MAXDET], id_of[P] = {-1, -1, -1};
  int wrong = 0;
  for (int f = 0; f < FRAMES; ++f) {
    detect(&s, f, kp, counts, who, truth_kp[f]);
    mvfit_tracker_frame_summary sum = summary();
    assert_int_equal(mvfit_tracker_add_frame(&sum, t, kp, counts, V, K), MVFIT_OK);
    assert_int_equal(sum.frame, (size_t)f);
    assert_int_equal(sum.detections, V * MAXDET);
    assert_int_equal(sum.people, P);
    assert_int_equal(sum.detections_assigned, V * P);
    if (f == 2) { /* confirmed at their third frame, fitted from the first */
      assert_int_equal(sum.tracks_confirmed, P);
      assert_int_equal(sum.fits, 3 * P);
    }
    assert_int_equal(sum.tracks_observed, f < 2 ? 0 : P);
    /* Every real detection goes to its person's id, the false ones nowhere. */
    int32_t assign[V * MAXDET];
    size_t n = 0;
    assert_int_equal(mvfit_tracker_assignment(assign, V * MAXDET, &n, t), MVFIT_OK);
    assert_int_equal(n, V * MAXDET);
    for (int v = 0; v < V; ++v)
      for (int i = 0; i < MAXDET; ++i) {
        const int32_t id = assign[v * MAXDET + i], p = who[v][i];
        if (f < 2 || p < 0) {
          wrong += id != -1;
          continue;
        }
        if (id_of[p] < 0) id_of[p] = id;
        wrong += id != id_of[p];
      }
  }
  assert_int_equal(wrong, 0);
  assert_true(id_of[0] >= 0 && id_of[1] >= 0 && id_of[2] >= 0);
  assert_true(id_of[0] != id_of[1] && id_of[1] != id_of[2] && id_of[0] != id_of[2]);
  int32_t ids[8];
  size_t n = 0;
  assert_int_equal(mvfit_tracker_ids(NULL, 0, &n, t), MVFIT_OK);
  assert_int_equal(n, P);
  assert_int_equal(mvfit_tracker_observed(ids, 8, &n, t), MVFIT_OK);
  assert_int_equal(n, P);
  assert_true(ids[0] == 0 && ids[1] == 1 && ids[2] == 2);

  for (int p = 0; p < P; ++p) {
    const int32_t id = id_of[p];
    mvfit_track_info info;
    memset(&info, 0, sizeof info);
    info.version = MVFIT_TRACK_INFO_VERSION;
    assert_int_equal(mvfit_tracker_track(&info, t, id), MVFIT_OK);
    assert_int_equal(info.id, id);
    assert_int_equal(info.live, 1);
    assert_int_equal(info.first_frame, 0);
    assert_int_equal(info.last_seen, FRAMES - 1);
    assert_int_equal(info.frames_observed, FRAMES);
    assert_int_equal(info.frames_fitted, FRAMES);
    /* Triangulated points near the truth; the detections it was made of. */
    double pts[K * 3];
    mvfit_triangulated_info ti[K];
    assert_int_equal(mvfit_tracker_track_points(pts, ti, K, &n, t, id, 20), MVFIT_OK);
    assert_int_equal(n, K);
    for (int k = 0; k < K; ++k) {
      assert_int_equal(ti[k].status, MVFIT_TRI_OK);
      const double e = sqrt(pow(pts[3 * k] - truth_kp[20][p][3 * k], 2) + pow(pts[3 * k + 1] - truth_kp[20][p][3 * k + 1], 2) +
                            pow(pts[3 * k + 2] - truth_kp[20][p][3 * k + 2], 2));
      assert_true(e < 0.03);
    }
    int32_t det[V];
    assert_int_equal(mvfit_tracker_track_detections(det, V, &n, t, id, FRAMES - 1), MVFIT_OK);
    assert_int_equal(n, V);
    for (int v = 0; v < V; ++v) assert_int_equal(who[v][det[v]], p);
    /* Per-frame fits, then the refined take. */
    double per_frame = 0, refined = 0;
    for (int f = 0; f < FRAMES; ++f) {
      mvfit_fit_result *r = NULL;
      assert_int_equal(mvfit_tracker_track_result(&r, t, id, (size_t)f), MVFIT_OK);
      per_frame += kp_error(r, truth_kp[f][p]) / FRAMES;
      mvfit_fit_summary fs;
      assert_int_equal(mvfit_fit_result_summary(&fs, r), MVFIT_OK);
      assert_int_equal(fs.shape_held, f >= 10); /* each track's own shape, held after its first 10 fits */
      mvfit_fit_result_free(r);
    }
    mvfit_take_summary ts;
    memset(&ts, 0, sizeof ts);
    ts.version = MVFIT_TAKE_SUMMARY_VERSION;
    assert_int_equal(mvfit_tracker_refine(&ts, t, id, 0, 1000), MVFIT_OK);
    assert_true(ts.objective_after < ts.objective_before);
    for (int f = 0; f < FRAMES; ++f) {
      mvfit_fit_result *r = NULL;
      assert_int_equal(mvfit_tracker_track_result(&r, t, id, (size_t)f), MVFIT_OK);
      refined += kp_error(r, truth_kp[f][p]) / FRAMES;
      mvfit_fit_result_free(r);
    }
    printf("person %d (id %d): keypoints %.1f mm per frame, %.1f mm refined\n", p, id, 1e3 * per_frame, 1e3 * refined);
    /* Measured 5.3-5.9 mm per frame and 4.0-4.8 refined (2 px noise). */
    assert_true(per_frame < 0.008);
    assert_true(refined < per_frame * 0.9);
  }
  mvfit_tracker_free(t);
  destroy(&s);
}

/* Nobody, people in one view only, NULL keypoints with zero counts: results
 * (empty), no errors; then a tracker without fitting on the same frames. */
static void test_degenerate_frames(void **state) {
  (void)state;
  setup s;
  make(&s);
  mvfit_tracker *t = NULL;
  assert_int_equal(mvfit_tracker_new(&t, s.rig, s.fitter, NULL), MVFIT_OK);
  size_t zero[V] = {0, 0, 0, 0, 0}, n = 9;
  mvfit_tracker_frame_summary sum = summary();
  assert_int_equal(mvfit_tracker_add_frame(&sum, t, NULL, zero, V, K), MVFIT_OK);
  assert_int_equal(sum.detections, 0);
  assert_int_equal(sum.people, 0);
  assert_int_equal(mvfit_tracker_observed(NULL, 0, &n, t), MVFIT_OK);
  assert_int_equal(n, 0);
  assert_int_equal(mvfit_tracker_assignment(NULL, 0, &n, t), MVFIT_OK);
  assert_int_equal(n, 0);
  static double kp[V * MAXDET * K * 3], truth_kp[P][K * 3];
  size_t counts[V];
  int who[V][MAXDET];
  detect(&s, 0, kp, counts, who, truth_kp);
  size_t one[V] = {MAXDET, 0, 0, 0, 0}; /* view 0's people only */
  for (int f = 0; f < 5; ++f) {
    assert_int_equal(mvfit_tracker_add_frame(&sum, t, kp, one, V, K), MVFIT_OK);
    assert_int_equal(sum.people, 0);
    assert_int_equal(sum.detections, MAXDET);
  }
  int32_t a[MAXDET];
  assert_int_equal(mvfit_tracker_assignment(a, MAXDET, &n, t), MVFIT_OK);
  for (int i = 0; i < MAXDET; ++i) assert_int_equal(a[i], -1);
  assert_int_equal(mvfit_tracker_num_frames(&n, t), MVFIT_OK);
  assert_int_equal(n, 6);
  mvfit_tracker_free(t);

  /* Association and tracking only: no fitter, K given. */
  mvfit_tracker_options o = MVFIT_TRACKER_OPTIONS_INIT;
  o.fit = 0;
  o.num_keypoints = K;
  assert_int_equal(mvfit_tracker_new(&t, s.rig, NULL, &o), MVFIT_OK);
  for (int f = 0; f < 4; ++f) {
    detect(&s, f, kp, counts, who, truth_kp);
    assert_int_equal(mvfit_tracker_add_frame(&sum, t, kp, counts, V, K), MVFIT_OK);
    assert_int_equal(sum.fits, 0);
  }
  assert_int_equal(mvfit_tracker_observed(NULL, 0, &n, t), MVFIT_OK);
  assert_int_equal(n, P);
  double pts[K * 3];
  assert_int_equal(mvfit_tracker_track_points(pts, NULL, K, &n, t, 0, 3), MVFIT_OK);
  assert_true(isfinite(pts[0]));
  mvfit_fit_result *r = NULL;
  expect_error(mvfit_tracker_track_result(&r, t, 0, 3), MVFIT_EINVAL, "does not fit");
  assert_null(r);
  mvfit_take_summary ts;
  memset(&ts, 0, sizeof ts);
  ts.version = MVFIT_TAKE_SUMMARY_VERSION;
  expect_error(mvfit_tracker_refine(&ts, t, 0, 0, 4), MVFIT_EINVAL, "no take");
  mvfit_tracker_free(t);
  destroy(&s);
}

static void test_bad_calls(void **state) {
  (void)state;
  setup s;
  make(&s);
  mvfit_tracker *t = NULL;
  mvfit_tracker_options o;
  expect_error(mvfit_tracker_options_init(NULL, 1), MVFIT_EINVAL, "opts");
  expect_error(mvfit_tracker_options_init(&o, 99), MVFIT_EVERSION, "version");
  expect_error(mvfit_tracker_new(NULL, s.rig, s.fitter, NULL), MVFIT_EINVAL, "out");
  expect_error(mvfit_tracker_new(&t, NULL, s.fitter, NULL), MVFIT_EINVAL, "rig");
  assert_null(t);
  expect_error(mvfit_tracker_new(&t, s.rig, NULL, NULL), MVFIT_EINVAL, "no fitter");
  o = (mvfit_tracker_options)MVFIT_TRACKER_OPTIONS_INIT;
  o.version = 7;
  expect_error(mvfit_tracker_new(&t, s.rig, s.fitter, &o), MVFIT_EVERSION, "version");
  o = (mvfit_tracker_options)MVFIT_TRACKER_OPTIONS_INIT;
  o.num_keypoints = 17;
  expect_error(mvfit_tracker_new(&t, s.rig, s.fitter, &o), MVFIT_EINVAL, "num_keypoints");
  o = (mvfit_tracker_options)MVFIT_TRACKER_OPTIONS_INIT;
  o.fit = 0;
  expect_error(mvfit_tracker_new(&t, s.rig, NULL, &o), MVFIT_EINVAL, "num_keypoints");
  o = (mvfit_tracker_options)MVFIT_TRACKER_OPTIONS_INIT;
  o.min_views = 1;
  expect_error(mvfit_tracker_new(&t, s.rig, s.fitter, &o), MVFIT_EINVAL, "min_views");
  o = (mvfit_tracker_options)MVFIT_TRACKER_OPTIONS_INIT;
  o.fps = NAN;
  expect_error(mvfit_tracker_new(&t, s.rig, s.fitter, &o), MVFIT_EINVAL, "fps");
  o = (mvfit_tracker_options)MVFIT_TRACKER_OPTIONS_INIT;
  o.epipolar_px = -1;
  expect_error(mvfit_tracker_new(&t, s.rig, s.fitter, &o), MVFIT_EINVAL, "epipolar_px");
  o = (mvfit_tracker_options)MVFIT_TRACKER_OPTIONS_INIT;
  o.take = 2;
  expect_error(mvfit_tracker_new(&t, s.rig, s.fitter, &o), MVFIT_EINVAL, "take");
  o = (mvfit_tracker_options)MVFIT_TRACKER_OPTIONS_INIT;
  mvfit_triangulate_options tri = MVFIT_TRIANGULATE_OPTIONS_INIT;
  tri.min_views = 1;
  o.triangulation = &tri;
  expect_error(mvfit_tracker_new(&t, s.rig, s.fitter, &o), MVFIT_EINVAL, "min_views");
  assert_null(t);

  assert_int_equal(mvfit_tracker_new(&t, s.rig, s.fitter, NULL), MVFIT_OK);
  static double kp[V * MAXDET * K * 3], truth_kp[P][K * 3];
  size_t counts[V], n = 0;
  int who[V][MAXDET];
  detect(&s, 0, kp, counts, who, truth_kp);
  mvfit_tracker_frame_summary sum = summary();
  expect_error(mvfit_tracker_add_frame(&sum, NULL, kp, counts, V, K), MVFIT_EINVAL, "tracker");
  expect_error(mvfit_tracker_add_frame(&sum, t, kp, counts, V - 1, K), MVFIT_EINVAL, "num_views");
  expect_error(mvfit_tracker_add_frame(&sum, t, kp, counts, V, K - 1), MVFIT_ESHAPE, "num_keypoints");
  expect_error(mvfit_tracker_add_frame(&sum, t, kp, NULL, V, K), MVFIT_EINVAL, "num_people");
  expect_error(mvfit_tracker_add_frame(&sum, t, NULL, counts, V, K), MVFIT_EINVAL, "keypoints");
  sum.version = 0;
  expect_error(mvfit_tracker_add_frame(&sum, t, kp, counts, V, K), MVFIT_EVERSION, "summary");
  assert_int_equal(mvfit_tracker_num_frames(&n, t), MVFIT_OK);
  assert_int_equal(n, 0); /* no failed call added a frame */
  for (int f = 0; f < 3; ++f) {
    detect(&s, f, kp, counts, who, truth_kp);
    assert_int_equal(mvfit_tracker_add_frame(NULL, t, kp, counts, V, K), MVFIT_OK);
  }
  int32_t ids[P];
  expect_error(mvfit_tracker_ids(ids, 1, &n, t), MVFIT_EBUFSIZE, "capacity");
  assert_int_equal(n, P);
  expect_error(mvfit_tracker_ids(NULL, 0, NULL, t), MVFIT_EINVAL, "out_count");
  expect_error(mvfit_tracker_ids(ids, P, &n, NULL), MVFIT_EINVAL, "tracker");
  int32_t a[2];
  expect_error(mvfit_tracker_assignment(a, 2, &n, t), MVFIT_EBUFSIZE, "capacity");
  mvfit_track_info info;
  memset(&info, 0, sizeof info);
  expect_error(mvfit_tracker_track(&info, t, 0), MVFIT_EVERSION, "mvfit_track_info");
  info.version = MVFIT_TRACK_INFO_VERSION;
  expect_error(mvfit_tracker_track(&info, t, 42), MVFIT_ENOTFOUND, "42");
  expect_error(mvfit_tracker_track(&info, t, -1), MVFIT_ENOTFOUND, "-1");
  double pts[K * 3];
  expect_error(mvfit_tracker_track_points(pts, NULL, K - 1, &n, t, 0, 1), MVFIT_EBUFSIZE, "capacity");
  assert_int_equal(n, K);
  expect_error(mvfit_tracker_track_points(pts, NULL, K, &n, t, 0, 3), MVFIT_ENODATA, "frame 3");
  expect_error(mvfit_tracker_track_points(pts, NULL, K, &n, t, 9, 1), MVFIT_ENOTFOUND, "9");
  int32_t det[V];
  expect_error(mvfit_tracker_track_detections(det, V - 1, &n, t, 0, 1), MVFIT_EBUFSIZE, "capacity");
  mvfit_fit_result *r = NULL;
  expect_error(mvfit_tracker_track_result(NULL, t, 0, 1), MVFIT_EINVAL, "out");
  expect_error(mvfit_tracker_track_result(&r, t, 0, 99), MVFIT_ENODATA, "frame 99");
  expect_error(mvfit_tracker_track_result(&r, t, 5, 1), MVFIT_ENOTFOUND, "5");
  assert_null(r);
  mvfit_take_summary ts;
  memset(&ts, 0, sizeof ts);
  ts.version = MVFIT_TAKE_SUMMARY_VERSION;
  expect_error(mvfit_tracker_refine(&ts, t, 0, 0, 0), MVFIT_EINVAL, "count");
  expect_error(mvfit_tracker_refine(&ts, t, 0, 50, 10), MVFIT_EINVAL, "hold nothing");
  expect_error(mvfit_tracker_refine(&ts, t, 7, 0, 3), MVFIT_ENOTFOUND, "7");
  ts.version = 9;
  expect_error(mvfit_tracker_refine(&ts, t, 0, 0, 3), MVFIT_EVERSION, "summary");
  double v = 0;
  expect_error(mvfit_tracker_set_take_param(t, 12345, 1.0), MVFIT_EINVAL, "unknown");
  expect_error(mvfit_tracker_set_take_param(t, MVFIT_TAKE_PARAM_POSE_ACCELERATION, -1.0), MVFIT_EINVAL, "outside");
  expect_error(mvfit_tracker_set_take_param(t, MVFIT_TAKE_PARAM_MAX_ITER, 2.5), MVFIT_EINVAL, "integer");
  assert_int_equal(mvfit_tracker_set_take_param(t, MVFIT_TAKE_PARAM_POSE_ACCELERATION, 0.5), MVFIT_OK);
  assert_int_equal(mvfit_tracker_get_take_param(&v, t, MVFIT_TAKE_PARAM_POSE_ACCELERATION), MVFIT_OK);
  assert_true(v == 0.5);
  expect_error(mvfit_tracker_get_take_param(NULL, t, MVFIT_TAKE_PARAM_POSE_ACCELERATION), MVFIT_EINVAL, "out");
  expect_error(mvfit_tracker_release(NULL, 1), MVFIT_EINVAL, "tracker");
  /* Release: the first frames can no longer be read. */
  assert_int_equal(mvfit_tracker_release(t, 2), MVFIT_OK);
  expect_error(mvfit_tracker_track_points(pts, NULL, K, &n, t, 0, 0), MVFIT_ENODATA, "frame 0");
  assert_int_equal(mvfit_tracker_track_points(pts, NULL, K, &n, t, 0, 2), MVFIT_OK);
  mvfit_tracker_free(t);
  mvfit_tracker_free(NULL);
  destroy(&s);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_three_people),
      cmocka_unit_test(test_degenerate_frames),
      cmocka_unit_test(test_bad_calls),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
