/* Error model and version queries through the public C API. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <cmocka.h>
#include <pthread.h>

#include <mvfit/mvfit.h>

static void test_version(void **state) {
  (void)state;
  int ma = -1, mi = -1, pa = -1;
  mvfit_version_parts(&ma, &mi, &pa);
  assert_int_equal(ma, MVFIT_VERSION_MAJOR);
  assert_int_equal(mi, MVFIT_VERSION_MINOR);
  assert_int_equal(pa, MVFIT_VERSION_PATCH);
  assert_int_equal(mvfit_version(), MVFIT_VERSION_NUMBER);
  assert_string_equal(mvfit_version_string(), MVFIT_VERSION_STRING);
  char buf[64];
  snprintf(buf, sizeof buf, "%d.%d.%d", ma, mi, pa);
  assert_string_equal(buf, mvfit_version_string());
  mvfit_version_parts(NULL, NULL, NULL); /* NULLs are allowed */
}

static void test_error_last_never_null(void **state) {
  (void)state;
  mvfit_error_clear();
  const mvfit_error *e = mvfit_error_last();
  assert_non_null(e);
  assert_int_equal(e->code, MVFIT_OK);
  assert_non_null(e->message);
}

static void test_error_set_by_failing_call(void **state) {
  (void)state;
  mvfit_error_clear();
  /* An invalid log level is an argument error. */
  int rc = mvfit_log_set_callback(NULL, NULL, 42);
  assert_int_equal(rc, MVFIT_EINVAL);
  const mvfit_error *e = mvfit_error_last();
  assert_int_equal(e->code, MVFIT_EINVAL);
  assert_non_null(strstr(e->message, "min_level"));
  assert_non_null(strstr(e->message, "mvfit_log_set_callback"));
  /* A successful call does not clear the last error. */
  assert_int_equal(mvfit_log_set_callback(NULL, NULL, MVFIT_LOG_WARNING), MVFIT_OK);
  assert_int_equal(mvfit_error_last()->code, MVFIT_EINVAL);
  mvfit_error_clear();
  assert_int_equal(mvfit_error_last()->code, MVFIT_OK);
}

static void test_code_names(void **state) {
  (void)state;
  assert_string_equal(mvfit_error_code_name(MVFIT_OK), "MVFIT_OK");
  assert_string_equal(mvfit_error_code_name(MVFIT_EIO), "MVFIT_EIO");
  assert_string_equal(mvfit_error_code_name(MVFIT_EWEIGHTS), "MVFIT_EWEIGHTS");
  assert_string_equal(mvfit_error_code_name(MVFIT_EINTERNAL), "MVFIT_EINTERNAL");
  assert_string_equal(mvfit_error_code_name(12345), "MVFIT_EUNKNOWN");
  /* Pinned values. */
  assert_int_equal(MVFIT_EINVAL, -1);
  assert_int_equal(MVFIT_EIO, -3);
  assert_int_equal(MVFIT_ETRUNCATED, -5);
  assert_int_equal(MVFIT_EWEIGHTS, -10);
  assert_int_equal(MVFIT_EUNITS, -17);
  assert_int_equal(MVFIT_EINTERNAL, -100);
}

/* Errors are per thread: a failure in one thread is invisible to another. */
static void *thread_fail(void *arg) {
  (void)arg;
  mvfit_error_clear();
  int rc = mvfit_log_set_callback(NULL, NULL, -7);
  int *out = (int *)arg;
  out[0] = rc;
  out[1] = mvfit_error_last()->code;
  return NULL;
}

static void test_error_thread_local(void **state) {
  (void)state;
  mvfit_error_clear();
  int res[2] = {0, 0};
  pthread_t t;
  assert_int_equal(pthread_create(&t, NULL, thread_fail, res), 0);
  pthread_join(t, NULL);
  assert_int_equal(res[0], MVFIT_EINVAL);
  assert_int_equal(res[1], MVFIT_EINVAL);
  assert_int_equal(mvfit_error_last()->code, MVFIT_OK);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_version),
      cmocka_unit_test(test_error_last_never_null),
      cmocka_unit_test(test_error_set_by_failing_call),
      cmocka_unit_test(test_code_names),
      cmocka_unit_test(test_error_thread_local),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
