/* Sweep entries of mvfit/keypoints.h (the fixture's sequence: 2 views, 1 frame,
 * 3 keypoints, one person per view). */
#include "sweep/sweep.h"

static void keypoint_read_options_init(const sweep_fixture *fx) {
  (void)fx;
  mvfit_keypoint_read_options o;
  EXPECT(mvfit_keypoint_read_options_init(NULL, MVFIT_KEYPOINT_READ_OPTIONS_VERSION), MVFIT_EINVAL);
  EXPECT(mvfit_keypoint_read_options_init(&o, 0), MVFIT_EVERSION);
  EXPECT(mvfit_keypoint_read_options_init(&o, MVFIT_KEYPOINT_READ_OPTIONS_VERSION + 1), MVFIT_EVERSION);
}

static void keypoints_read_file(const sweep_fixture *fx) {
  const char *file = sweep_path(fx, "seq/a/a_000000000000_keypoints.json");
  double buf[9];
  uint32_t np = 0, nk = 0;
  mvfit_keypoint_read_options o = MVFIT_KEYPOINT_READ_OPTIONS_INIT;
  sweep_fill(buf, 9);
  EXPECT(mvfit_keypoints_read_file(buf, 9, &np, &nk, NULL, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_keypoints_read_file(NULL, 9, &np, &nk, file, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_keypoints_read_file(buf, 8, &np, &nk, file, NULL), MVFIT_EBUFSIZE);
  assert_true(np == 1 && nk == 3); /* the counts come back with the error */
  EXPECT(mvfit_keypoints_read_file(NULL, 0, NULL, NULL, file, NULL), MVFIT_EBUFSIZE);
  EXPECT(mvfit_keypoints_read_file(buf, 9, &np, &nk, sweep_path(fx, "none.json"), NULL), MVFIT_EIO);
  o.version = 0;
  EXPECT(mvfit_keypoints_read_file(buf, 9, &np, &nk, file, &o), MVFIT_EVERSION);
  o = (mvfit_keypoint_read_options)MVFIT_KEYPOINT_READ_OPTIONS_INIT;
  o.format = MVFIT_KEYPOINTS_MMPOSE + 1;
  EXPECT(mvfit_keypoints_read_file(buf, 9, &np, &nk, file, &o), MVFIT_EINVAL);
  UNTOUCHED(buf, 9);
}

static void keypoint_sequence_read(const sweep_fixture *fx) {
  mvfit_keypoint_sequence *s = NULL;
  const char *dirs[2] = {sweep_path(fx, "seq/a"), NULL};
  EXPECT(mvfit_keypoint_sequence_read(NULL, dirs, 1, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_keypoint_sequence_read(&s, NULL, 1, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_keypoint_sequence_read(&s, dirs, 0, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_keypoint_sequence_read(&s, dirs, 2, NULL), MVFIT_EINVAL); /* dirs[1] NULL */
  dirs[1] = sweep_path(fx, "none");
  EXPECT(mvfit_keypoint_sequence_read(&s, dirs, 2, NULL), MVFIT_EIO);
  mvfit_keypoint_read_options o = MVFIT_KEYPOINT_READ_OPTIONS_INIT;
  o.version = 0;
  EXPECT(mvfit_keypoint_sequence_read(&s, dirs, 1, &o), MVFIT_EVERSION);
  assert_null(s);
}

static void keypoint_sequence_read_root(const sweep_fixture *fx) {
  mvfit_keypoint_sequence *s = NULL;
  EXPECT(mvfit_keypoint_sequence_read_root(NULL, sweep_path(fx, "seq"), NULL), MVFIT_EINVAL);
  EXPECT(mvfit_keypoint_sequence_read_root(&s, NULL, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_keypoint_sequence_read_root(&s, sweep_path(fx, "none"), NULL), MVFIT_EIO);
  EXPECT(mvfit_keypoint_sequence_read_root(&s, sweep_path(fx, "seq/a"), NULL), MVFIT_ENODATA); /* no sub-folders */
  assert_null(s);
}

static void keypoint_sequence_free(const sweep_fixture *fx) {
  (void)fx;
  mvfit_keypoint_sequence_free(NULL);
}

static void keypoint_sequence_num_views(const sweep_fixture *fx) {
  size_t n = 0;
  EXPECT(mvfit_keypoint_sequence_num_views(NULL, fx->seq), MVFIT_EINVAL);
  EXPECT(mvfit_keypoint_sequence_num_views(&n, NULL), MVFIT_EINVAL);
}

static void keypoint_sequence_num_frames(const sweep_fixture *fx) {
  size_t n = 0;
  EXPECT(mvfit_keypoint_sequence_num_frames(NULL, fx->seq), MVFIT_EINVAL);
  EXPECT(mvfit_keypoint_sequence_num_frames(&n, NULL), MVFIT_EINVAL);
}

static void keypoint_sequence_num_keypoints(const sweep_fixture *fx) {
  uint32_t n = 0;
  EXPECT(mvfit_keypoint_sequence_num_keypoints(NULL, fx->seq), MVFIT_EINVAL);
  EXPECT(mvfit_keypoint_sequence_num_keypoints(&n, NULL), MVFIT_EINVAL);
}

static void keypoint_sequence_camera_name(const sweep_fixture *fx) {
  const char *s = NULL;
  EXPECT(mvfit_keypoint_sequence_camera_name(NULL, fx->seq, 0), MVFIT_EINVAL);
  EXPECT(mvfit_keypoint_sequence_camera_name(&s, NULL, 0), MVFIT_EINVAL);
  EXPECT(mvfit_keypoint_sequence_camera_name(&s, fx->seq, 2), MVFIT_EINVAL);
}

static void keypoint_sequence_frame_number(const sweep_fixture *fx) {
  int64_t f = -5;
  EXPECT(mvfit_keypoint_sequence_frame_number(NULL, fx->seq, 0), MVFIT_EINVAL);
  EXPECT(mvfit_keypoint_sequence_frame_number(&f, NULL, 0), MVFIT_EINVAL);
  EXPECT(mvfit_keypoint_sequence_frame_number(&f, fx->seq, 1), MVFIT_EINVAL);
  assert_true(f == -5);
}

static void keypoint_sequence_num_people(const sweep_fixture *fx) {
  uint32_t n = 0;
  EXPECT(mvfit_keypoint_sequence_num_people(NULL, fx->seq, 0, 0), MVFIT_EINVAL);
  EXPECT(mvfit_keypoint_sequence_num_people(&n, NULL, 0, 0), MVFIT_EINVAL);
  EXPECT(mvfit_keypoint_sequence_num_people(&n, fx->seq, 1, 0), MVFIT_EINVAL);
  EXPECT(mvfit_keypoint_sequence_num_people(&n, fx->seq, 0, 2), MVFIT_EINVAL);
}

static void keypoint_sequence_person(const sweep_fixture *fx) {
  double buf[9];
  sweep_fill(buf, 9);
  EXPECT(mvfit_keypoint_sequence_person(NULL, 9, fx->seq, 0, 0, 0), MVFIT_EINVAL);
  EXPECT(mvfit_keypoint_sequence_person(buf, 9, NULL, 0, 0, 0), MVFIT_EINVAL);
  EXPECT(mvfit_keypoint_sequence_person(buf, 9, fx->seq, 1, 0, 0), MVFIT_EINVAL);
  EXPECT(mvfit_keypoint_sequence_person(buf, 9, fx->seq, 0, 2, 0), MVFIT_EINVAL);
  EXPECT(mvfit_keypoint_sequence_person(buf, 9, fx->seq, 0, 0, 1), MVFIT_EINVAL);
  EXPECT(mvfit_keypoint_sequence_person(buf, 8, fx->seq, 0, 0, 0), MVFIT_EBUFSIZE);
  UNTOUCHED(buf, 9);
}

static void keypoint_sequence_frame(const sweep_fixture *fx) {
  double buf[18];
  int32_t person[2] = {0, -2};
  sweep_fill(buf, 18);
  EXPECT(mvfit_keypoint_sequence_frame(NULL, 18, fx->seq, 0, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_keypoint_sequence_frame(buf, 18, NULL, 0, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_keypoint_sequence_frame(buf, 18, fx->seq, 1, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_keypoint_sequence_frame(buf, 18, fx->seq, 0, person), MVFIT_EINVAL); /* -2 */
  person[1] = 1;
  EXPECT(mvfit_keypoint_sequence_frame(buf, 18, fx->seq, 0, person), MVFIT_EINVAL); /* only person 0 */
  EXPECT(mvfit_keypoint_sequence_frame(buf, 17, fx->seq, 0, NULL), MVFIT_EBUFSIZE);
  UNTOUCHED(buf, 18);
}

static void select_options_init(const sweep_fixture *fx) {
  (void)fx;
  mvfit_select_options o;
  EXPECT(mvfit_select_options_init(NULL, MVFIT_SELECT_OPTIONS_VERSION), MVFIT_EINVAL);
  EXPECT(mvfit_select_options_init(&o, 0), MVFIT_EVERSION);
  EXPECT(mvfit_select_options_init(&o, MVFIT_SELECT_OPTIONS_VERSION + 1), MVFIT_EVERSION);
}

/* Select options every selection function must reject, with their codes. */
static size_t bad_select_options(mvfit_select_options out[8], int codes[8]) {
  size_t n = 0;
  for (int k = 0; k < 8; ++k) out[k] = (mvfit_select_options)MVFIT_SELECT_OPTIONS_INIT, codes[k] = MVFIT_EINVAL;
  codes[n] = MVFIT_EVERSION;
  out[n++].version = 0;
  out[n++].max_error_px = NAN;
  out[n++].max_error_px = 0;
  out[n++].track_px_per_m = NAN;
  out[n++].min_keypoints = -1;
  out[n++].max_seeds = 0;
  out[n++].triangulation.min_views = 1;
  codes[n] = MVFIT_EVERSION;
  out[n++].triangulation.version = 0;
  return n;
}

static void keypoint_sequence_select_frame(const sweep_fixture *fx) {
  double buf[18];
  int32_t person[2];
  double err;
  mvfit_select_options bad[8];
  int codes[8];
  sweep_fill(buf, 18);
  EXPECT(mvfit_keypoint_sequence_select_frame(NULL, 18, person, &err, fx->seq, 0, fx->rig, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_keypoint_sequence_select_frame(buf, 18, person, &err, NULL, 0, fx->rig, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_keypoint_sequence_select_frame(buf, 18, person, &err, fx->seq, 0, NULL, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_keypoint_sequence_select_frame(buf, 18, person, &err, fx->seq, 1, fx->rig, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_keypoint_sequence_select_frame(buf, 17, person, &err, fx->seq, 0, fx->rig, NULL), MVFIT_EBUFSIZE);
  const size_t nb = bad_select_options(bad, codes);
  for (size_t k = 0; k < nb; ++k)
    EXPECT(mvfit_keypoint_sequence_select_frame(buf, 18, person, &err, fx->seq, 0, fx->rig, &bad[k]), codes[k]);
  UNTOUCHED(buf, 18);
}

static void keypoint_sequence_select_all(const sweep_fixture *fx) {
  int32_t person[2] = {7, 7};
  double err = -1;
  mvfit_select_options bad[8];
  int codes[8];
  EXPECT(mvfit_keypoint_sequence_select_all(NULL, 2, &err, fx->seq, fx->rig, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_keypoint_sequence_select_all(person, 2, &err, NULL, fx->rig, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_keypoint_sequence_select_all(person, 2, &err, fx->seq, NULL, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_keypoint_sequence_select_all(person, 1, &err, fx->seq, fx->rig, NULL), MVFIT_EBUFSIZE);
  const size_t nb = bad_select_options(bad, codes);
  for (size_t k = 0; k < nb; ++k)
    EXPECT(mvfit_keypoint_sequence_select_all(person, 2, &err, fx->seq, fx->rig, &bad[k]), codes[k]);
  assert_true(person[0] == 7 && person[1] == 7 && err == -1);
}

static void keypoint_index_open(const sweep_fixture *fx) {
  mvfit_keypoint_index *i = NULL;
  const char *dirs[2] = {sweep_path(fx, "seq/a"), NULL};
  EXPECT(mvfit_keypoint_index_open(NULL, dirs, 1, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_keypoint_index_open(&i, NULL, 1, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_keypoint_index_open(&i, dirs, 0, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_keypoint_index_open(&i, dirs, 2, NULL), MVFIT_EINVAL); /* dirs[1] NULL */
  dirs[1] = sweep_path(fx, "none");
  EXPECT(mvfit_keypoint_index_open(&i, dirs, 2, NULL), MVFIT_EIO);
  mvfit_keypoint_read_options o = MVFIT_KEYPOINT_READ_OPTIONS_INIT;
  o.version = 0;
  EXPECT(mvfit_keypoint_index_open(&i, dirs, 1, &o), MVFIT_EVERSION);
  assert_null(i);
}

static mvfit_keypoint_index *fixture_index(const sweep_fixture *fx) {
  const char *dirs[2] = {sweep_path(fx, "seq/a"), sweep_path(fx, "seq/b")};
  mvfit_keypoint_index *i = NULL;
  assert_int_equal(mvfit_keypoint_index_open(&i, dirs, 2, NULL), MVFIT_OK);
  return i;
}

static void keypoint_index_free(const sweep_fixture *fx) {
  (void)fx;
  mvfit_keypoint_index_free(NULL);
}

static void keypoint_index_num_frames(const sweep_fixture *fx) {
  mvfit_keypoint_index *i = fixture_index(fx);
  size_t n = 7;
  EXPECT(mvfit_keypoint_index_num_frames(NULL, i), MVFIT_EINVAL);
  EXPECT(mvfit_keypoint_index_num_frames(&n, NULL), MVFIT_EINVAL);
  assert_true(n == 7);
  mvfit_keypoint_index_free(i);
}

static void keypoint_index_frame_number(const sweep_fixture *fx) {
  mvfit_keypoint_index *i = fixture_index(fx);
  int64_t n = 7;
  EXPECT(mvfit_keypoint_index_frame_number(NULL, i, 0), MVFIT_EINVAL);
  EXPECT(mvfit_keypoint_index_frame_number(&n, NULL, 0), MVFIT_EINVAL);
  EXPECT(mvfit_keypoint_index_frame_number(&n, i, 1), MVFIT_EINVAL);
  EXPECT(mvfit_keypoint_index_frame_number(&n, i, SIZE_MAX), MVFIT_EINVAL);
  assert_true(n == 7);
  mvfit_keypoint_index_free(i);
}

static void keypoint_index_read(const sweep_fixture *fx) {
  mvfit_keypoint_index *i = fixture_index(fx);
  mvfit_keypoint_sequence *s = NULL;
  EXPECT(mvfit_keypoint_index_read(NULL, i, 0, 1), MVFIT_EINVAL);
  EXPECT(mvfit_keypoint_index_read(&s, NULL, 0, 1), MVFIT_EINVAL);
  EXPECT(mvfit_keypoint_index_read(&s, i, 0, 2), MVFIT_EINVAL);
  EXPECT(mvfit_keypoint_index_read(&s, i, 2, 0), MVFIT_EINVAL);
  EXPECT(mvfit_keypoint_index_read(&s, i, 1, SIZE_MAX), MVFIT_EINVAL); /* no wrap-around */
  assert_null(s);
  mvfit_keypoint_index_free(i);
}

static void person_selector_new(const sweep_fixture *fx) {
  mvfit_person_selector *p = NULL;
  mvfit_select_options bad[8];
  int codes[8];
  EXPECT(mvfit_person_selector_new(NULL, fx->rig, 3, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_person_selector_new(&p, NULL, 3, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_person_selector_new(&p, fx->rig, 0, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_person_selector_new(&p, fx->rig, SIZE_MAX, NULL), MVFIT_EINVAL);
  const size_t nb = bad_select_options(bad, codes);
  for (size_t k = 0; k < nb; ++k) EXPECT(mvfit_person_selector_new(&p, fx->rig, 3, &bad[k]), codes[k]);
  assert_null(p);
}

static void person_selector_free(const sweep_fixture *fx) {
  (void)fx;
  mvfit_person_selector_free(NULL);
}

static void person_selector_select(const sweep_fixture *fx) {
  mvfit_person_selector *p = NULL, *p4 = NULL;
  assert_int_equal(mvfit_person_selector_new(&p, fx->rig, 3, NULL), MVFIT_OK);
  assert_int_equal(mvfit_person_selector_new(&p4, fx->rig, 4, NULL), MVFIT_OK);
  double buf[18], pts[9], track[9], err;
  mvfit_triangulated_info info[3];
  int32_t person[2];
  sweep_fill(buf, 18);
  sweep_fill(pts, 9);
  EXPECT(mvfit_person_selector_select(NULL, 18, person, &err, pts, info, track, 3, p, fx->seq, 0, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_person_selector_select(buf, 18, person, &err, NULL, info, track, 3, p, fx->seq, 0, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_person_selector_select(buf, 18, person, &err, pts, info, track, 3, NULL, fx->seq, 0, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_person_selector_select(buf, 18, person, &err, pts, info, track, 3, p, NULL, 0, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_person_selector_select(buf, 18, person, &err, pts, info, track, 3, p, fx->seq, 1, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_person_selector_select(buf, 18, person, &err, pts, info, track, 3, p4, fx->seq, 0, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_person_selector_select(buf, 17, person, &err, pts, info, track, 3, p, fx->seq, 0, NULL), MVFIT_EBUFSIZE);
  EXPECT(mvfit_person_selector_select(buf, 18, person, &err, pts, info, track, 2, p, fx->seq, 0, NULL), MVFIT_EBUFSIZE);
  UNTOUCHED(buf, 18);
  UNTOUCHED(pts, 9);
  mvfit_person_selector_free(p);
  mvfit_person_selector_free(p4);
}

const sweep_entry sweep_keypoints[] = {
    {"mvfit_keypoint_read_options_init", keypoint_read_options_init},
    {"mvfit_keypoints_read_file", keypoints_read_file},
    {"mvfit_keypoint_sequence_read", keypoint_sequence_read},
    {"mvfit_keypoint_sequence_read_root", keypoint_sequence_read_root},
    {"mvfit_keypoint_sequence_free", keypoint_sequence_free},
    {"mvfit_keypoint_sequence_num_views", keypoint_sequence_num_views},
    {"mvfit_keypoint_sequence_num_frames", keypoint_sequence_num_frames},
    {"mvfit_keypoint_sequence_num_keypoints", keypoint_sequence_num_keypoints},
    {"mvfit_keypoint_sequence_camera_name", keypoint_sequence_camera_name},
    {"mvfit_keypoint_sequence_frame_number", keypoint_sequence_frame_number},
    {"mvfit_keypoint_sequence_num_people", keypoint_sequence_num_people},
    {"mvfit_keypoint_sequence_person", keypoint_sequence_person},
    {"mvfit_keypoint_sequence_frame", keypoint_sequence_frame},
    {"mvfit_select_options_init", select_options_init},
    {"mvfit_keypoint_sequence_select_frame", keypoint_sequence_select_frame},
    {"mvfit_keypoint_sequence_select_all", keypoint_sequence_select_all},
    {"mvfit_keypoint_index_open", keypoint_index_open},
    {"mvfit_keypoint_index_free", keypoint_index_free},
    {"mvfit_keypoint_index_num_frames", keypoint_index_num_frames},
    {"mvfit_keypoint_index_frame_number", keypoint_index_frame_number},
    {"mvfit_keypoint_index_read", keypoint_index_read},
    {"mvfit_person_selector_new", person_selector_new},
    {"mvfit_person_selector_free", person_selector_free},
    {"mvfit_person_selector_select", person_selector_select},
    {NULL, NULL},
};
