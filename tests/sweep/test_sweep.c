/* Runs the argument sweep (sweep.h): first checks that the entry tables name
 * exactly the functions declared in the public headers (a new public function
 * without an entry fails here), then runs every entry as its own cmocka test
 * against one fixture of valid handles. */
#include <stdlib.h>
#include <sys/stat.h>

#include "sweep/sweep.h"

#include "common/capi_test.h"

const char *sweep_current = "";
static sweep_fixture g_fx;

void sweep_check(int rc, int code, const char *call, int line) {
  const mvfit_error *e = mvfit_error_last();
  const size_t n = strlen(sweep_current);
  const int from_fn = code == MVFIT_OK || (strncmp(e->message, sweep_current, n) == 0 && e->message[n] == ':');
  if (rc != code || (code != MVFIT_OK && e->code != code) || !from_fn)
    fail_msg("line %d: %s returned %s (last error %s: '%s'); expected %s%s%s", line, call,
             mvfit_error_code_name(rc), mvfit_error_code_name(e->code), e->message,
             mvfit_error_code_name(code), code == MVFIT_OK ? "" : " with a message from ",
             code == MVFIT_OK ? "" : sweep_current);
  mvfit_error_clear();
}

const char *sweep_path(const sweep_fixture *fx, const char *rel) {
  static char buf[4][512];
  static int slot;
  char *p = buf[slot++ % 4];
  snprintf(p, sizeof buf[0], "%s/%s", fx->dir, rel);
  return p;
}

#define SENTINEL (-12345.25)
void sweep_fill(double *buf, size_t n) {
  for (size_t i = 0; i < n; ++i) buf[i] = SENTINEL;
}
void sweep_untouched(const double *buf, size_t n, int line) {
  for (size_t i = 0; i < n; ++i)
    if (buf[i] != SENTINEL) fail_msg("line %d: %s wrote element %zu of a buffer it rejected", line, sweep_current, i);
}

/* ---- the fixture ---- */

static int write_text(const char *path, const char *text) {
  FILE *f = fopen(path, "wb");
  if (!f) return MVFIT_EIO;
  fputs(text, f);
  return fclose(f) == 0 ? MVFIT_OK : MVFIT_EIO;
}

/* Camera v of two, 4 m from (0, 1, 0) on the x and z axes, looking at it. */
static void camera(mvfit_camera_desc *c, int v) {
  mvfit_camera_desc_init(c);
  snprintf(c->name, sizeof c->name, "cam%d", v);
  c->width = 1920;
  c->height = 1080;
  c->fx = c->fy = 1400;
  c->cx = 960;
  c->cy = 540;
  /* v 0 at (0, 1, 4) looking along -z; v 1 at (4, 1, 0) looking along -x. Rows:
   * image x, image y (down), viewing direction. */
  const double r0[9] = {1, 0, 0, 0, -1, 0, 0, 0, -1}, r1[9] = {0, 0, -1, 0, -1, 0, -1, 0, 0};
  const double *r = v == 0 ? r0 : r1, centre[2][3] = {{0, 1, 4}, {4, 1, 0}};
  memcpy(c->rotation, r, sizeof r0);
  for (int i = 0; i < 3; ++i)
    c->translation[i] = -(r[3 * i] * centre[v][0] + r[3 * i + 1] * centre[v][1] + r[3 * i + 2] * centre[v][2]);
}

/* In the group setup a failure is reported and ends the setup (no longjmp). */
#define need(call, what)                                                           \
  do {                                                                             \
    if ((call) != MVFIT_OK) {                                                      \
      fprintf(stderr, "sweep fixture: %s: %s\n", (what), mvfit_error_last()->message); \
      return -1;                                                                   \
    }                                                                              \
  } while (0)

/* The fixture's tracker frame: `joints` seen by both cameras. */
int sweep_tracker_frame(const sweep_fixture *fx, mvfit_tracker *t) {
  double px[2][48], det[2][72];
  for (int v = 0; v < 2; ++v) {
    const int rc = mvfit_rig_project(px[v], NULL, fx->rig, v, fx->joints, 24);
    if (rc != MVFIT_OK) return rc;
    for (int k = 0; k < 24; ++k) {
      det[v][3 * k] = px[v][2 * k];
      det[v][3 * k + 1] = px[v][2 * k + 1];
      det[v][3 * k + 2] = 0.9;
    }
  }
  const size_t people[2] = {1, 1};
  return mvfit_tracker_add_frame(NULL, t, &det[0][0], people, 2, 24);
}

static int setup(void **state) {
  (void)state;
  sweep_fixture *fx = &g_fx;
  if (scratch_open("sweep") != 0) return -1;
  snprintf(fx->dir, sizeof fx->dir, "%s", scratch_dir());
  need(mvfit_model_new_default(&fx->model), "model");
  mvfit_camera_desc cams[2];
  camera(&cams[0], 0);
  camera(&cams[1], 1);
  need(mvfit_rig_new(&fx->rig, cams, 2), "rig");
  need(mvfit_layout_builtin(&fx->layout, "BODY_25"), "layout");
  need(mvfit_fitter_new(&fx->fitter, fx->model, NULL), "fitter");
  double pose[72] = {0};
  pose[3 * 16 + 2] = -1.0;
  pose[3 * 17 + 2] = 1.0;
  need(mvfit_model_forward(fx->model, NULL, 0, pose, NULL, NULL, 0, fx->joints, 72), "joints");
  need(mvfit_fitter_fit_3d(&fx->result, fx->fitter, fx->joints, NULL, 24), "fit");
  mkdir(sweep_path(fx, "seq"), 0700);
  mkdir(sweep_path(fx, "seq/a"), 0700);
  mkdir(sweep_path(fx, "seq/b"), 0700);
  const char *kp = "{\"people\":[{\"pose_keypoints_2d\":[1,2,0.5,3,4,0.6,5,6,0.7]}]}";
  need(write_text(sweep_path(fx, "seq/a/a_000000000000_keypoints.json"), kp), "seq/a");
  need(write_text(sweep_path(fx, "seq/b/b_000000000000_keypoints.json"), kp), "seq/b");
  need(mvfit_keypoint_sequence_read_root(&fx->seq, sweep_path(fx, "seq"), NULL), "sequence");
  need(write_text(sweep_path(fx, "truth.json"),
                  "{\"joints\": [\"a\", \"b\"], \"units\": \"m\", \"frames\": [{\"0\": [[0, 1, 2], [3, 4, 5]]}]}"),
       "truth.json");
  need(mvfit_truth_load(&fx->truth, sweep_path(fx, "truth.json"), NULL), "truth");
  need(mvfit_joint_map_builtin(&fx->map, "shelf"), "joint map");
  need(write_text(sweep_path(fx, "offsets.json"),
                  "{\"format\": \"mvfit-offsets-1\", \"units\": \"m\", \"offsets\": [{\"point\": "
                  "\"joint:left_hip\", \"frame_joint\": \"pelvis\", \"offset\": [0, 0.1, 0]}]}"),
       "offsets.json");
  need(mvfit_offsets_load(&fx->offsets, sweep_path(fx, "offsets.json")), "offsets");
  need(mvfit_take_new(&fx->take, fx->fitter, NULL, NULL), "take");
  need(mvfit_take_add_frame(fx->take, fx->result, NULL, 0, 0), "take frame");
  need(mvfit_triangulator_new(&fx->tri, fx->rig, NULL), "triangulator");
  mvfit_tracker_options to = MVFIT_TRACKER_OPTIONS_INIT;
  to.min_hits = to.min_hits_two_views = 1;
  need(mvfit_tracker_new(&fx->tracker, fx->rig, fx->fitter, &to), "tracker");
  need(sweep_tracker_frame(fx, fx->tracker), "tracker frame");
  mvfit_track_info ti;
  ti.version = MVFIT_TRACK_INFO_VERSION;
  need(mvfit_tracker_track(&ti, fx->tracker, 0), "track 0");
  if (ti.frames_fitted != 1) {
    fprintf(stderr, "sweep fixture: track 0 was not fitted\n");
    return -1;
  }
  return 0; /* no group state: cmocka would pass it instead of each entry */
}

static int teardown(void **state) {
  (void)state;
  sweep_fixture *fx = &g_fx;
  mvfit_tracker_free(fx->tracker);
  mvfit_triangulator_free(fx->tri);
  mvfit_take_free(fx->take);
  mvfit_offsets_free(fx->offsets);
  mvfit_joint_map_free(fx->map);
  mvfit_truth_free(fx->truth);
  mvfit_keypoint_sequence_free(fx->seq);
  mvfit_fit_result_free(fx->result);
  mvfit_fitter_free(fx->fitter);
  mvfit_layout_free(fx->layout);
  mvfit_rig_free(fx->rig);
  mvfit_model_free(fx->model);
  return scratch_remove();
}

/* ---- completeness: the tables against the headers ---- */

static const sweep_entry *const kTables[] = {sweep_common, sweep_model,     sweep_camera,  sweep_layout,
                                             sweep_keypoints, sweep_fit,    sweep_take,    sweep_export,
                                             sweep_export_take, sweep_offsets, sweep_multi,
                                             sweep_export_scene};
#define NUM_TABLES (sizeof kTables / sizeof kTables[0])

static int in_tables(const char *name) {
  int n = 0;
  for (size_t t = 0; t < NUM_TABLES; ++t)
    for (const sweep_entry *e = kTables[t]; e->name; ++e) n += strcmp(e->name, name) == 0;
  return n;
}

/* The header's text without comments and preprocessor lines. */
static char *read_declarations(const char *path) {
  FILE *f = fopen(path, "rb");
  if (!f) fail_msg("cannot read %s", path);
  fseek(f, 0, SEEK_END);
  const long size = ftell(f);
  fseek(f, 0, SEEK_SET);
  char *raw = malloc((size_t)size + 1), *out = malloc((size_t)size + 1);
  assert_int_equal(fread(raw, 1, (size_t)size, f), (size_t)size);
  fclose(f);
  raw[size] = '\0';
  size_t o = 0;
  int line_start = 1;
  for (long i = 0; i < size;) {
    if (raw[i] == '/' && raw[i + 1] == '*') {
      const char *end = strstr(raw + i + 2, "*/");
      i = end ? end - raw + 2 : size;
    } else if (raw[i] == '/' && raw[i + 1] == '/') {
      while (i < size && raw[i] != '\n') ++i;
    } else if (line_start && raw[i] == '#') { /* a directive, with its continuation lines */
      while (i < size && !(raw[i] == '\n' && raw[i - 1] != '\\')) ++i;
    } else {
      line_start = raw[i] == '\n' || (line_start && (raw[i] == ' ' || raw[i] == '\t'));
      out[o++] = raw[i++];
    }
  }
  out[o] = '\0';
  free(raw);
  return out;
}

static const char *const kHeaders[] = {"common.h", "model.h",     "camera.h", "layout.h",  "triangulate.h",
                                       "keypoints.h", "fit.h",    "take.h",   "export.h",  "offsets.h",
                                       "multi.h"};

static void test_table_is_complete(void **state) {
  (void)state;
  int declared = 0, missing = 0;
  char names[256][64];
  for (size_t h = 0; h < sizeof kHeaders / sizeof kHeaders[0]; ++h) {
    char path[512];
    snprintf(path, sizeof path, "%s/include/mvfit/%s", MVFIT_SOURCE_DIR, kHeaders[h]);
    char *text = read_declarations(path);
    for (char *p = strstr(text, "MVFIT_EXTERN"); p; p = strstr(p + 1, "MVFIT_EXTERN")) {
      char *paren = strchr(p, '('), *semi = strchr(p, ';');
      assert_non_null(paren);
      assert_true(semi == NULL || paren < semi);
      char *end = paren;
      while (end > p && end[-1] == ' ') --end;
      char *begin = end;
      while (begin > p && (begin[-1] == '_' || (begin[-1] >= 'a' && begin[-1] <= 'z') || (begin[-1] >= '0' && begin[-1] <= '9')))
        --begin;
      const size_t len = (size_t)(end - begin);
      assert_true(len > 0 && len < 64 && declared < 256);
      memcpy(names[declared], begin, len);
      names[declared][len] = '\0';
      if (in_tables(names[declared]) != 1) {
        printf("%s: %s has %d sweep entries (want exactly 1)\n", kHeaders[h], names[declared], in_tables(names[declared]));
        ++missing;
      }
      ++declared;
    }
    free(text);
  }
  /* And every entry names a declared function (no stale or misspelt entries). */
  int stale = 0, entries = 0;
  for (size_t t = 0; t < NUM_TABLES; ++t)
    for (const sweep_entry *e = kTables[t]; e->name; ++e) {
      int found = 0;
      for (int i = 0; i < declared; ++i) found |= strcmp(names[i], e->name) == 0;
      if (!found) printf("sweep entry %s is not declared in include/mvfit/\n", e->name);
      stale += !found;
      ++entries;
    }
  printf("%d public functions declared, %d sweep entries\n", declared, entries);
  assert_true(declared >= 140); /* the parser found the API (149 when written, 183 with the take writers and the tracker) */
  assert_int_equal(missing, 0);
  assert_int_equal(stale, 0);
  /* mvfit.h only includes the others: every header is in kHeaders. */
  char path[512];
  snprintf(path, sizeof path, "%s/include/mvfit/mvfit.h", MVFIT_SOURCE_DIR);
  FILE *f = fopen(path, "rb");
  assert_non_null(f);
  char line[256];
  int includes = 0;
  while (fgets(line, sizeof line, f))
    if (strncmp(line, "#include \"", 10) == 0) {
      ++includes;
      int known = 0;
      for (size_t h = 0; h < sizeof kHeaders / sizeof kHeaders[0]; ++h)
        known |= strncmp(line + 10, kHeaders[h], strlen(kHeaders[h])) == 0 && line[10 + strlen(kHeaders[h])] == '"';
      if (!known) fail_msg("mvfit.h includes %s: add it to kHeaders", line + 10);
    }
  fclose(f);
  assert_int_equal(includes, (int)(sizeof kHeaders / sizeof kHeaders[0]));
}

static void run_entry(void **state) {
  const sweep_entry *e = (const sweep_entry *)*state;
  sweep_current = e->name;
  mvfit_error_clear();
  e->fn(&g_fx);
}

int main(void) {
  static struct CMUnitTest tests[512];
  size_t n = 0;
  tests[n++] = (struct CMUnitTest){"table_is_complete", test_table_is_complete, NULL, NULL, NULL};
  for (size_t t = 0; t < NUM_TABLES; ++t)
    for (const sweep_entry *e = kTables[t]; e->name; ++e) {
      assert_true(n < 512);
      tests[n++] = (struct CMUnitTest){e->name, run_entry, NULL, NULL, (void *)e};
    }
  return _cmocka_run_group_tests("sweep", tests, n, setup, teardown);
}
