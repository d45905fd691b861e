/* Sweep entries of mvfit/export.h's take writers (BVH, .trc/CSV points) and
 * virtual markers. A rejected call leaves no file; a writer keeps what it had. */
#include <unistd.h>

#include "sweep/sweep.h"

static void no_file(const char *path, int line) {
  if (access(path, F_OK) == 0) fail_msg("line %d: %s left %s behind", line, sweep_current, path);
}
#define NO_FILE(p) no_file((p), __LINE__)

/* ---- BVH ---- */

static void bvh_options_init(const sweep_fixture *fx) {
  (void)fx;
  mvfit_bvh_options o;
  EXPECT(mvfit_bvh_options_init(NULL, MVFIT_BVH_OPTIONS_VERSION), MVFIT_EINVAL);
  EXPECT(mvfit_bvh_options_init(&o, 0), MVFIT_EVERSION);
  EXPECT(mvfit_bvh_options_init(&o, MVFIT_BVH_OPTIONS_VERSION + 1), MVFIT_EVERSION);
}

/* Every bad argument of the writer's start; `call` is writer_new or the one-shot
 * write (the same checks). */
static void bvh_bad_starts(const sweep_fixture *fx, int one_shot) {
  const char *p = sweep_path(fx, one_shot ? "bad1.bvh" : "bad.bvh");
  double betas[11] = {0}, poses[72] = {0}, trans[3] = {0};
  mvfit_bvh_writer *w = (mvfit_bvh_writer *)1;
  mvfit_bvh_options o = MVFIT_BVH_OPTIONS_INIT;
#define START(path_, model_, b_, nb_, opts_)                                                              \
  (one_shot ? mvfit_bvh_write((path_), (model_), (b_), (nb_), poses, trans, 1, (opts_)) \
            : mvfit_bvh_writer_new(&w, (path_), (model_), (b_), (nb_), (opts_)))
  EXPECT(START(NULL, fx->model, NULL, 0, NULL), MVFIT_EINVAL);
  EXPECT(START(p, NULL, NULL, 0, NULL), MVFIT_EINVAL);
  EXPECT(START(p, fx->model, NULL, 2, NULL), MVFIT_EINVAL);
  EXPECT(START(p, fx->model, betas, 11, NULL), MVFIT_EINVAL);
  betas[1] = NAN;
  EXPECT(START(p, fx->model, betas, 2, NULL), MVFIT_ENONFINITE);
  o.version = 0;
  EXPECT(START(p, fx->model, NULL, 0, &o), MVFIT_EVERSION);
  o = (mvfit_bvh_options)MVFIT_BVH_OPTIONS_INIT;
  o.fps = 0;
  EXPECT(START(p, fx->model, NULL, 0, &o), MVFIT_EINVAL);
  o.fps = NAN;
  EXPECT(START(p, fx->model, NULL, 0, &o), MVFIT_EINVAL);
  o = (mvfit_bvh_options)MVFIT_BVH_OPTIONS_INIT;
  o.scale = -1;
  EXPECT(START(p, fx->model, NULL, 0, &o), MVFIT_EINVAL);
  o.scale = INFINITY;
  EXPECT(START(p, fx->model, NULL, 0, &o), MVFIT_EINVAL);
  EXPECT(START(sweep_path(fx, "no/dir/x.bvh"), fx->model, NULL, 0, NULL), MVFIT_EIO);
#undef START
  if (!one_shot) assert_null(w);
  NO_FILE(p);
}

static void bvh_writer_new(const sweep_fixture *fx) { bvh_bad_starts(fx, 0); }

static void bvh_writer_add(const sweep_fixture *fx) {
  const char *p = sweep_path(fx, "add.bvh");
  double poses[2 * 72] = {0}, trans[6] = {0};
  mvfit_bvh_writer *w = NULL;
  assert_int_equal(mvfit_bvh_writer_new(&w, p, fx->model, NULL, 0, NULL), MVFIT_OK);
  EXPECT(mvfit_bvh_writer_add(NULL, poses, trans, 1), MVFIT_EINVAL);
  EXPECT(mvfit_bvh_writer_add(w, NULL, trans, 1), MVFIT_EINVAL);
  EXPECT(mvfit_bvh_writer_add(w, poses, NULL, 1), MVFIT_EINVAL);
  poses[72 + 40] = NAN; /* in the second frame: the first must not be added either */
  EXPECT(mvfit_bvh_writer_add(w, poses, trans, 2), MVFIT_ENONFINITE);
  poses[72 + 40] = 0;
  trans[4] = INFINITY;
  EXPECT(mvfit_bvh_writer_add(w, poses, trans, 2), MVFIT_ENONFINITE);
  /* Nothing was added: finishing now is "no frame". */
  sweep_current = "mvfit_bvh_writer_finish";
  EXPECT(mvfit_bvh_writer_finish(w), MVFIT_EINVAL);
  sweep_current = "mvfit_bvh_writer_add";
  NO_FILE(p);
  trans[4] = 0;
  EXPECT_OK(mvfit_bvh_writer_add(w, poses, trans, 2));
  assert_int_equal(mvfit_bvh_writer_finish(w), MVFIT_OK);
  EXPECT(mvfit_bvh_writer_add(w, poses, trans, 1), MVFIT_EINVAL); /* finished */
  mvfit_bvh_writer_free(w);
}

static void bvh_writer_finish(const sweep_fixture *fx) {
  const char *p = sweep_path(fx, "finish.bvh");
  double poses[72] = {0}, trans[3] = {0};
  mvfit_bvh_writer *w = NULL;
  EXPECT(mvfit_bvh_writer_finish(NULL), MVFIT_EINVAL);
  assert_int_equal(mvfit_bvh_writer_new(&w, p, fx->model, NULL, 0, NULL), MVFIT_OK);
  EXPECT(mvfit_bvh_writer_finish(w), MVFIT_EINVAL); /* no frame */
  NO_FILE(p);
  assert_int_equal(mvfit_bvh_writer_add(w, poses, trans, 1), MVFIT_OK);
  EXPECT_OK(mvfit_bvh_writer_finish(w));
  EXPECT(mvfit_bvh_writer_finish(w), MVFIT_EINVAL); /* already finished */
  mvfit_bvh_writer_free(w);
}

static void bvh_writer_free(const sweep_fixture *fx) {
  const char *p = sweep_path(fx, "unfinished.bvh");
  double poses[72] = {0}, trans[3] = {0};
  mvfit_bvh_writer *w = NULL;
  mvfit_bvh_writer_free(NULL);
  assert_int_equal(mvfit_bvh_writer_new(&w, p, fx->model, NULL, 0, NULL), MVFIT_OK);
  assert_int_equal(mvfit_bvh_writer_add(w, poses, trans, 1), MVFIT_OK);
  mvfit_bvh_writer_free(w); /* unfinished: nothing left behind */
  NO_FILE(p);
}

static void bvh_write(const sweep_fixture *fx) {
  const char *p = sweep_path(fx, "bad1.bvh");
  double poses[72] = {0}, trans[3] = {0};
  bvh_bad_starts(fx, 1);
  EXPECT(mvfit_bvh_write(p, fx->model, NULL, 0, poses, trans, 0, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_bvh_write(p, fx->model, NULL, 0, NULL, trans, 1, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_bvh_write(p, fx->model, NULL, 0, poses, NULL, 1, NULL), MVFIT_EINVAL);
  poses[5] = NAN;
  EXPECT(mvfit_bvh_write(p, fx->model, NULL, 0, poses, trans, 1, NULL), MVFIT_ENONFINITE);
  NO_FILE(p);
}

/* ---- points ---- */

static const char *const kNames[2] = {"a", "b"};

static void points_options_init(const sweep_fixture *fx) {
  (void)fx;
  mvfit_points_options o;
  EXPECT(mvfit_points_options_init(NULL, MVFIT_POINTS_OPTIONS_VERSION), MVFIT_EINVAL);
  EXPECT(mvfit_points_options_init(&o, 0), MVFIT_EVERSION);
  EXPECT(mvfit_points_options_init(&o, MVFIT_POINTS_OPTIONS_VERSION + 1), MVFIT_EVERSION);
}

static void points_bad_starts(const sweep_fixture *fx, int one_shot) {
  const char *p = sweep_path(fx, one_shot ? "bad1.trc" : "bad.trc");
  const char *dup[2] = {"a", "a"}, *space[2] = {"a", "b c"}, *comma[2] = {"a,", "b"}, *empty[2] = {"a", ""},
             *null[2] = {"a", NULL};
  double pts[6] = {0};
  mvfit_points_writer *w = (mvfit_points_writer *)1;
  mvfit_points_options o = MVFIT_POINTS_OPTIONS_INIT;
#define START(path_, fmt_, names_, n_, opts_)                                                   \
  (one_shot ? mvfit_points_write((path_), (fmt_), (names_), (n_), NULL, pts, 1, (opts_)) \
            : mvfit_points_writer_new(&w, (path_), (fmt_), (names_), (n_), (opts_)))
  EXPECT(START(NULL, MVFIT_POINTS_TRC, kNames, 2, NULL), MVFIT_EINVAL);
  EXPECT(START(p, 2, kNames, 2, NULL), MVFIT_EINVAL);
  EXPECT(START(p, -1, kNames, 2, NULL), MVFIT_EINVAL);
  EXPECT(START(p, MVFIT_POINTS_CSV, NULL, 2, NULL), MVFIT_EINVAL);
  EXPECT(START(p, MVFIT_POINTS_CSV, kNames, 0, NULL), MVFIT_EINVAL);
  EXPECT(START(p, MVFIT_POINTS_TRC, dup, 2, NULL), MVFIT_EINVAL);
  EXPECT(START(p, MVFIT_POINTS_TRC, space, 2, NULL), MVFIT_EINVAL);
  EXPECT(START(p, MVFIT_POINTS_CSV, comma, 2, NULL), MVFIT_EINVAL);
  EXPECT(START(p, MVFIT_POINTS_TRC, empty, 2, NULL), MVFIT_EINVAL);
  EXPECT(START(p, MVFIT_POINTS_TRC, null, 2, NULL), MVFIT_EINVAL);
  o.version = 0;
  EXPECT(START(p, MVFIT_POINTS_TRC, kNames, 2, &o), MVFIT_EVERSION);
  o = (mvfit_points_options)MVFIT_POINTS_OPTIONS_INIT;
  o.fps = 0;
  EXPECT(START(p, MVFIT_POINTS_TRC, kNames, 2, &o), MVFIT_EINVAL);
  o.fps = NAN;
  EXPECT(START(p, MVFIT_POINTS_TRC, kNames, 2, &o), MVFIT_EINVAL);
  o = (mvfit_points_options)MVFIT_POINTS_OPTIONS_INIT;
  o.reserved_ = 1;
  EXPECT(START(p, MVFIT_POINTS_TRC, kNames, 2, &o), MVFIT_EINVAL);
  EXPECT(START(sweep_path(fx, "no/dir/x.trc"), MVFIT_POINTS_TRC, kNames, 2, NULL), MVFIT_EIO);
#undef START
  if (!one_shot) assert_null(w);
  NO_FILE(p);
}

static void points_writer_new(const sweep_fixture *fx) { points_bad_starts(fx, 0); }

static void points_writer_add(const sweep_fixture *fx) {
  const char *p = sweep_path(fx, "add.csv");
  double pts[2 * 2 * 3] = {0};
  int64_t frames[2] = {4, 4};
  mvfit_points_writer *w = NULL;
  assert_int_equal(mvfit_points_writer_new(&w, p, MVFIT_POINTS_CSV, kNames, 2, NULL), MVFIT_OK);
  EXPECT(mvfit_points_writer_add(NULL, NULL, pts, 1), MVFIT_EINVAL);
  EXPECT(mvfit_points_writer_add(w, NULL, NULL, 1), MVFIT_EINVAL);
  EXPECT(mvfit_points_writer_add(w, frames, pts, 2), MVFIT_EINVAL); /* 4 after 4 */
  frames[1] = 5;
  pts[6 + 2] = -INFINITY;
  EXPECT(mvfit_points_writer_add(w, frames, pts, 2), MVFIT_ENONFINITE);
  pts[6 + 2] = NAN; /* a missing point: normal input */
  EXPECT_OK(mvfit_points_writer_add(w, frames, pts, 2));
  frames[0] = 5;
  EXPECT(mvfit_points_writer_add(w, frames, pts, 1), MVFIT_EINVAL); /* not after the last row's 5 */
  assert_int_equal(mvfit_points_writer_finish(w), MVFIT_OK);
  EXPECT(mvfit_points_writer_add(w, NULL, pts, 1), MVFIT_EINVAL); /* finished */
  mvfit_points_writer_free(w);
}

static void points_writer_finish(const sweep_fixture *fx) {
  const char *p = sweep_path(fx, "finish.trc");
  double pts[6] = {0};
  mvfit_points_writer *w = NULL;
  EXPECT(mvfit_points_writer_finish(NULL), MVFIT_EINVAL);
  assert_int_equal(mvfit_points_writer_new(&w, p, MVFIT_POINTS_TRC, kNames, 2, NULL), MVFIT_OK);
  EXPECT(mvfit_points_writer_finish(w), MVFIT_EINVAL); /* no row */
  NO_FILE(p);
  assert_int_equal(mvfit_points_writer_add(w, NULL, pts, 1), MVFIT_OK);
  EXPECT_OK(mvfit_points_writer_finish(w));
  EXPECT(mvfit_points_writer_finish(w), MVFIT_EINVAL);
  mvfit_points_writer_free(w);
}

static void points_writer_free(const sweep_fixture *fx) {
  const char *p = sweep_path(fx, "unfinished.trc");
  double pts[6] = {0};
  mvfit_points_writer *w = NULL;
  mvfit_points_writer_free(NULL);
  assert_int_equal(mvfit_points_writer_new(&w, p, MVFIT_POINTS_TRC, kNames, 2, NULL), MVFIT_OK);
  assert_int_equal(mvfit_points_writer_add(w, NULL, pts, 1), MVFIT_OK);
  mvfit_points_writer_free(w);
  NO_FILE(p);
}

static void points_write(const sweep_fixture *fx) {
  const char *p = sweep_path(fx, "bad1.trc");
  double pts[6] = {0};
  const int64_t frames[2] = {3, 2};
  points_bad_starts(fx, 1);
  EXPECT(mvfit_points_write(p, MVFIT_POINTS_TRC, kNames, 2, NULL, pts, 0, NULL), MVFIT_EINVAL); /* no row */
  EXPECT(mvfit_points_write(p, MVFIT_POINTS_TRC, kNames, 2, NULL, NULL, 1, NULL), MVFIT_EINVAL);
  double two[12] = {0};
  EXPECT(mvfit_points_write(p, MVFIT_POINTS_TRC, kNames, 2, frames, two, 2, NULL), MVFIT_EINVAL);
  pts[1] = INFINITY;
  EXPECT(mvfit_points_write(p, MVFIT_POINTS_TRC, kNames, 2, NULL, pts, 1, NULL), MVFIT_ENONFINITE);
  NO_FILE(p);
}

/* ---- markers ---- */

static void marker_set_load(const sweep_fixture *fx) {
  static const struct {
    const char *file, *text;
    int code;
  } kBad[] = {
      {"m_json.json", "{\"markers\": [", MVFIT_EFORMAT},
      {"m_key.json", "{\"markers\": [{\"name\": \"a\", \"vertex\": 1}], \"colour\": 1}", MVFIT_EFORMAT},
      {"m_none.json", "{\"format\": \"mvfit-markers-1\"}", MVFIT_EMISSING},
      {"m_empty.json", "{\"markers\": []}", MVFIT_EINVAL},
      {"m_vertex.json", "{\"markers\": [{\"name\": \"a\", \"vertex\": 99999999}]}", MVFIT_EINVAL},
      {"m_neg.json", "{\"markers\": [{\"name\": \"a\", \"vertex\": -1}]}", MVFIT_EINVAL},
      {"m_twice.json", "{\"markers\": [{\"name\": \"a\", \"vertex\": 1}, {\"name\": \"a\", \"vertex\": 2}]}",
       MVFIT_EINVAL},
      {"m_sum.json", "{\"markers\": [{\"name\": \"a\", \"vertices\": [1, 2], \"weights\": [0.5, 0.6]}]}",
       MVFIT_EINVAL},
      {"m_count.json", "{\"num_vertices\": 12, \"markers\": [{\"name\": \"a\", \"vertex\": 1}]}", MVFIT_EINVAL},
      {"m_noname.json", "{\"markers\": [{\"vertex\": 1}]}", MVFIT_EMISSING},
      {"m_offset.json", "{\"markers\": [{\"name\": \"a\", \"vertex\": 1, \"offset\": 5}]}", MVFIT_EINVAL},
  };
  mvfit_marker_set *s = (mvfit_marker_set *)1;
  EXPECT(mvfit_marker_set_load(NULL, sweep_path(fx, "m_json.json"), fx->model), MVFIT_EINVAL);
  EXPECT(mvfit_marker_set_load(&s, NULL, fx->model), MVFIT_EINVAL);
  assert_null(s);
  EXPECT(mvfit_marker_set_load(&s, sweep_path(fx, "none.json"), fx->model), MVFIT_EIO);
  for (size_t i = 0; i < sizeof kBad / sizeof kBad[0]; ++i) {
    const char *p = sweep_path(fx, kBad[i].file);
    FILE *f = fopen(p, "wb");
    assert_non_null(f);
    fputs(kBad[i].text, f);
    fclose(f);
    s = (mvfit_marker_set *)1;
    sweep_check(mvfit_marker_set_load(&s, p, fx->model), kBad[i].code, kBad[i].file, __LINE__);
    assert_null(s);
  }
  EXPECT(mvfit_marker_set_load(&s, sweep_path(fx, "m_json.json"), NULL), MVFIT_EINVAL);
}

static void marker_set_new(const sweep_fixture *fx) {
  mvfit_marker_desc d[2] = {{"a", {1, -1, -1}, 0, {1, 0, 0}, 0.0}, {"b", {2, 3, -1}, 0, {0.5, 0.5, 0}, 0.01}};
  mvfit_marker_set *s = (mvfit_marker_set *)1;
  EXPECT(mvfit_marker_set_new(NULL, fx->model, d, 2), MVFIT_EINVAL);
  EXPECT(mvfit_marker_set_new(&s, NULL, d, 2), MVFIT_EINVAL);
  assert_null(s);
  EXPECT(mvfit_marker_set_new(&s, fx->model, NULL, 2), MVFIT_EINVAL);
  EXPECT(mvfit_marker_set_new(&s, fx->model, d, 0), MVFIT_EINVAL);
  d[1].name = "a";
  EXPECT(mvfit_marker_set_new(&s, fx->model, d, 2), MVFIT_EINVAL); /* repeated */
  d[1].name = NULL;
  EXPECT(mvfit_marker_set_new(&s, fx->model, d, 2), MVFIT_EINVAL);
  d[1].name = "b c";
  EXPECT(mvfit_marker_set_new(&s, fx->model, d, 2), MVFIT_EINVAL);
  d[1].name = "b";
  d[1].reserved_ = 1;
  EXPECT(mvfit_marker_set_new(&s, fx->model, d, 2), MVFIT_EINVAL);
  d[1].reserved_ = 0;
  d[1].weights[1] = 0.6;
  EXPECT(mvfit_marker_set_new(&s, fx->model, d, 2), MVFIT_EINVAL); /* sum 1.1 */
  d[1].weights[1] = NAN;
  EXPECT(mvfit_marker_set_new(&s, fx->model, d, 2), MVFIT_ENONFINITE);
  d[1].weights[1] = 0.5;
  d[1].offset = NAN;
  EXPECT(mvfit_marker_set_new(&s, fx->model, d, 2), MVFIT_ENONFINITE);
  d[1].offset = 0.3;
  EXPECT(mvfit_marker_set_new(&s, fx->model, d, 2), MVFIT_EINVAL); /* |offset| > 0.2 */
  d[1].offset = 0;
  d[1].vertices[1] = 99999999;
  EXPECT(mvfit_marker_set_new(&s, fx->model, d, 2), MVFIT_EINVAL);
  d[1].vertices[1] = -1; /* no vertex in the first slots */
  d[1].vertices[0] = -1;
  EXPECT(mvfit_marker_set_new(&s, fx->model, d, 2), MVFIT_EINVAL);
  assert_null(s);
  d[1].vertices[0] = 2;
  d[1].vertices[1] = 3;
  EXPECT_OK(mvfit_marker_set_new(&s, fx->model, d, 2));
  mvfit_marker_set_free(s);
}

static mvfit_marker_set *two_markers(const sweep_fixture *fx) {
  mvfit_marker_desc d[2] = {{"a", {1, -1, -1}, 0, {1, 0, 0}, 0.0}, {"b", {2, 3, -1}, 0, {0.5, 0.5, 0}, 0.01}};
  mvfit_marker_set *s = NULL;
  assert_int_equal(mvfit_marker_set_new(&s, fx->model, d, 2), MVFIT_OK);
  return s;
}

static void marker_set_free(const sweep_fixture *fx) {
  (void)fx;
  mvfit_marker_set_free(NULL);
}

static void marker_set_count(const sweep_fixture *fx) {
  mvfit_marker_set *s = two_markers(fx);
  size_t n = 9;
  EXPECT(mvfit_marker_set_count(NULL, s), MVFIT_EINVAL);
  EXPECT(mvfit_marker_set_count(&n, NULL), MVFIT_EINVAL);
  assert_int_equal(n, 9);
  mvfit_marker_set_free(s);
}

static void marker_set_name(const sweep_fixture *fx) {
  mvfit_marker_set *s = two_markers(fx);
  const char *name = "x";
  EXPECT(mvfit_marker_set_name(NULL, s, 0), MVFIT_EINVAL);
  EXPECT(mvfit_marker_set_name(&name, NULL, 0), MVFIT_EINVAL);
  EXPECT(mvfit_marker_set_name(&name, s, 2), MVFIT_EINVAL);
  EXPECT(mvfit_marker_set_name(&name, s, SIZE_MAX), MVFIT_EINVAL);
  assert_string_equal(name, "x");
  mvfit_marker_set_free(s);
}

static void marker_set_positions(const sweep_fixture *fx) {
  mvfit_marker_set *s = two_markers(fx);
  double out[6], betas[11] = {0}, pose[72] = {0}, trans[3] = {0};
  size_t n = 0;
  sweep_fill(out, 6);
  EXPECT(mvfit_marker_set_positions(out, 2, &n, NULL, NULL, 0, NULL, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_marker_set_positions(NULL, 0, NULL, s, NULL, 0, NULL, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_marker_set_positions(out, 1, &n, s, NULL, 0, NULL, NULL), MVFIT_EBUFSIZE);
  assert_int_equal(n, 2);
  EXPECT(mvfit_marker_set_positions(NULL, 2, &n, s, NULL, 0, NULL, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_marker_set_positions(out, 2, &n, s, NULL, 3, NULL, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_marker_set_positions(out, 2, &n, s, betas, 11, NULL, NULL), MVFIT_EINVAL);
  betas[2] = NAN;
  EXPECT(mvfit_marker_set_positions(out, 2, &n, s, betas, 3, NULL, NULL), MVFIT_ENONFINITE);
  pose[50] = INFINITY;
  EXPECT(mvfit_marker_set_positions(out, 2, &n, s, NULL, 0, pose, NULL), MVFIT_ENONFINITE);
  trans[1] = NAN;
  EXPECT(mvfit_marker_set_positions(out, 2, &n, s, NULL, 0, NULL, trans), MVFIT_ENONFINITE);
  UNTOUCHED(out, 6);
  n = 0;
  EXPECT_OK(mvfit_marker_set_positions(NULL, 0, &n, s, NULL, 0, NULL, NULL));
  assert_int_equal(n, 2);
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
