// bench_model: what the embedded default body costs a process, through the public
// C API: the first mvfit_model_new_default() (decoding the embedded .npz into the
// model, once per process), later calls (a handle to the same model), and the
// resident memory the model adds (VmRSS from /proc/self/status before and after).
// The memory of the model's arrays themselves is printed from its counts.
//   bench_model [REPEATS]    default 20 loads of a file saved from the default,
//                            for the median time of a load independent of the
//                            first call's page faults on the library's data
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "mvfit/model.h"

static double now_ms(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}

static long rss_kb(void) {
  FILE *f = fopen("/proc/self/status", "r");
  char line[256];
  long kb = -1;
  while (f && fgets(line, sizeof line, f))
    if (strncmp(line, "VmRSS:", 6) == 0) kb = atol(line + 6);
  if (f) fclose(f);
  return kb;
}

static int cmp(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return x < y ? -1 : x > y;
}

int main(int argc, char **argv) {
  int repeats = argc > 1 ? atoi(argv[1]) : 20;
  if (repeats < 1 || repeats > 1000) repeats = 20;
  const long rss0 = rss_kb();
  mvfit_model *m = NULL;
  double t0 = now_ms();
  if (mvfit_model_new_default(&m) != MVFIT_OK) {
    fprintf(stderr, "bench_model: %s\n", mvfit_error_last()->message);
    return 1;
  }
  const double first = now_ms() - t0;
  const long rss1 = rss_kb();
  mvfit_model *again = NULL;
  t0 = now_ms();
  mvfit_model_new_default(&again);
  const double second = now_ms() - t0;
  mvfit_model_free(again);

  mvfit_model_info info = MVFIT_MODEL_INFO_INIT;
  mvfit_model_get_info(m, &info);
  const double n = info.num_vertices, b = info.num_betas;
  /* doubles: v_template 3N, shapedirs 3NB, J_regressor 24N, weights 24N; int32 faces 3F */
  const double arrays_mb = (8.0 * (3 * n + 3 * n * b + 48 * n) + 4.0 * 3 * info.num_faces) / 1e6;
  printf("default model: %d vertices, %d faces, %d betas, pose correctives: %s\n",
         info.num_vertices, info.num_faces, info.num_betas, info.has_pose_correctives ? "yes" : "none");
  printf("first mvfit_model_new_default: %.1f ms; later calls: %.3f ms\n", first, second);
  printf("resident memory: %.1f MB before, %.1f MB after (+%.1f MB); the model's arrays: %.1f MB\n",
         rss0 / 1024.0, rss1 / 1024.0, (rss1 - rss0) / 1024.0, arrays_mb);

  /* Loads of the same model from a file: the decode alone, repeated. */
  char path[] = "/tmp/bench_model_XXXXXX.npz";
  int fd = mkstemps(path, 4);
  if (fd < 0) return 1;
  if (mvfit_model_save_npz(m, path) != MVFIT_OK) {
    fprintf(stderr, "bench_model: %s\n", mvfit_error_last()->message);
    return 1;
  }
  double *t = malloc(sizeof(double) * repeats);
  for (int i = 0; i < repeats; ++i) {
    mvfit_model *x = NULL;
    t0 = now_ms();
    mvfit_model_load(&x, path);
    t[i] = now_ms() - t0;
    mvfit_model_free(x);
  }
  qsort(t, repeats, sizeof(double), cmp);
  printf("mvfit_model_load of it saved as .npz (float64, with zero posedirs for SMPL tools): "
         "median %.1f ms, min %.1f ms over %d loads\n", t[repeats / 2], t[0], repeats);
  remove(path);
  free(t);
  mvfit_model_free(m);
  return 0;
}
