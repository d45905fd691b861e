/* Helpers shared by the C API suites: the error check and a per-process
 * scratch folder under /tmp. Include after <cmocka.h> and <mvfit/mvfit.h>. */
#ifndef MVFIT_TESTS_CAPI_TEST_H
#define MVFIT_TESTS_CAPI_TEST_H

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* rc and the thread's last error are `code`, and the message names `needle`. */
static inline void expect_error(int rc, int code, const char *needle) {
  const mvfit_error *e = mvfit_error_last();
  if (rc != code || e->code != code || strstr(e->message, needle) == NULL)
    fail_msg("expected %s containing '%s', got %s: %s", mvfit_error_code_name(code), needle,
             mvfit_error_code_name(rc), e->message);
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
