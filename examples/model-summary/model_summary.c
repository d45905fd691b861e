/* Prints a body model's summary (counts, rest height, joints, landmarks) and
 * writes its rest mesh (beta = 0, zero pose) as a Wavefront OBJ, plus the model
 * as an SMPL-format .npz. Uses only the public C API.
 *
 *   model-summary [--model FILE.npz] [--out DIR]
 * Without --model the embedded default (MakeHuman body) is used; DIR defaults to
 * ./mvfit-demo-out and is created if needed. */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <mvfit/mvfit.h>

static int fail_api(const char *what) {
  const mvfit_error *e = mvfit_error_last();
  fprintf(stderr, "model-summary: %s failed: %s (%s)\n", what, e->message,
          mvfit_error_code_name(e->code));
  return 1;
}

static int write_obj(const char *path, const mvfit_model *m, const double *v, int nv,
                     const int32_t *f, int nf) {
  FILE *fp = fopen(path, "w");
  if (!fp) {
    fprintf(stderr, "model-summary: cannot write %s: %s\n", path, strerror(errno));
    return 1;
  }
  const char *name = "model";
  mvfit_model_name(m, &name);
  fprintf(fp, "# %s rest mesh (beta = 0, zero pose), metres, y up; written by mvfit %s\n", name,
          mvfit_version_string());
  fprintf(fp, "o %s\n", name);
  for (int i = 0; i < nv; ++i) fprintf(fp, "v %.6f %.6f %.6f\n", v[3 * i], v[3 * i + 1], v[3 * i + 2]);
  for (int k = 0; k < nf; ++k) fprintf(fp, "f %d %d %d\n", f[3 * k] + 1, f[3 * k + 1] + 1, f[3 * k + 2] + 1);
  if (fclose(fp) != 0) {
    fprintf(stderr, "model-summary: error writing %s\n", path);
    return 1;
  }
  return 0;
}

int main(int argc, char **argv) {
  const char *model_path = NULL, *out_dir = "mvfit-demo-out";
  for (int i = 1; i < argc; ++i) {
    if (!strcmp(argv[i], "--model") && i + 1 < argc) model_path = argv[++i];
    else if (!strcmp(argv[i], "--out") && i + 1 < argc) out_dir = argv[++i];
    else {
      fprintf(stderr, "usage: %s [--model FILE.npz] [--out DIR]\n", argv[0]);
      return 2;
    }
  }

  mvfit_model *m = NULL;
  if (model_path ? mvfit_model_load(&m, model_path) : mvfit_model_new_default(&m))
    return fail_api(model_path ? "mvfit_model_load" : "mvfit_model_new_default");

  mvfit_model_info info = MVFIT_MODEL_INFO_INIT;
  const char *name = NULL;
  if (mvfit_model_get_info(m, &info) || mvfit_model_name(m, &name)) return fail_api("query");
  printf("mvfit %s - body model '%s'\n", mvfit_version_string(), name);
  printf("  vertices   %d\n  faces      %d\n  joints     %d\n  betas      %d\n  landmarks  %d\n",
         info.num_vertices, info.num_faces, info.num_joints, info.num_betas, info.num_landmarks);
  printf("  rest height %.3f m (y from %.3f to %.3f), width %.3f m, depth %.3f m\n",
         info.rest_height, info.rest_min[1], info.rest_max[1], info.rest_max[0] - info.rest_min[0],
         info.rest_max[2] - info.rest_min[2]);

  const int nv = info.num_vertices, nf = info.num_faces;
  double *v = malloc(sizeof(double) * 3 * (size_t)nv);
  int32_t *f = malloc(sizeof(int32_t) * 3 * (size_t)(nf > 0 ? nf : 1));
  double joints[72];
  int32_t parents[24];
  if (!v || !f) {
    fprintf(stderr, "model-summary: out of memory\n");
    return 1;
  }
  if (mvfit_model_forward(m, NULL, 0, NULL, NULL, v, 3 * (size_t)nv, joints, 72))
    return fail_api("mvfit_model_forward");
  if (mvfit_model_faces(m, f, 3 * (size_t)nf, NULL)) return fail_api("mvfit_model_faces");
  if (mvfit_model_parents(m, parents, 24)) return fail_api("mvfit_model_parents");

  printf("  joints (rest, metres):\n");
  for (int j = 0; j < 24; ++j) {
    const char *jn = "?", *pn = "-";
    mvfit_model_joint_name(m, j, &jn);
    if (parents[j] >= 0) mvfit_model_joint_name(m, parents[j], &pn);
    printf("    %2d %-15s parent %-15s (% .3f, % .3f, % .3f)\n", j, jn, pn, joints[3 * j],
           joints[3 * j + 1], joints[3 * j + 2]);
  }
  printf("  landmarks (rest, metres):\n");
  for (int k = 0; k < info.num_landmarks; ++k) {
    const char *ln = "?";
    int32_t vid = 0;
    if (mvfit_model_landmark_name(m, k, &ln) || mvfit_model_landmark_vertex(m, k, &vid))
      return fail_api("landmark query");
    printf("    %-16s vertex %6d (% .3f, % .3f, % .3f)\n", ln, vid, v[3 * vid], v[3 * vid + 1],
           v[3 * vid + 2]);
  }

  if (mkdir(out_dir, 0755) != 0 && errno != EEXIST) {
    fprintf(stderr, "model-summary: cannot create %s: %s\n", out_dir, strerror(errno));
    return 1;
  }
  char path[4096];
  snprintf(path, sizeof path, "%s/%s.obj", out_dir, name);
  if (write_obj(path, m, v, nv, f, nf)) return 1;
  printf("wrote %s\n", path);
  snprintf(path, sizeof path, "%s/%s.npz", out_dir, name);
  if (mvfit_model_save_npz(m, path)) return fail_api("mvfit_model_save_npz");
  printf("wrote %s\n", path);
  free(v);
  free(f);
  mvfit_model_free(m);
  return 0;
}
