/* Sweep entries of mvfit/export.h's take exports: BVH, point tables (.trc, CSV)
 * and virtual markers. Every rejected call must also leave no file. */
#include <unistd.h>

#include "sweep/sweep.h"

static void no_file(const char *path, int line) {
  if (access(path, F_OK) == 0) fail_msg("line %d: %s left %s behind", line, sweep_current, path);
}
#define NO_FILE(p) no_file((p), __LINE__)

static void bvh_options_init(const sweep_fixture *fx) {
  (void)fx;
  mvfit_bvh_options o;
  EXPECT(mvfit_bvh_options_init(NULL, MVFIT_BVH_OPTIONS_VERSION), MVFIT_EINVAL);
  EXPECT(mvfit_bvh_options_init(&o, 0), MVFIT_EVERSION);
  EXPECT(mvfit_bvh_options_init(&o, MVFIT_BVH_OPTIONS_VERSION + 1), MVFIT_EVERSION);
}

static void bvh_writer_new(const sweep_fixture *fx) {
  const char *p = sweep_path(fx, "bad.bvh");
  double betas[11] = {0};
  mvfit_bvh_writer *w = (mvfit_bvh_writer *)&betas; /* must be reset on failure */
  mvfit_bvh_options o = MVFIT_BVH_OPTIONS_INIT;
  EXPECT(mvfit_bvh_writer_new(NULL, p, fx->model, NULL, 0, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_bvh_writer_new(&w, NULL, fx->model, NULL, 0, NULL), MVFIT_EINVAL);
  assert_null(w);
  EXPECT(mvfit_bvh_writer_new(&w, p, NULL, NULL, 0, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_bvh_writer_new(&w, p, fx->model, NULL, 2, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_bvh_writer_new(&w, p, fx->model, betas, 11, NULL), MVFIT_EINVAL);
  betas[0] = NAN;
  EXPECT(mvfit_bvh_writer_new(&w, p, fx->model, betas, 1, NULL), MVFIT_ENONFINITE);
  o.version = 0;
  EXPECT(mvfit_bvh_writer_new(&w, p, fx->model, NULL, 0, &o), MVFIT_EVERSION);
  o = (mvfit_bvh_options)MVFIT_BVH_OPTIONS_INIT;
  o.fps = 0;
  EXPECT(mvfit_bvh_writer_new(&w, p, fx->model, NULL, 0, &o), MVFIT_EINVAL);
  o = (mvfit_bvh_options)MVFIT_BVH_OPTIONS_INIT;
  o.scale = NAN;
  EXPECT(mvfit_bvh_writer_new(&w, p, fx->model, NULL, 0, &o), MVFIT_EINVAL);
  assert_null(w);
  NO_FILE(p);
}

static void bvh_writer_add(const sweep_fixture *fx) {
  const char *p = sweep_path(fx, "add.bvh");
  double poses[2 * 72] = {0}, trans[6] = {0};
  mvfit_bvh_writer *w = NULL;
  EXPECT_OK(mvfit_bvh_writer_new(&w, p, fx->model, NULL, 0, NULL));
  EXPECT(mvfit_bvh_writer_add(NULL, poses, trans, 1), MVFIT_EINVAL);
  EXPECT(mvfit_bvh_writer_add(w, NULL, trans, 1), MVFIT_EINVAL);
  EXPECT(mvfit_bvh_writer_add(w, poses, NULL, 1), MVFIT_EINVAL);
  poses[72 + 40] = NAN; /* the second frame: the first is not added either */
  EXPECT(mvfit_bvh_writer_add(w, poses, trans, 2), MVFIT_ENONFINITE);
  poses[72 + 40] = 0;
  trans[5] = INFINITY;
  EXPECT(mvfit_bvh_writer_add(w, poses, trans, 2), MVFIT_ENONFINITE);
  assert_int_equal(mvfit_bvh_writer_finish(w), MVFIT_EINVAL); /* nothing was added */
  mvfit_error_clear();
  mvfit_bvh_writer_free(w);
  NO_FILE(p);
}

static void bvh_writer_finish(const sweep_fixture *fx) {
  const char *p = sweep_path(fx, "finish.bvh");
  double poses[72] = {0}, trans[3] = {0};
  mvfit_bvh_writer *w = NULL;
  EXPECT(mvfit_bvh_writer_finish(NULL), MVFIT_EINVAL);
  EXPECT_OK(mvfit_bvh_writer_new(&w, p, fx->model, NULL, 0, NULL));
  EXPECT(mvfit_bvh_writer_finish(w), MVFIT_EINVAL); /* no frame */
  EXPECT_OK(mvfit_bvh_writer_add(w, poses, trans, 1));
  EXPECT_OK(mvfit_bvh_writer_finish(w));
  EXPECT(mvfit_bvh_writer_finish(w), MVFIT_EINVAL); /* twice */
  mvfit_bvh_writer_free(w);
  unlink(p);
}

static void bvh_writer_free(const sweep_fixture *fx) {
  const char *p = sweep_path(fx, "unfinished.bvh");
  double poses[72] = {0}, trans[3] = {0};
  mvfit_bvh_writer *w = NULL;
  mvfit_bvh_writer_free(NULL);
  EXPECT_OK(mvfit_bvh_writer_new(&w, p, fx->model, NULL, 0, NULL));
  EXPECT_OK(mvfit_bvh_writer_add(w, poses, trans, 1));
  mvfit_bvh_writer_free(w); /* unfinished: no file */
  NO_FILE(p);
}

static void bvh_write(const sweep_fixture *fx) {
  const char *p = sweep_path(fx, "whole.bvh");
  double poses[72] = {0}, trans[3] = {0};
  EXPECT(mvfit_bvh_write(NULL, fx->model, NULL, 0, poses, trans, 1, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_bvh_write(p, NULL, NULL, 0, poses, trans, 1, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_bvh_write(p, fx->model, NULL, 0, NULL, trans, 1, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_bvh_write(p, fx->model, NULL, 0, poses, trans, 0, NULL), MVFIT_EINVAL);
  poses[71] = NAN;
  EXPECT(mvfit_bvh_write(p, fx->model, NULL, 0, poses, trans, 1, NULL), MVFIT_ENONFINITE);
  NO_FILE(p);
  poses[71] = 0;
  EXPECT(mvfit_bvh_write(sweep_path(fx, "no/dir/x.bvh"), fx->model, NULL, 0, poses, trans, 1, NULL), MVFIT_EIO);
}

static const char *const kNames[2] = {"a", "b"};

static void points_options_init(const sweep_fixture *fx) {
  (void)fx;
  mvfit_points_options o;
  EXPECT(mvfit_points_options_init(NULL, MVFIT_POINTS_OPTIONS_VERSION), MVFIT_EINVAL);
  EXPECT(mvfit_points_options_init(&o, 0), MVFIT_EVERSION);
  EXPECT(mvfit_points_options_init(&o, MVFIT_POINTS_OPTIONS_VERSION + 1), MVFIT_EVERSION);
}

static void points_writer_new(const sweep_fixture *fx) {
  const char *p = sweep_path(fx, "bad.trc");
  const char *dup[2] = {"a", "a"}, *blank[2] = {"a", "b c"}, *empty[2] = {"a", ""};
  mvfit_points_writer *w = (mvfit_points_writer *)&dup; /* must be reset on failure */
  mvfit_points_options o = MVFIT_POINTS_OPTIONS_INIT;
  EXPECT(mvfit_points_writer_new(NULL, p, MVFIT_POINTS_TRC, kNames, 2, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_points_writer_new(&w, NULL, MVFIT_POINTS_TRC, kNames, 2, NULL), MVFIT_EINVAL);
  assert_null(w);
  EXPECT(mvfit_points_writer_new(&w, p, 2, kNames, 2, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_points_writer_new(&w, p, MVFIT_POINTS_TRC, NULL, 2, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_points_writer_new(&w, p, MVFIT_POINTS_TRC, kNames, 0, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_points_writer_new(&w, p, MVFIT_POINTS_CSV, dup, 2, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_points_writer_new(&w, p, MVFIT_POINTS_CSV, blank, 2, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_points_writer_new(&w, p, MVFIT_POINTS_CSV, empty, 2, NULL), MVFIT_EINVAL);
  o.version = 0;
  EXPECT(mvfit_points_writer_new(&w, p, MVFIT_POINTS_TRC, kNames, 2, &o), MVFIT_EVERSION);
  o = (mvfit_points_options)MVFIT_POINTS_OPTIONS_INIT;
  o.fps = -1;
  EXPECT(mvfit_points_writer_new(&w, p, MVFIT_POINTS_TRC, kNames, 2, &o), MVFIT_EINVAL);
  o = (mvfit_points_options)MVFIT_POINTS_OPTIONS_INIT;
  o.reserved_ = 1;
  EXPECT(mvfit_points_writer_new(&w, p, MVFIT_POINTS_TRC, kNames, 2, &o), MVFIT_EINVAL);
  assert_null(w);
  NO_FILE(p);
}

static void points_writer_add(const sweep_fixture *fx) {
  const char *p = sweep_path(fx, "add.csv");
  double pts[12] = {0};
  int64_t frames[2] = {3, 3};
  mvfit_points_writer *w = NULL;
  EXPECT_OK(mvfit_points_writer_new(&w, p, MVFIT_POINTS_CSV, kNames, 2, NULL));
  EXPECT(mvfit_points_writer_add(NULL, NULL, pts, 1), MVFIT_EINVAL);
  EXPECT(mvfit_points_writer_add(w, NULL, NULL, 1), MVFIT_EINVAL);
  EXPECT(mvfit_points_writer_add(w, frames, pts, 2), MVFIT_EINVAL); /* not increasing */
  pts[10] = INFINITY;
  EXPECT(mvfit_points_writer_add(w, NULL, pts, 2), MVFIT_ENONFINITE);
  assert_int_equal(mvfit_points_writer_finish(w), MVFIT_EINVAL); /* nothing was added */
  mvfit_error_clear();
  mvfit_points_writer_free(w);
  NO_FILE(p);
}

static void points_writer_finish(const sweep_fixture *fx) {
  const char *p = sweep_path(fx, "finish.trc");
  double pts[6] = {0};
  mvfit_points_writer *w = NULL;
  EXPECT(mvfit_points_writer_finish(NULL), MVFIT_EINVAL);
  EXPECT_OK(mvfit_points_writer_new(&w, p, MVFIT_POINTS_TRC, kNames, 2, NULL));
  EXPECT(mvfit_points_writer_finish(w), MVFIT_EINVAL); /* no row */
  EXPECT_OK(mvfit_points_writer_add(w, NULL, pts, 1));
  EXPECT_OK(mvfit_points_writer_finish(w));
  EXPECT(mvfit_points_writer_finish(w), MVFIT_EINVAL);
  mvfit_points_writer_free(w);
  unlink(p);
}

static void points_writer_free(const sweep_fixture *fx) {
  const char *p = sweep_path(fx, "unfinished.csv");
  double pts[6] = {0};
  mvfit_points_writer *w = NULL;
  mvfit_points_writer_free(NULL);
  EXPECT_OK(mvfit_points_writer_new(&w, p, MVFIT_POINTS_CSV, kNames, 2, NULL));
  EXPECT_OK(mvfit_points_writer_add(w, NULL, pts, 1));
  mvfit_points_writer_free(w);
  NO_FILE(p);
}

static void points_write(const sweep_fixture *fx) {
  const char *p = sweep_path(fx, "whole.trc");
  double pts[6] = {0};
  EXPECT(mvfit_points_write(NULL, MVFIT_POINTS_TRC, kNames, 2, NULL, pts, 1, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_points_write(p, 5, kNames, 2, NULL, pts, 1, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_points_write(p, MVFIT_POINTS_TRC, kNames, 2, NULL, NULL, 1, NULL), MVFIT_EINVAL);
  pts[1] = -INFINITY;
  EXPECT(mvfit_points_write(p, MVFIT_POINTS_TRC, kNames, 2, NULL, pts, 1, NULL), MVFIT_ENONFINITE);
  NO_FILE(p);
  pts[1] = 0;
  EXPECT(mvfit_points_write(sweep_path(fx, "no/dir/x.trc"), MVFIT_POINTS_TRC, kNames, 2, NULL, pts, 1, NULL),
         MVFIT_EIO);
}

static mvfit_marker_desc marker(const char *name, int32_t v) {
  mvfit_marker_desc d = {name, {v, -1, -1}, 0, {1, 0, 0}, 0};
  return d;
}

static void marker_set_load(const sweep_fixture *fx) {
  mvfit_marker_set *s = (mvfit_marker_set *)&s; /* must be reset on failure */
  const char *bad = sweep_path(fx, "markers_bad.json");
  FILE *f = fopen(bad, "w");
  assert_non_null(f);
  fputs("{\"format\": \"mvfit-markers-1\", \"markers\": [{\"name\": \"RASI\", \"vertex\": 99999999}]}", f);
  fclose(f);
  EXPECT(mvfit_marker_set_load(NULL, bad, fx->model), MVFIT_EINVAL);
  EXPECT(mvfit_marker_set_load(&s, NULL, fx->model), MVFIT_EINVAL);
  assert_null(s);
  EXPECT(mvfit_marker_set_load(&s, bad, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_marker_set_load(&s, bad, fx->model), MVFIT_EINVAL); /* no such vertex */
  EXPECT(mvfit_marker_set_load(&s, sweep_path(fx, "absent.json"), fx->model), MVFIT_EIO);
  EXPECT(mvfit_marker_set_load(&s, sweep_path(fx, "truth.json"), fx->model), MVFIT_EFORMAT);
  assert_null(s);
  unlink(bad);
}

static void marker_set_new(const sweep_fixture *fx) {
  mvfit_marker_set *s = (mvfit_marker_set *)&s;
  mvfit_marker_desc m[2] = {marker("A", 1), marker("A", 2)};
  EXPECT(mvfit_marker_set_new(NULL, fx->model, m, 1), MVFIT_EINVAL);
  EXPECT(mvfit_marker_set_new(&s, NULL, m, 1), MVFIT_EINVAL);
  assert_null(s);
  EXPECT(mvfit_marker_set_new(&s, fx->model, NULL, 1), MVFIT_EINVAL);
  EXPECT(mvfit_marker_set_new(&s, fx->model, m, 2), MVFIT_EINVAL); /* repeated name */
  m[1] = marker("B", -5);
  EXPECT(mvfit_marker_set_new(&s, fx->model, m, 2), MVFIT_EINVAL);
  m[1] = marker("B", 2);
  m[1].weights[0] = 0.5; /* does not sum to 1 */
  EXPECT(mvfit_marker_set_new(&s, fx->model, m, 2), MVFIT_EINVAL);
  m[1] = marker("B", 2);
  m[1].offset = NAN;
  EXPECT(mvfit_marker_set_new(&s, fx->model, m, 2), MVFIT_ENONFINITE);
  m[1].offset = 0.5; /* beyond 0.2 m */
  EXPECT(mvfit_marker_set_new(&s, fx->model, m, 2), MVFIT_EINVAL);
  assert_null(s);
}

static mvfit_marker_set *two_markers(const sweep_fixture *fx) {
  mvfit_marker_desc m[2] = {marker("A", 1), marker("B", 2)};
  mvfit_marker_set *s = NULL;
  EXPECT_OK(mvfit_marker_set_new(&s, fx->model, m, 2));
  return s;
}

static void marker_set_free(const sweep_fixture *fx) {
  (void)fx;
  mvfit_marker_set_free(NULL);
}

static void marker_set_count(const sweep_fixture *fx) {
  mvfit_marker_set *s = two_markers(fx);
  size_t n = 0;
  EXPECT(mvfit_marker_set_count(NULL, s), MVFIT_EINVAL);
  EXPECT(mvfit_marker_set_count(&n, NULL), MVFIT_EINVAL);
  EXPECT_OK(mvfit_marker_set_count(&n, s));
  assert_int_equal(n, 2);
  mvfit_marker_set_free(s);
}

static void marker_set_name(const sweep_fixture *fx) {
  mvfit_marker_set *s = two_markers(fx);
  const char *n = NULL;
  EXPECT(mvfit_marker_set_name(NULL, s, 0), MVFIT_EINVAL);
  EXPECT(mvfit_marker_set_name(&n, NULL, 0), MVFIT_EINVAL);
  EXPECT(mvfit_marker_set_name(&n, s, 2), MVFIT_EINVAL);
  EXPECT(mvfit_marker_set_name(&n, s, SIZE_MAX), MVFIT_EINVAL);
  mvfit_marker_set_free(s);
}

static void marker_set_positions(const sweep_fixture *fx) {
  mvfit_marker_set *s = two_markers(fx);
  double out[6], betas[11] = {0}, pose[72] = {0}, trans[3] = {0};
  size_t n = 0;
  sweep_fill(out, 6);
  EXPECT(mvfit_marker_set_positions(out, 2, &n, NULL, NULL, 0, pose, trans), MVFIT_EINVAL);
  EXPECT(mvfit_marker_set_positions(NULL, 2, &n, s, NULL, 0, pose, trans), MVFIT_EINVAL);
  EXPECT(mvfit_marker_set_positions(out, 1, &n, s, NULL, 0, pose, trans), MVFIT_EBUFSIZE);
  assert_int_equal(n, 2);
  EXPECT(mvfit_marker_set_positions(out, 2, &n, s, NULL, 2, pose, trans), MVFIT_EINVAL);
  EXPECT(mvfit_marker_set_positions(out, 2, &n, s, betas, 11, pose, trans), MVFIT_EINVAL);
  betas[1] = NAN;
  EXPECT(mvfit_marker_set_positions(out, 2, &n, s, betas, 2, pose, trans), MVFIT_ENONFINITE);
  pose[71] = NAN;
  EXPECT(mvfit_marker_set_positions(out, 2, &n, s, NULL, 0, pose, trans), MVFIT_ENONFINITE);
  trans[1] = INFINITY;
  EXPECT(mvfit_marker_set_positions(out, 2, &n, s, NULL, 0, NULL, trans), MVFIT_ENONFINITE);
  UNTOUCHED(out, 6);
  mvfit_marker_set_free(s);
}

const sweep_entry sweep_export_take[] = {
    {"mvfit_bvh_options_init", bvh_options_init},
    {"mvfit_bvh_writer_new", bvh_writer_new},
    {"mvfit_bvh_writer_add", bvh_writer_add},
    {"mvfit_bvh_writer_finish", bvh_writer_finish},
    {"mvfit_bvh_writer_free", bvh_writer_free},
    {"mvfit_bvh_write", bvh_write},
    {"mvfit_points_options_init", points_options_init},
    {"mvfit_points_writer_new", points_writer_new},
    {"mvfit_points_writer_add", points_writer_add},
    {"mvfit_points_writer_finish", points_writer_finish},
    {"mvfit_points_writer_free", points_writer_free},
    {"mvfit_points_write", points_write},
    {"mvfit_marker_set_load", marker_set_load},
    {"mvfit_marker_set_new", marker_set_new},
    {"mvfit_marker_set_free", marker_set_free},
    {"mvfit_marker_set_count", marker_set_count},
    {"mvfit_marker_set_name", marker_set_name},
    {"mvfit_marker_set_positions", marker_set_positions},
    {NULL, NULL},
};
