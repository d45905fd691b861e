/* Helpers shared by the C API suites: the error check, a ring of cameras and
 * a per-process scratch folder under /tmp. Include after <cmocka.h> and <mvfit/mvfit.h>. */
#ifndef MVFIT_TESTS_CAPI_TEST_H
#define MVFIT_TESTS_CAPI_TEST_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* `name` in the folder `dir` (the suite's fixtures); four results stay valid at once. */
static inline const char *fixture_path(const char *dir, const char *name) {
  static char buf[4][4096];
  static int slot;
  char *p = buf[slot++ % 4];
  snprintf(p, sizeof buf[0], "%s/%s", dir, name);
  return p;
}

/* The model in dir/file, or the test fails with the library's message. */
static inline mvfit_model *fixture_model(const char *dir, const char *file) {
  mvfit_model *m = NULL;
  if (mvfit_model_load(&m, fixture_path(dir, file)) != MVFIT_OK)
    fail_msg("%s: %s", file, mvfit_error_last()->message);
  return m;
}

/* rc and the thread's last error are `code`, and the message names `needle`. */
static inline void expect_error(int rc, int code, const char *needle) {
  const mvfit_error *e = mvfit_error_last();
  if (rc != code || e->code != code || strstr(e->message, needle) == NULL)
    fail_msg("expected %s containing '%s', got %s: %s", mvfit_error_code_name(code), needle,
             mvfit_error_code_name(rc), e->message);
}

/* `views` (at most 16) 1920x1080 pinhole cameras "cam0".. on a circle of
 * `radius` m at `height` m, focal `f` px, the first at angle `phase` rad,
 * each looking at (0, 0.9, 0) with y up. */
static inline mvfit_rig *ring_rig(size_t views, double radius, double height, double f, double phase) {
  mvfit_camera_desc c[16];
  assert_true(views <= 16);
  for (size_t v = 0; v < views; ++v) {
    mvfit_camera_desc_init(&c[v]);
    snprintf(c[v].name, sizeof c[v].name, "cam%d", (int)v);
    c[v].width = 1920;
    c[v].height = 1080;
    c[v].fx = c[v].fy = f;
    c[v].cx = 960;
    c[v].cy = 540;
    const double a = 6.283185307179586 * (double)v / (double)views + phase;
    const double ctr[3] = {radius * sin(a), height, radius * cos(a)};
    double z[3] = {-ctr[0], 0.9 - ctr[1], -ctr[2]}, n = sqrt(z[0] * z[0] + z[1] * z[1] + z[2] * z[2]);
    for (int i = 0; i < 3; ++i) z[i] /= n;
    double x[3] = {-z[2], 0, z[0]}; /* (0,-1,0) x z */
    n = sqrt(x[0] * x[0] + x[2] * x[2]);
    x[0] /= n;
    x[2] /= n;
    const double y[3] = {z[1] * x[2] - z[2] * x[1], z[2] * x[0] - z[0] * x[2], z[0] * x[1] - z[1] * x[0]};
    for (int i = 0; i < 3; ++i) {
      c[v].rotation[i] = x[i];
      c[v].rotation[3 + i] = y[i];
      c[v].rotation[6 + i] = z[i];
    }
    for (int r = 0; r < 3; ++r)
      c[v].translation[r] = -(c[v].rotation[3 * r] * ctr[0] + c[v].rotation[3 * r + 1] * ctr[1] +
                              c[v].rotation[3 * r + 2] * ctr[2]);
  }
  mvfit_rig *rig = NULL;
  assert_int_equal(mvfit_rig_new(&rig, c, views), MVFIT_OK);
  return rig;
}

static inline char *scratch_dir(void) {
  static char dir[256];
  return dir;
}

/* Creates /tmp/mvfit_<tag>_<pid>; 0 on success. */
static inline int scratch_open(const char *tag) {
  snprintf(scratch_dir(), 256, "/tmp/mvfit_%s_%d", tag, (int)getpid());
  return mkdir(scratch_dir(), 0700);
}

static inline int scratch_remove(void) {
  char cmd[400];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", scratch_dir());
  return system(cmd) == 0 ? 0 : -1;
}

/* scratch/rel (one static buffer: use it before the next call). */
static inline const char *path_of(const char *rel) {
  static char buf[512];
  snprintf(buf, sizeof buf, "%s/%s", scratch_dir(), rel);
  return buf;
}

static inline void write_file(const char *rel, const char *text) {
  FILE *f = fopen(path_of(rel), "wb");
  assert_non_null(f);
  fputs(text, f);
  fclose(f);
}

#endif /* MVFIT_TESTS_CAPI_TEST_H */
