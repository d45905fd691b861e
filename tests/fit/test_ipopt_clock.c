/* Ipopt's clocks in a process linked with libmvfit.so (src/core/fit/ipopt_clock.cpp):
 * the symbols libipopt calls resolve to libmvfit's definitions, which count
 * wall-clock time (a CPU clock would not advance during a sleep) without a
 * system call, and the system time reads 0. */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include <mvfit/mvfit.h>

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

typedef double (*clock_fn)(void);

static void test_resolves_to_libmvfit(void **state) {
  (void)state;
  /* Make sure libmvfit is loaded and used (the linker keeps it anyway). */
  assert_non_null(mvfit_version_string());
  const char *names[] = {"_ZN5Ipopt7CpuTimeEv", "_ZN5Ipopt7SysTimeEv"};
  for (int i = 0; i < 2; ++i) {
    void *f = dlsym(RTLD_DEFAULT, names[i]);
    assert_non_null(f);
    Dl_info info;
    assert_true(dladdr(f, &info) != 0);
    printf("%s -> %s\n", names[i], info.dli_fname);
    assert_non_null(strstr(info.dli_fname, "libmvfit"));
  }
}

static void test_wall_clock_semantics(void **state) {
  (void)state;
  clock_fn cpu, sys;
  void *p = dlsym(RTLD_DEFAULT, "_ZN5Ipopt7CpuTimeEv");
  void *q = dlsym(RTLD_DEFAULT, "_ZN5Ipopt7SysTimeEv");
  assert_non_null(p);
  assert_non_null(q);
  memcpy(&cpu, &p, sizeof cpu);
  memcpy(&sys, &q, sizeof sys);
  const double t0 = cpu();
  const struct timespec nap = {0, 60 * 1000 * 1000};
  nanosleep(&nap, NULL);
  const double t1 = cpu();
  printf("CpuTime advanced %.4f s over a 0.060 s sleep\n", t1 - t0);
  assert_true(t1 - t0 >= 0.055);
  assert_true(t1 - t0 < 5.0);
  assert_true(sys() == 0.0);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_resolves_to_libmvfit),
      cmocka_unit_test(test_wall_clock_semantics),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
