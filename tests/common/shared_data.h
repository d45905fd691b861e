/* The real data in ../shared/data (MVFIT_SHARED_DATA) for the cmocka suites, C
 * and C++. Present in CI, maybe absent elsewhere:
 *  - MVFIT_REQUIRE_SHARED_DATA=1 in the environment (.ci/run sets it): a test
 *    that needs an absent file FAILS;
 *  - otherwise it is skipped with a message, and the suite's exit status is 77
 *    (mvfit_test_exit), which ctest reports as "Skipped" (SKIP_RETURN_CODE in
 *    tests/CMakeLists.txt) instead of "Passed".
 * Include after <cmocka.h>. */
#ifndef MVFIT_TESTS_SHARED_DATA_H
#define MVFIT_TESTS_SHARED_DATA_H

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

/* One counter per process: C++ inline functions share their statics across
 * translation units; a C suite is one translation unit. */
#ifdef __cplusplus
#define MVFIT_TEST_INLINE inline
#else
#define MVFIT_TEST_INLINE static inline
#endif

/* Exit status ctest maps to "Skipped". */
#define MVFIT_TEST_SKIPPED 77

MVFIT_TEST_INLINE int *mvfit_test_skip_count(void) {
  static int n = 0;
  return &n;
}

/* MVFIT_REQUIRE_SHARED_DATA is set to anything but "" or "0". */
MVFIT_TEST_INLINE int mvfit_shared_data_required(void) {
  const char *e = getenv("MVFIT_REQUIRE_SHARED_DATA");
  return e != NULL && e[0] != '\0' && strcmp(e, "0") != 0;
}

/* True if MVFIT_SHARED_DATA/<rel> exists. */
MVFIT_TEST_INLINE int mvfit_shared_data_exists(const char *rel) {
  char p[4096];
  struct stat st;
  snprintf(p, sizeof p, "%s/%s", MVFIT_SHARED_DATA, rel);
  return stat(p, &st) == 0;
}

/* For a test that uses MVFIT_SHARED_DATA/<rel> as one input among others:
 * 1 if it exists; if not, fails the test when the data is required, else
 * counts a skip, says so and returns 0 (the test goes on without it). */
MVFIT_TEST_INLINE int mvfit_shared_data_optional(const char *rel, const char *file, int line) {
  if (mvfit_shared_data_exists(rel)) return 1;
  if (mvfit_shared_data_required()) {
    print_error("ERROR: %s/%s is absent and MVFIT_REQUIRE_SHARED_DATA is set\n", MVFIT_SHARED_DATA, rel);
    _fail(file, line); /* longjmps out of the test */
  }
  printf("skipping what needs %s/%s (absent)\n", MVFIT_SHARED_DATA, rel);
  ++*mvfit_test_skip_count();
  return 0;
}
#define MVFIT_SHARED_DATA_OPTIONAL(rel) mvfit_shared_data_optional((rel), __FILE__, __LINE__)

/* Skips (or, when required, fails) the calling cmocka test unless
 * MVFIT_SHARED_DATA/<rel> exists. A macro because skip() and fail_msg() longjmp
 * out of the test: use it first, where no C++ object with a destructor is alive
 * (ASan would report the leak). */
#define MVFIT_SKIP_WITHOUT_SHARED_DATA(rel)                                               \
  do {                                                                                    \
    if (!MVFIT_SHARED_DATA_OPTIONAL(rel)) skip();                                         \
  } while (0)

/* main's return value: cmocka's failure count, else 77 when a test skipped for
 * missing data (so ctest says "Skipped", not "Passed"), else 0. */
MVFIT_TEST_INLINE int mvfit_test_exit(int failed) {
  if (failed != 0) return failed;
  if (*mvfit_test_skip_count() > 0) {
    printf("%d test(s) or part(s) skipped: %s is absent (exit %d: ctest reports Skipped)\n",
           *mvfit_test_skip_count(), MVFIT_SHARED_DATA, MVFIT_TEST_SKIPPED);
    return MVFIT_TEST_SKIPPED;
  }
  return 0;
}

#endif /* MVFIT_TESTS_SHARED_DATA_H */
