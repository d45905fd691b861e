/* Sweep entries of mvfit/multi.h. The fixture's tracker holds one frame with
 * track 0 confirmed and fitted; no entry adds a frame to it or refines it. */
#include "sweep/sweep.h"

#define ISENTINEL (-777)

static void fill_ids(int32_t *buf, size_t n) {
  for (size_t i = 0; i < n; ++i) buf[i] = ISENTINEL;
}
static void ids_untouched(const int32_t *buf, size_t n, int line) {
  for (size_t i = 0; i < n; ++i)
    if (buf[i] != ISENTINEL) fail_msg("line %d: %s wrote element %zu of a buffer it rejected", line, sweep_current, i);
}
#define IDS_UNTOUCHED(buf, n) ids_untouched((buf), (n), __LINE__)

static size_t frames_of(const sweep_fixture *fx) {
  size_t n = 0;
  assert_int_equal(mvfit_tracker_num_frames(&n, fx->tracker), MVFIT_OK);
  return n;
}

static void tracker_options_init(const sweep_fixture *fx) {
  (void)fx;
  mvfit_tracker_options o;
  EXPECT(mvfit_tracker_options_init(NULL, MVFIT_TRACKER_OPTIONS_VERSION), MVFIT_EINVAL);
  EXPECT(mvfit_tracker_options_init(&o, 0), MVFIT_EVERSION);
  EXPECT(mvfit_tracker_options_init(&o, MVFIT_TRACKER_OPTIONS_VERSION + 1), MVFIT_EVERSION);
}

/* One bad value in otherwise default options. */
static void expect_bad_options(const sweep_fixture *fx, const mvfit_tracker_options *o, int code, int line) {
  mvfit_tracker *t = (mvfit_tracker *)1;
  sweep_check(mvfit_tracker_new(&t, fx->rig, fx->fitter, o), code, "mvfit_tracker_new(options)", line);
  if (t) fail_msg("line %d: *out not NULL after an error", line);
}
#define BAD_OPTION(field, value, code)                          \
  do {                                                          \
    mvfit_tracker_options o_ = MVFIT_TRACKER_OPTIONS_INIT;      \
    o_.field = value;                                           \
    expect_bad_options(fx, &o_, code, __LINE__);                \
  } while (0)

static void tracker_new(const sweep_fixture *fx) {
  mvfit_tracker *t = (mvfit_tracker *)1;
  mvfit_tracker_options o = MVFIT_TRACKER_OPTIONS_INIT;
  EXPECT(mvfit_tracker_new(NULL, fx->rig, fx->fitter, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_tracker_new(&t, NULL, fx->fitter, NULL), MVFIT_EINVAL);
  assert_null(t);
  EXPECT(mvfit_tracker_new(&t, fx->rig, NULL, NULL), MVFIT_EINVAL); /* fit without a fitter */
  o.fit = 0;
  EXPECT(mvfit_tracker_new(&t, fx->rig, NULL, &o), MVFIT_EINVAL); /* no fitter, no num_keypoints */
  o.num_keypoints = 25;
  EXPECT(mvfit_tracker_new(&t, fx->rig, fx->fitter, &o), MVFIT_EINVAL); /* the fitter has 24 */
  BAD_OPTION(version, 0, MVFIT_EVERSION);
  BAD_OPTION(version, MVFIT_TRACKER_OPTIONS_VERSION + 1, MVFIT_EVERSION);
  BAD_OPTION(fit, 2, MVFIT_EINVAL);
  BAD_OPTION(take, -1, MVFIT_EINVAL);
  BAD_OPTION(fps, 0, MVFIT_EINVAL);
  BAD_OPTION(fps, NAN, MVFIT_EINVAL);
  BAD_OPTION(fps, INFINITY, MVFIT_EINVAL);
  BAD_OPTION(min_hits, 0, MVFIT_EINVAL);
  BAD_OPTION(min_views, 1, MVFIT_EINVAL);
  BAD_OPTION(min_keypoints, 0, MVFIT_EINVAL);
  BAD_OPTION(epipolar_px, NAN, MVFIT_EINVAL);
  BAD_OPTION(epipolar_px, -1, MVFIT_EINVAL);
  BAD_OPTION(join_px, NAN, MVFIT_EINVAL);
  BAD_OPTION(min_confidence, NAN, MVFIT_EINVAL);
  BAD_OPTION(gate_m, NAN, MVFIT_EINVAL);
  BAD_OPTION(gate_m, -0.5, MVFIT_EINVAL);
  BAD_OPTION(tentative_gate_m, INFINITY, MVFIT_EINVAL);
  BAD_OPTION(max_speed_mps, NAN, MVFIT_EINVAL);
  /* The base case. */
  EXPECT_OK(mvfit_tracker_new(&t, fx->rig, fx->fitter, NULL));
  mvfit_tracker_free(t);
}

static void tracker_free(const sweep_fixture *fx) {
  (void)fx;
  mvfit_tracker_free(NULL);
}

static void tracker_add_frame(const sweep_fixture *fx) {
  static double kp[2 * 24 * 3];
  const size_t one[2] = {1, 1}, none[2] = {0, 0};
  mvfit_tracker_frame_summary s;
  for (int i = 0; i < 2 * 24 * 3; i += 3) kp[i] = 900, kp[i + 1] = 500, kp[i + 2] = 0.8;
  EXPECT(mvfit_tracker_add_frame(NULL, NULL, kp, one, 2, 24), MVFIT_EINVAL);
  EXPECT(mvfit_tracker_add_frame(NULL, fx->tracker, kp, one, 3, 24), MVFIT_EINVAL);
  EXPECT(mvfit_tracker_add_frame(NULL, fx->tracker, kp, NULL, 2, 24), MVFIT_EINVAL);
  EXPECT(mvfit_tracker_add_frame(NULL, fx->tracker, kp, one, 2, 25), MVFIT_ESHAPE);
  EXPECT(mvfit_tracker_add_frame(NULL, fx->tracker, NULL, one, 2, 24), MVFIT_EINVAL);
  s.version = 0;
  EXPECT(mvfit_tracker_add_frame(&s, fx->tracker, kp, one, 2, 24), MVFIT_EVERSION);
  assert_int_equal(frames_of(fx), 1); /* no frame was added */
  /* NaN and infinite detections are absent and nobody at all is a frame: normal input. */
  mvfit_tracker *t = NULL;
  mvfit_tracker_options o = MVFIT_TRACKER_OPTIONS_INIT;
  o.fit = 0;
  o.num_keypoints = 24;
  assert_int_equal(mvfit_tracker_new(&t, fx->rig, NULL, &o), MVFIT_OK);
  kp[4] = INFINITY;
  kp[9] = NAN;
  kp[14] = NAN; /* a NaN confidence */
  s.version = MVFIT_TRACKER_FRAME_SUMMARY_VERSION;
  EXPECT_OK(mvfit_tracker_add_frame(&s, t, kp, one, 2, 24));
  assert_int_equal(s.detections, 2);
  EXPECT_OK(mvfit_tracker_add_frame(&s, t, NULL, none, 2, 24));
  assert_int_equal(s.detections, 0);
  size_t n = 0;
  assert_int_equal(mvfit_tracker_num_frames(&n, t), MVFIT_OK);
  assert_int_equal(n, 2);
  mvfit_tracker_free(t);
}

static void tracker_num_frames(const sweep_fixture *fx) {
  size_t n = 5;
  EXPECT(mvfit_tracker_num_frames(NULL, fx->tracker), MVFIT_EINVAL);
  EXPECT(mvfit_tracker_num_frames(&n, NULL), MVFIT_EINVAL);
  assert_int_equal(n, 5);
}

/* The id lists of the last frame: observed, ids (one track), assignment (two detections). */
typedef int (*id_query)(int32_t *, size_t, size_t *, const mvfit_tracker *);

static void id_list(const sweep_fixture *fx, id_query q, size_t want) {
  int32_t buf[4];
  size_t n = 99;
  fill_ids(buf, 4);
  EXPECT(q(buf, 4, &n, NULL), MVFIT_EINVAL);
  EXPECT(q(NULL, 0, NULL, fx->tracker), MVFIT_EINVAL); /* a count query needs out_count */
  EXPECT(q(buf, want - 1, &n, fx->tracker), MVFIT_EBUFSIZE);
  assert_int_equal(n, want);
  n = 99;
  EXPECT(q(buf, 0, &n, fx->tracker), MVFIT_EBUFSIZE);
  assert_int_equal(n, want);
  EXPECT(q(NULL, 4, &n, fx->tracker), MVFIT_EINVAL);
  IDS_UNTOUCHED(buf, 4);
  n = 0;
  EXPECT_OK(q(NULL, 0, &n, fx->tracker));
  assert_int_equal(n, want);
}

static void tracker_observed(const sweep_fixture *fx) { id_list(fx, mvfit_tracker_observed, 1); }
static void tracker_ids(const sweep_fixture *fx) { id_list(fx, mvfit_tracker_ids, 1); }
static void tracker_assignment(const sweep_fixture *fx) { id_list(fx, mvfit_tracker_assignment, 2); }

static void tracker_track(const sweep_fixture *fx) {
  mvfit_track_info ti;
  memset(&ti, 0, sizeof ti);
  ti.version = MVFIT_TRACK_INFO_VERSION;
  EXPECT(mvfit_tracker_track(NULL, fx->tracker, 0), MVFIT_EINVAL);
  EXPECT(mvfit_tracker_track(&ti, NULL, 0), MVFIT_EINVAL);
  EXPECT(mvfit_tracker_track(&ti, fx->tracker, 1), MVFIT_ENOTFOUND);
  EXPECT(mvfit_tracker_track(&ti, fx->tracker, -1), MVFIT_ENOTFOUND);
  ti.version = 0;
  EXPECT(mvfit_tracker_track(&ti, fx->tracker, 0), MVFIT_EVERSION);
  ti.version = MVFIT_TRACK_INFO_VERSION + 1;
  EXPECT(mvfit_tracker_track(&ti, fx->tracker, 0), MVFIT_EVERSION);
  assert_int_equal(ti.frames_observed, 0);
}

static void tracker_track_points(const sweep_fixture *fx) {
  double pts[3 * 24];
  mvfit_triangulated_info info[24];
  size_t n = 99;
  sweep_fill(pts, 3 * 24);
  EXPECT(mvfit_tracker_track_points(pts, info, 24, &n, NULL, 0, 0), MVFIT_EINVAL);
  EXPECT(mvfit_tracker_track_points(pts, info, 24, &n, fx->tracker, 3, 0), MVFIT_ENOTFOUND);
  EXPECT(mvfit_tracker_track_points(pts, info, 24, &n, fx->tracker, 0, 1), MVFIT_ENODATA);
  EXPECT(mvfit_tracker_track_points(pts, info, 24, &n, fx->tracker, 0, SIZE_MAX), MVFIT_ENODATA);
  EXPECT(mvfit_tracker_track_points(NULL, NULL, 0, NULL, fx->tracker, 0, 0), MVFIT_EINVAL);
  EXPECT(mvfit_tracker_track_points(pts, info, 23, &n, fx->tracker, 0, 0), MVFIT_EBUFSIZE);
  assert_int_equal(n, 24);
  EXPECT(mvfit_tracker_track_points(NULL, info, 24, &n, fx->tracker, 0, 0), MVFIT_EINVAL);
  UNTOUCHED(pts, 3 * 24);
  EXPECT_OK(mvfit_tracker_track_points(pts, NULL, 24, &n, fx->tracker, 0, 0)); /* out_info may be NULL */
}

static void tracker_track_detections(const sweep_fixture *fx) {
  int32_t d[2];
  size_t n = 99;
  fill_ids(d, 2);
  EXPECT(mvfit_tracker_track_detections(d, 2, &n, NULL, 0, 0), MVFIT_EINVAL);
  EXPECT(mvfit_tracker_track_detections(d, 2, &n, fx->tracker, 1, 0), MVFIT_ENOTFOUND);
  EXPECT(mvfit_tracker_track_detections(d, 2, &n, fx->tracker, 0, 4), MVFIT_ENODATA);
  EXPECT(mvfit_tracker_track_detections(NULL, 0, NULL, fx->tracker, 0, 0), MVFIT_EINVAL);
  EXPECT(mvfit_tracker_track_detections(d, 1, &n, fx->tracker, 0, 0), MVFIT_EBUFSIZE);
  assert_int_equal(n, 2);
  EXPECT(mvfit_tracker_track_detections(NULL, 2, &n, fx->tracker, 0, 0), MVFIT_EINVAL);
  IDS_UNTOUCHED(d, 2);
}

static void tracker_track_result(const sweep_fixture *fx) {
  mvfit_fit_result *r = (mvfit_fit_result *)1;
  EXPECT(mvfit_tracker_track_result(NULL, fx->tracker, 0, 0), MVFIT_EINVAL);
  EXPECT(mvfit_tracker_track_result(&r, NULL, 0, 0), MVFIT_EINVAL);
  assert_null(r);
  EXPECT(mvfit_tracker_track_result(&r, fx->tracker, 2, 0), MVFIT_ENOTFOUND);
  EXPECT(mvfit_tracker_track_result(&r, fx->tracker, 0, 1), MVFIT_ENODATA);
  EXPECT(mvfit_tracker_track_result(&r, fx->tracker, 0, SIZE_MAX), MVFIT_ENODATA);
  assert_null(r);
  mvfit_tracker *t = NULL;
  mvfit_tracker_options o = MVFIT_TRACKER_OPTIONS_INIT;
  o.fit = 0;
  o.num_keypoints = 3;
  assert_int_equal(mvfit_tracker_new(&t, fx->rig, NULL, &o), MVFIT_OK);
  EXPECT(mvfit_tracker_track_result(&r, t, 0, 0), MVFIT_EINVAL); /* does not fit */
  mvfit_tracker_free(t);
  EXPECT_OK(mvfit_tracker_track_result(&r, fx->tracker, 0, 0));
  mvfit_fit_result_free(r);
}

static void tracker_refine(const sweep_fixture *fx) {
  mvfit_take_summary s;
  memset(&s, 0, sizeof s);
  s.version = MVFIT_TAKE_SUMMARY_VERSION;
  EXPECT(mvfit_tracker_refine(&s, NULL, 0, 0, 1), MVFIT_EINVAL);
  EXPECT(mvfit_tracker_refine(&s, fx->tracker, 0, 0, 0), MVFIT_EINVAL);
  EXPECT(mvfit_tracker_refine(&s, fx->tracker, 0, SIZE_MAX, 2), MVFIT_EINVAL);
  EXPECT(mvfit_tracker_refine(&s, fx->tracker, 5, 0, 1), MVFIT_ENOTFOUND);
  EXPECT(mvfit_tracker_refine(&s, fx->tracker, 0, 10, 5), MVFIT_EINVAL); /* none of its frames */
  s.version = 0;
  EXPECT(mvfit_tracker_refine(&s, fx->tracker, 0, 0, 1), MVFIT_EVERSION);
  assert_int_equal(s.iterations, 0);
  /* A track without a take (options.take 0). */
  mvfit_tracker *t = NULL;
  mvfit_tracker_options o = MVFIT_TRACKER_OPTIONS_INIT;
  o.take = 0;
  o.min_hits = o.min_hits_two_views = 1;
  assert_int_equal(mvfit_tracker_new(&t, fx->rig, fx->fitter, &o), MVFIT_OK);
  assert_int_equal(sweep_tracker_frame(fx, t), MVFIT_OK);
  EXPECT(mvfit_tracker_refine(NULL, t, 0, 0, 1), MVFIT_EINVAL);
  mvfit_tracker_free(t);
}

static void tracker_set_take_param(const sweep_fixture *fx) {
  double before = 0, after = 0;
  assert_int_equal(mvfit_tracker_get_take_param(&before, fx->tracker, MVFIT_TAKE_PARAM_POSE_PRIOR), MVFIT_OK);
  EXPECT(mvfit_tracker_set_take_param(NULL, MVFIT_TAKE_PARAM_POSE_PRIOR, 1), MVFIT_EINVAL);
  EXPECT(mvfit_tracker_set_take_param(fx->tracker, -1, 1), MVFIT_EINVAL);
  EXPECT(mvfit_tracker_set_take_param(fx->tracker, 20, 1), MVFIT_EINVAL);
  EXPECT(mvfit_tracker_set_take_param(fx->tracker, MVFIT_TAKE_PARAM_POSE_PRIOR, NAN), MVFIT_EINVAL);
  EXPECT(mvfit_tracker_set_take_param(fx->tracker, MVFIT_TAKE_PARAM_POSE_PRIOR, INFINITY), MVFIT_EINVAL);
  EXPECT(mvfit_tracker_set_take_param(fx->tracker, MVFIT_TAKE_PARAM_POSE_PRIOR, -1), MVFIT_EINVAL);
  EXPECT(mvfit_tracker_set_take_param(fx->tracker, MVFIT_TAKE_PARAM_MAX_ITER, 2.5), MVFIT_EINVAL);
  assert_int_equal(mvfit_tracker_get_take_param(&after, fx->tracker, MVFIT_TAKE_PARAM_POSE_PRIOR), MVFIT_OK);
  assert_true(after == before);
}

static void tracker_get_take_param(const sweep_fixture *fx) {
  double v = -3;
  EXPECT(mvfit_tracker_get_take_param(NULL, fx->tracker, 0), MVFIT_EINVAL);
  EXPECT(mvfit_tracker_get_take_param(&v, NULL, 0), MVFIT_EINVAL);
  EXPECT(mvfit_tracker_get_take_param(&v, fx->tracker, -1), MVFIT_EINVAL);
  EXPECT(mvfit_tracker_get_take_param(&v, fx->tracker, 99), MVFIT_EINVAL);
  assert_true(v == -3);
}

static void tracker_release(const sweep_fixture *fx) {
  EXPECT(mvfit_tracker_release(NULL, 0), MVFIT_EINVAL);
  EXPECT_OK(mvfit_tracker_release(fx->tracker, 0)); /* nothing before frame 0 */
  mvfit_track_info ti;
  ti.version = MVFIT_TRACK_INFO_VERSION;
  assert_int_equal(mvfit_tracker_track(&ti, fx->tracker, 0), MVFIT_OK);
  assert_int_equal(ti.frames_fitted, 1);
}

const sweep_entry sweep_multi[] = {
    {"mvfit_tracker_options_init", tracker_options_init},
    {"mvfit_tracker_new", tracker_new},
    {"mvfit_tracker_free", tracker_free},
    {"mvfit_tracker_add_frame", tracker_add_frame},
    {"mvfit_tracker_num_frames", tracker_num_frames},
    {"mvfit_tracker_observed", tracker_observed},
    {"mvfit_tracker_ids", tracker_ids},
    {"mvfit_tracker_assignment", tracker_assignment},
    {"mvfit_tracker_track", tracker_track},
    {"mvfit_tracker_track_points", tracker_track_points},
    {"mvfit_tracker_track_detections", tracker_track_detections},
    {"mvfit_tracker_track_result", tracker_track_result},
    {"mvfit_tracker_refine", tracker_refine},
    {"mvfit_tracker_set_take_param", tracker_set_take_param},
    {"mvfit_tracker_get_take_param", tracker_get_take_param},
    {"mvfit_tracker_release", tracker_release},
    {NULL, NULL},
};
