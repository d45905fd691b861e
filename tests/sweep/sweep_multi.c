/* Sweep entries of mvfit/multi.h (the multi-person tracker). Each entry makes
 * its own tracker from the fixture's rig and fitter. */
#include "sweep/sweep.h"

static mvfit_tracker *new_tracker(const sweep_fixture *fx) {
  mvfit_tracker *t = NULL;
  assert_int_equal(mvfit_tracker_new(&t, fx->rig, fx->fitter, NULL), MVFIT_OK);
  return t;
}

/* One empty frame: nobody in either view. */
static void add_empty(mvfit_tracker *t) {
  const size_t people[2] = {0, 0};
  assert_int_equal(mvfit_tracker_add_frame(NULL, t, NULL, people, 2, 24), MVFIT_OK);
}

static void tracker_options_init(const sweep_fixture *fx) {
  (void)fx;
  mvfit_tracker_options o;
  EXPECT(mvfit_tracker_options_init(NULL, MVFIT_TRACKER_OPTIONS_VERSION), MVFIT_EINVAL);
  EXPECT(mvfit_tracker_options_init(&o, 0), MVFIT_EVERSION);
  EXPECT(mvfit_tracker_options_init(&o, MVFIT_TRACKER_OPTIONS_VERSION + 1), MVFIT_EVERSION);
  EXPECT_OK(mvfit_tracker_options_init(&o, MVFIT_TRACKER_OPTIONS_VERSION));
}

static void tracker_new(const sweep_fixture *fx) {
  mvfit_tracker *t = (mvfit_tracker *)&t;
  mvfit_tracker_options o = MVFIT_TRACKER_OPTIONS_INIT;
  EXPECT(mvfit_tracker_new(NULL, fx->rig, fx->fitter, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_tracker_new(&t, NULL, fx->fitter, NULL), MVFIT_EINVAL);
  assert_null(t);
  EXPECT(mvfit_tracker_new(&t, fx->rig, NULL, NULL), MVFIT_EINVAL); /* fit without a fitter */
  o.version = 0;
  EXPECT(mvfit_tracker_new(&t, fx->rig, fx->fitter, &o), MVFIT_EVERSION);
  o = (mvfit_tracker_options)MVFIT_TRACKER_OPTIONS_INIT;
  o.min_views = 1;
  EXPECT(mvfit_tracker_new(&t, fx->rig, fx->fitter, &o), MVFIT_EINVAL);
  o = (mvfit_tracker_options)MVFIT_TRACKER_OPTIONS_INIT;
  o.epipolar_px = NAN;
  EXPECT(mvfit_tracker_new(&t, fx->rig, fx->fitter, &o), MVFIT_EINVAL);
  assert_null(t);
  EXPECT_OK(mvfit_tracker_new(&t, fx->rig, fx->fitter, NULL));
  mvfit_tracker_free(t);
}

static void tracker_free(const sweep_fixture *fx) {
  (void)fx;
  mvfit_tracker_free(NULL);
}

static void tracker_add_frame(const sweep_fixture *fx) {
  mvfit_tracker *t = new_tracker(fx);
  const size_t people[2] = {1, 0};
  double kp[24 * 3] = {0};
  mvfit_tracker_frame_summary s = {0};
  s.version = MVFIT_TRACKER_FRAME_SUMMARY_VERSION;
  EXPECT(mvfit_tracker_add_frame(&s, NULL, kp, people, 2, 24), MVFIT_EINVAL);
  EXPECT(mvfit_tracker_add_frame(&s, t, kp, NULL, 2, 24), MVFIT_EINVAL);
  EXPECT(mvfit_tracker_add_frame(&s, t, kp, people, 3, 24), MVFIT_EINVAL); /* not the rig's views */
  EXPECT(mvfit_tracker_add_frame(&s, t, NULL, people, 2, 24), MVFIT_EINVAL);
  EXPECT(mvfit_tracker_add_frame(&s, t, kp, people, 2, 25), MVFIT_ESHAPE);
  s.version = 99;
  EXPECT(mvfit_tracker_add_frame(&s, t, kp, people, 2, 24), MVFIT_EVERSION);
  s.version = MVFIT_TRACKER_FRAME_SUMMARY_VERSION;
  kp[0] = NAN; /* an absent keypoint: normal input */
  EXPECT_OK(mvfit_tracker_add_frame(&s, t, kp, people, 2, 24));
  assert_int_equal(s.detections, 1);
  mvfit_tracker_free(t);
}

static void tracker_num_frames(const sweep_fixture *fx) {
  mvfit_tracker *t = new_tracker(fx);
  size_t n = 9;
  EXPECT(mvfit_tracker_num_frames(NULL, t), MVFIT_EINVAL);
  EXPECT(mvfit_tracker_num_frames(&n, NULL), MVFIT_EINVAL);
  add_empty(t);
  EXPECT_OK(mvfit_tracker_num_frames(&n, t));
  assert_int_equal(n, 1);
  mvfit_tracker_free(t);
}

typedef int (*ids_fn)(int32_t *, size_t, size_t *, const mvfit_tracker *);

/* The one buffer protocol of the id lists, on a tracker with none. */
static void id_list(const sweep_fixture *fx, ids_fn fn) {
  mvfit_tracker *t = new_tracker(fx);
  int32_t ids[2] = {7, 7};
  size_t n = 5;
  EXPECT(fn(ids, 2, &n, NULL), MVFIT_EINVAL);
  EXPECT(fn(NULL, 2, &n, t), MVFIT_EINVAL);
  add_empty(t);
  EXPECT_OK(fn(NULL, 0, &n, t));
  assert_int_equal(n, 0);
  assert_int_equal(ids[0], 7);
  mvfit_tracker_free(t);
}

static void tracker_observed(const sweep_fixture *fx) { id_list(fx, mvfit_tracker_observed); }
static void tracker_ids(const sweep_fixture *fx) { id_list(fx, mvfit_tracker_ids); }

static void tracker_assignment(const sweep_fixture *fx) {
  mvfit_tracker *t = new_tracker(fx);
  const size_t people[2] = {1, 1};
  double kp[2 * 24 * 3] = {0};
  int32_t a[2] = {7, 7};
  size_t n = 0;
  assert_int_equal(mvfit_tracker_add_frame(NULL, t, kp, people, 2, 24), MVFIT_OK);
  EXPECT(mvfit_tracker_assignment(a, 2, &n, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_tracker_assignment(a, 1, &n, t), MVFIT_EBUFSIZE);
  assert_int_equal(n, 2);
  assert_int_equal(a[0], 7);
  EXPECT_OK(mvfit_tracker_assignment(a, 2, &n, t));
  assert_int_equal(a[0], -1); /* all-zero detections: nobody */
  mvfit_tracker_free(t);
}

static void tracker_track(const sweep_fixture *fx) {
  mvfit_tracker *t = new_tracker(fx);
  mvfit_track_info i = {0};
  i.version = MVFIT_TRACK_INFO_VERSION;
  EXPECT(mvfit_tracker_track(NULL, t, 0), MVFIT_EINVAL);
  EXPECT(mvfit_tracker_track(&i, NULL, 0), MVFIT_EINVAL);
  EXPECT(mvfit_tracker_track(&i, t, 0), MVFIT_ENOTFOUND);
  i.version = 0;
  EXPECT(mvfit_tracker_track(&i, t, 0), MVFIT_EVERSION);
  mvfit_tracker_free(t);
}

static void tracker_track_points(const sweep_fixture *fx) {
  mvfit_tracker *t = new_tracker(fx);
  double p[72];
  size_t n = 0;
  add_empty(t);
  EXPECT(mvfit_tracker_track_points(p, NULL, 24, &n, NULL, 0, 0), MVFIT_EINVAL);
  EXPECT(mvfit_tracker_track_points(p, NULL, 24, &n, t, 0, 0), MVFIT_ENOTFOUND);
  EXPECT(mvfit_tracker_track_points(p, NULL, 24, &n, t, -1, 0), MVFIT_ENOTFOUND);
  mvfit_tracker_free(t);
}

static void tracker_track_detections(const sweep_fixture *fx) {
  mvfit_tracker *t = new_tracker(fx);
  int32_t d[2];
  size_t n = 0;
  add_empty(t);
  EXPECT(mvfit_tracker_track_detections(d, 2, &n, NULL, 0, 0), MVFIT_EINVAL);
  EXPECT(mvfit_tracker_track_detections(d, 2, &n, t, 3, 0), MVFIT_ENOTFOUND);
  mvfit_tracker_free(t);
}

static void tracker_track_result(const sweep_fixture *fx) {
  mvfit_tracker *t = new_tracker(fx);
  mvfit_fit_result *r = (mvfit_fit_result *)&r;
  add_empty(t);
  EXPECT(mvfit_tracker_track_result(NULL, t, 0, 0), MVFIT_EINVAL);
  EXPECT(mvfit_tracker_track_result(&r, NULL, 0, 0), MVFIT_EINVAL);
  EXPECT(mvfit_tracker_track_result(&r, t, 0, 0), MVFIT_ENOTFOUND);
  assert_null(r);
  mvfit_tracker_free(t);
}

static void tracker_refine(const sweep_fixture *fx) {
  mvfit_tracker *t = new_tracker(fx);
  add_empty(t);
  EXPECT(mvfit_tracker_refine(NULL, NULL, 0, 0, 1), MVFIT_EINVAL);
  EXPECT(mvfit_tracker_refine(NULL, t, 0, 0, 0), MVFIT_EINVAL); /* count 0 */
  EXPECT(mvfit_tracker_refine(NULL, t, 0, 0, 1), MVFIT_ENOTFOUND);
  mvfit_tracker_free(t);
}

static void tracker_set_take_param(const sweep_fixture *fx) {
  mvfit_tracker *t = new_tracker(fx);
  EXPECT(mvfit_tracker_set_take_param(NULL, MVFIT_TAKE_PARAM_POSE_VELOCITY, 1), MVFIT_EINVAL);
  EXPECT(mvfit_tracker_set_take_param(t, -1, 1), MVFIT_EINVAL);
  EXPECT(mvfit_tracker_set_take_param(t, MVFIT_TAKE_PARAM_POSE_VELOCITY, NAN), MVFIT_EINVAL);
  EXPECT(mvfit_tracker_set_take_param(t, MVFIT_TAKE_PARAM_POSE_VELOCITY, -1), MVFIT_EINVAL);
  mvfit_tracker_free(t);
}

static void tracker_get_take_param(const sweep_fixture *fx) {
  mvfit_tracker *t = new_tracker(fx);
  double v = 0;
  EXPECT(mvfit_tracker_get_take_param(NULL, t, MVFIT_TAKE_PARAM_POSE_VELOCITY), MVFIT_EINVAL);
  EXPECT(mvfit_tracker_get_take_param(&v, NULL, MVFIT_TAKE_PARAM_POSE_VELOCITY), MVFIT_EINVAL);
  EXPECT(mvfit_tracker_get_take_param(&v, t, 9999), MVFIT_EINVAL);
  EXPECT_OK(mvfit_tracker_get_take_param(&v, t, MVFIT_TAKE_PARAM_POSE_VELOCITY));
  mvfit_tracker_free(t);
}

static void tracker_release(const sweep_fixture *fx) {
  mvfit_tracker *t = new_tracker(fx);
  add_empty(t);
  EXPECT(mvfit_tracker_release(NULL, 0), MVFIT_EINVAL);
  EXPECT_OK(mvfit_tracker_release(t, 1));
  mvfit_tracker_free(t);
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
