/* Sweep entries of mvfit/common.h: the error model, versions, logging. */
#include <limits.h>

#include "sweep/sweep.h"

static void error_last(const sweep_fixture *fx) {
  (void)fx;
  mvfit_error_clear();
  const mvfit_error *e = mvfit_error_last();
  assert_non_null(e);
  assert_int_equal(e->code, MVFIT_OK);
  assert_non_null(e->message);
  /* A failing call is seen here, with its message. */
  assert_int_equal(mvfit_log_set_callback(NULL, NULL, 99), MVFIT_EINVAL);
  assert_int_equal(mvfit_error_last()->code, MVFIT_EINVAL);
  assert_non_null(strstr(mvfit_error_last()->message, "mvfit_log_set_callback"));
}

static void error_clear(const sweep_fixture *fx) {
  (void)fx;
  assert_int_equal(mvfit_log_set_callback(NULL, NULL, -3), MVFIT_EINVAL);
  mvfit_error_clear();
  assert_int_equal(mvfit_error_last()->code, MVFIT_OK);
  assert_non_null(mvfit_error_last()->message);
  mvfit_error_clear(); /* twice is fine */
  assert_int_equal(mvfit_error_last()->code, MVFIT_OK);
}

static void error_code_name(const sweep_fixture *fx) {
  (void)fx;
  const int codes[] = {MVFIT_OK,        MVFIT_EINVAL,     MVFIT_ENOMEM,   MVFIT_EIO,       MVFIT_EFORMAT,
                       MVFIT_ETRUNCATED, MVFIT_EMISSING,  MVFIT_ESHAPE,   MVFIT_ENONFINITE, MVFIT_ETREE,
                       MVFIT_EWEIGHTS,  MVFIT_EVERSION,   MVFIT_EBUFSIZE, MVFIT_ENOTFOUND, MVFIT_EDEGENERATE,
                       MVFIT_ENODATA,   MVFIT_ESOLVER,    MVFIT_EUNITS,   MVFIT_EINTERNAL};
  const size_t n = sizeof codes / sizeof codes[0];
  for (size_t i = 0; i < n; ++i) {
    const char *a = mvfit_error_code_name(codes[i]);
    assert_non_null(a);
    assert_true(strncmp(a, "MVFIT_", 6) == 0 && strcmp(a, "MVFIT_EUNKNOWN") != 0);
    for (size_t j = 0; j < i; ++j) assert_string_not_equal(a, mvfit_error_code_name(codes[j]));
  }
  for (int bad = -99; bad <= 5; bad += 104) assert_string_equal(mvfit_error_code_name(bad), "MVFIT_EUNKNOWN");
  assert_string_equal(mvfit_error_code_name(INT_MIN), "MVFIT_EUNKNOWN");
  assert_string_equal(mvfit_error_code_name(INT_MAX), "MVFIT_EUNKNOWN");
}

static void version(const sweep_fixture *fx) {
  (void)fx;
  assert_int_equal(mvfit_version(), MVFIT_VERSION_NUMBER);
}

static void version_string(const sweep_fixture *fx) {
  (void)fx;
  assert_non_null(mvfit_version_string());
  assert_string_equal(mvfit_version_string(), MVFIT_VERSION_STRING);
}

static void version_parts(const sweep_fixture *fx) {
  (void)fx;
  int ma = -1, mi = -1, pa = -1;
  mvfit_version_parts(NULL, NULL, NULL); /* any pointer may be NULL */
  mvfit_version_parts(&ma, NULL, NULL);
  mvfit_version_parts(NULL, &mi, &pa);
  assert_int_equal(ma, MVFIT_VERSION_MAJOR);
  assert_int_equal(mi, MVFIT_VERSION_MINOR);
  assert_int_equal(pa, MVFIT_VERSION_PATCH);
}

static void log_set_callback(const sweep_fixture *fx) {
  (void)fx;
  EXPECT(mvfit_log_set_callback(NULL, NULL, -1), MVFIT_EINVAL);
  EXPECT(mvfit_log_set_callback(NULL, NULL, MVFIT_LOG_ERROR + 1), MVFIT_EINVAL);
  EXPECT(mvfit_log_set_callback(NULL, NULL, INT_MIN), MVFIT_EINVAL);
  EXPECT_OK(mvfit_log_set_callback(NULL, NULL, MVFIT_LOG_WARNING)); /* the default again */
}

const sweep_entry sweep_common[] = {
    {"mvfit_error_last", error_last},
    {"mvfit_error_clear", error_clear},
    {"mvfit_error_code_name", error_code_name},
    {"mvfit_version", version},
    {"mvfit_version_string", version_string},
    {"mvfit_version_parts", version_parts},
    {"mvfit_log_set_callback", log_set_callback},
    {NULL, NULL},
};
