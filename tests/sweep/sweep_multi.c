/* Sweep entries of mvfit/multi.h. A tracker with no track yet: every id is
 * unknown, which is what a caller with a stale id meets. */
#include "sweep/sweep.h"

static mvfit_tracker *tracker(const sweep_fixture *fx) {
  mvfit_tracker *t = NULL;
  assert_int_equal(mvfit_tracker_new(&t, fx->rig, fx->fitter, NULL), MVFIT_OK);
  return t;
}

static void tracker_options_init(const sweep_fixture *fx) {
  (void)fx;
  mvfit_tracker_options o;
  EXPECT(mvfit_tracker_options_init(NULL, MVFIT_TRACKER_OPTIONS_VERSION), MVFIT_EINVAL);
  EXPECT(mvfit_tracker_options_init(&o, 0), MVFIT_EVERSION);
  EXPECT(mvfit_tracker_options_init(&o, MVFIT_TRACKER_OPTIONS_VERSION + 1), MVFIT_EVERSION);
}

static void tracker_new(const sweep_fixture *fx) {
  mvfit_tracker *t = (mvfit_tracker *)&t; /* must be reset on failure */
  mvfit_tracker_options o = MVFIT_TRACKER_OPTIONS_INIT;
  EXPECT(mvfit_tracker_new(NULL, fx->rig, fx->fitter, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_tracker_new(&t, NULL, fx->fitter, NULL), MVFIT_EINVAL);
  assert_null(t);
  EXPECT(mvfit_tracker_new(&t, fx->rig, NULL, NULL), MVFIT_EINVAL); /* fit without a fitter */
  o.num_keypoints = 5;                                             /* the fitter's layout has 24 */
  EXPECT(mvfit_tracker_new(&t, fx->rig, fx->fitter, &o), MVFIT_EINVAL);
  o = (mvfit_tracker_options)MVFIT_TRACKER_OPTIONS_INIT;
  o.fps = NAN;
  EXPECT(mvfit_tracker_new(&t, fx->rig, fx->fitter, &o), MVFIT_EINVAL);
  o = (mvfit_tracker_options)MVFIT_TRACKER_OPTIONS_INIT;
  o.min_views = 1;
  EXPECT(mvfit_tracker_new(&t, fx->rig, fx->fitter, &o), MVFIT_EINVAL);
  o = (mvfit_tracker_options)MVFIT_TRACKER_OPTIONS_INIT;
  o.version = 0;
  EXPECT(mvfit_tracker_new(&t, fx->rig, fx->fitter, &o), MVFIT_EVERSION);
  assert_null(t);
}

static void tracker_free(const sweep_fixture *fx) {
  (void)fx;
  mvfit_tracker_free(NULL);
}

static void tracker_add_frame(const sweep_fixture *fx) {
  mvfit_tracker *t = tracker(fx);
  double kp[2 * 24 * 3] = {0};
  size_t people[2] = {1, 1};
  mvfit_tracker_frame_summary s;
  memset(&s, 0, sizeof s);
  s.version = MVFIT_TRACKER_FRAME_SUMMARY_VERSION;
  EXPECT(mvfit_tracker_add_frame(&s, NULL, kp, people, 2, 24), MVFIT_EINVAL);
  EXPECT(mvfit_tracker_add_frame(&s, t, kp, NULL, 2, 24), MVFIT_EINVAL);
  EXPECT(mvfit_tracker_add_frame(&s, t, kp, people, 3, 24), MVFIT_EINVAL);
  EXPECT(mvfit_tracker_add_frame(&s, t, NULL, people, 2, 24), MVFIT_EINVAL);
  EXPECT(mvfit_tracker_add_frame(&s, t, kp, people, 2, 25), MVFIT_ESHAPE);
  s.version = 0;
  EXPECT(mvfit_tracker_add_frame(&s, t, kp, people, 2, 24), MVFIT_EVERSION);
  size_t n = 9;
  assert_int_equal(mvfit_tracker_num_frames(&n, t), MVFIT_OK);
  assert_int_equal(n, 0); /* nothing was added */
  mvfit_tracker_free(t);
}

static void tracker_num_frames(const sweep_fixture *fx) {
  mvfit_tracker *t = tracker(fx);
  size_t n = 0;
  EXPECT(mvfit_tracker_num_frames(NULL, t), MVFIT_EINVAL);
  EXPECT(mvfit_tracker_num_frames(&n, NULL), MVFIT_EINVAL);
  mvfit_tracker_free(t);
}

/* The three id lists share the buffer protocol; a frame with two people makes
 * the detections list non-empty. */
typedef int (*id_list_fn)(int32_t *, size_t, size_t *, const mvfit_tracker *);

static void id_list(const sweep_fixture *fx, id_list_fn f, int with_frame) {
  mvfit_tracker *t = tracker(fx);
  int32_t out[4] = {99, 99, 99, 99};
  size_t n = 7;
  if (with_frame) {
    double kp[2 * 24 * 3] = {0};
    size_t people[2] = {1, 1};
    assert_int_equal(mvfit_tracker_add_frame(NULL, t, kp, people, 2, 24), MVFIT_OK);
  }
  EXPECT(f(out, 4, &n, NULL), MVFIT_EINVAL);
  EXPECT(f(NULL, 4, &n, t), MVFIT_EINVAL);
  if (with_frame) {
    EXPECT(f(out, 1, &n, t), MVFIT_EBUFSIZE);
    assert_int_equal(n, 2);
  }
  for (int i = 0; i < 4; ++i) assert_int_equal(out[i], 99);
  mvfit_tracker_free(t);
}

static void tracker_observed(const sweep_fixture *fx) { id_list(fx, mvfit_tracker_observed, 0); }
static void tracker_ids(const sweep_fixture *fx) { id_list(fx, mvfit_tracker_ids, 0); }
static void tracker_assignment(const sweep_fixture *fx) { id_list(fx, mvfit_tracker_assignment, 1); }

static void tracker_track(const sweep_fixture *fx) {
  mvfit_tracker *t = tracker(fx);
  mvfit_track_info i;
  memset(&i, 0, sizeof i);
  i.version = MVFIT_TRACK_INFO_VERSION;
  EXPECT(mvfit_tracker_track(NULL, t, 0), MVFIT_EINVAL);
  EXPECT(mvfit_tracker_track(&i, NULL, 0), MVFIT_EINVAL);
  EXPECT(mvfit_tracker_track(&i, t, 0), MVFIT_ENOTFOUND);
  EXPECT(mvfit_tracker_track(&i, t, -1), MVFIT_ENOTFOUND);
  mvfit_tracker_free(t);
}

static void tracker_track_points(const sweep_fixture *fx) {
  mvfit_tracker *t = tracker(fx);
  double p[72];
  size_t n = 0;
  sweep_fill(p, 72);
  EXPECT(mvfit_tracker_track_points(p, NULL, 24, &n, NULL, 0, 0), MVFIT_EINVAL);
  EXPECT(mvfit_tracker_track_points(p, NULL, 24, &n, t, 0, 0), MVFIT_ENOTFOUND);
  EXPECT(mvfit_tracker_track_points(p, NULL, 24, &n, t, INT32_MAX, SIZE_MAX), MVFIT_ENOTFOUND);
  UNTOUCHED(p, 72);
  mvfit_tracker_free(t);
}

static void tracker_track_detections(const sweep_fixture *fx) {
  mvfit_tracker *t = tracker(fx);
  int32_t d[2] = {99, 99};
  size_t n = 0;
  EXPECT(mvfit_tracker_track_detections(d, 2, &n, NULL, 0, 0), MVFIT_EINVAL);
  EXPECT(mvfit_tracker_track_detections(d, 2, &n, t, 0, 0), MVFIT_ENOTFOUND);
  assert_int_equal(d[0], 99);
  assert_int_equal(d[1], 99);
  mvfit_tracker_free(t);
}

static void tracker_track_result(const sweep_fixture *fx) {
  mvfit_tracker *t = tracker(fx);
  mvfit_fit_result *r = (mvfit_fit_result *)&r;
  EXPECT(mvfit_tracker_track_result(NULL, t, 0, 0), MVFIT_EINVAL);
  EXPECT(mvfit_tracker_track_result(&r, NULL, 0, 0), MVFIT_EINVAL);
  assert_null(r);
  EXPECT(mvfit_tracker_track_result(&r, t, 0, 0), MVFIT_ENOTFOUND);
  assert_null(r);
  mvfit_tracker_free(t);
}

static void tracker_refine(const sweep_fixture *fx) {
  mvfit_tracker *t = tracker(fx);
  EXPECT(mvfit_tracker_refine(NULL, NULL, 0, 0, 1), MVFIT_EINVAL);
  EXPECT(mvfit_tracker_refine(NULL, t, 0, 0, 0), MVFIT_EINVAL); /* count 0 */
  EXPECT(mvfit_tracker_refine(NULL, t, 0, 0, 1), MVFIT_ENOTFOUND);
  mvfit_tracker_free(t);
}

static void tracker_set_take_param(const sweep_fixture *fx) {
  mvfit_tracker *t = tracker(fx);
  EXPECT(mvfit_tracker_set_take_param(NULL, MVFIT_TAKE_PARAM_SHAPE, 1.0), MVFIT_EINVAL);
  EXPECT(mvfit_tracker_set_take_param(t, -1, 1.0), MVFIT_EINVAL);
  EXPECT(mvfit_tracker_set_take_param(t, 9999, 1.0), MVFIT_EINVAL);
  EXPECT(mvfit_tracker_set_take_param(t, MVFIT_TAKE_PARAM_SHAPE, NAN), MVFIT_EINVAL);
  EXPECT(mvfit_tracker_set_take_param(t, MVFIT_TAKE_PARAM_SHAPE, -1.0), MVFIT_EINVAL);
  mvfit_tracker_free(t);
}

static void tracker_get_take_param(const sweep_fixture *fx) {
  mvfit_tracker *t = tracker(fx);
  double v = 42;
  EXPECT(mvfit_tracker_get_take_param(NULL, t, MVFIT_TAKE_PARAM_SHAPE), MVFIT_EINVAL);
  EXPECT(mvfit_tracker_get_take_param(&v, NULL, MVFIT_TAKE_PARAM_SHAPE), MVFIT_EINVAL);
  EXPECT(mvfit_tracker_get_take_param(&v, t, 9999), MVFIT_EINVAL);
  assert_true(v == 42);
  mvfit_tracker_free(t);
}

static void tracker_release(const sweep_fixture *fx) {
  (void)fx;
  EXPECT(mvfit_tracker_release(NULL, 0), MVFIT_EINVAL);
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
