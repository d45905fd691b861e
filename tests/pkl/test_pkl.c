/* The official .pkl model files through the C API, black-box, on synthetic
 * pickles with their structure (make_pickles.py): a pickle model is the model
 * of the .npz of the same arrays (posed vertices and joints equal to 1e-12) for
 * SMPL, SMPL-H and SMPL-X shapes, Python 2's protocol 2, Python 3's protocols
 * 2 and 4, Fortran-order, big-endian and float32 arrays, numpy 2's module
 * name, chumpy objects rebuilt through copy_reg._reconstructor; every prefix of a small pickle is
 * MVFIT_ETRUNCATED; each malformed file of malformed.txt gives its code and
 * message, and a pickle calling os.system runs nothing.
 * argv[1]: the folder make_pickles.py wrote. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <cmocka.h>

#include <mvfit/mvfit.h>

#include "common/capi_test.h"

static const char *g_dir;

static const char *in_dir(const char *name) { return fixture_path(g_dir, name); }

static mvfit_model *load(const char *file) { return fixture_model(g_dir, file); }

/* Largest |a - b| of the posed mesh and joints of two models for one random
 * pose and shape (the same draws for both). */
static double forward_gap(const mvfit_model *a, const mvfit_model *b, unsigned seed) {
  const int nv = mvfit_model_num_vertices(a), nj = mvfit_model_num_joints(a), nb = mvfit_model_num_betas(a);
  double *pose = malloc(sizeof(double) * 3 * nj), *betas = malloc(sizeof(double) * nb), trans[3] = {0.1, -0.2, 0.3};
  double *va = malloc(sizeof(double) * 3 * nv), *vb = malloc(sizeof(double) * 3 * nv);
  double *ja = malloc(sizeof(double) * 3 * nj), *jb = malloc(sizeof(double) * 3 * nj);
  srand(seed);
  for (int i = 0; i < 3 * nj; ++i) pose[i] = 0.6 * rand() / RAND_MAX - 0.3;
  for (int i = 0; i < nb; ++i) betas[i] = 4.0 * rand() / RAND_MAX - 2.0;
  assert_int_equal(mvfit_model_forward(a, betas, (size_t)nb, pose, trans, va, 3 * (size_t)nv, ja, 3 * (size_t)nj), MVFIT_OK);
  assert_int_equal(mvfit_model_forward(b, betas, (size_t)nb, pose, trans, vb, 3 * (size_t)nv, jb, 3 * (size_t)nj), MVFIT_OK);
  double worst = 0;
  for (int i = 0; i < 3 * nv; ++i) worst = fmax(worst, fabs(va[i] - vb[i]));
  for (int i = 0; i < 3 * nj; ++i) worst = fmax(worst, fabs(ja[i] - jb[i]));
  free(pose), free(betas), free(va), free(vb), free(ja), free(jb);
  return worst;
}

/* The pickle's model against the npz's: counts, tree, faces, landmarks, forward. */
static void expect_same(const char *pkl, const char *npz, int joints, int betas) {
  mvfit_model *a = load(pkl), *b = load(npz);
  assert_int_equal(mvfit_model_num_joints(a), joints);
  assert_int_equal(mvfit_model_num_betas(a), betas);
  assert_int_equal(mvfit_model_num_vertices(a), mvfit_model_num_vertices(b));
  assert_int_equal(mvfit_model_num_joints(a), mvfit_model_num_joints(b));
  assert_int_equal(mvfit_model_num_betas(a), mvfit_model_num_betas(b));
  assert_int_equal(mvfit_model_num_landmarks(a), mvfit_model_num_landmarks(b));
  for (int32_t l = 0; l < mvfit_model_num_landmarks(a); ++l) { /* names and triangles */
    const char *na = NULL, *nb = NULL;
    int32_t ta[3], tb[3];
    double wa[3], wb[3];
    assert_int_equal(mvfit_model_landmark_name(a, l, &na), MVFIT_OK);
    assert_int_equal(mvfit_model_landmark_name(b, l, &nb), MVFIT_OK);
    assert_string_equal(na, nb);
    assert_int_equal(mvfit_model_landmark_triangle(ta, wa, a, (size_t)l), MVFIT_OK);
    assert_int_equal(mvfit_model_landmark_triangle(tb, wb, b, (size_t)l), MVFIT_OK);
    assert_memory_equal(ta, tb, sizeof ta);
    assert_memory_equal(wa, wb, sizeof wa);
  }
  mvfit_model_info ia = MVFIT_MODEL_INFO_INIT, ib = MVFIT_MODEL_INFO_INIT;
  assert_int_equal(mvfit_model_get_info(a, &ia), MVFIT_OK);
  assert_int_equal(mvfit_model_get_info(b, &ib), MVFIT_OK);
  assert_int_equal(ia.has_pose_correctives, 1);
  assert_int_equal(ia.has_pose_correctives, ib.has_pose_correctives);
  int32_t pa[64], pb[64];
  size_t n = 0;
  assert_int_equal(mvfit_model_joint_parents(pa, 64, &n, a), MVFIT_OK);
  assert_int_equal(mvfit_model_joint_parents(pb, 64, &n, b), MVFIT_OK);
  assert_memory_equal(pa, pb, sizeof(int32_t) * n);
  size_t nf = 0;
  assert_int_equal(mvfit_model_faces(a, NULL, 0, &nf), MVFIT_OK);
  int32_t *fa = malloc(sizeof(int32_t) * 3 * nf), *fb = malloc(sizeof(int32_t) * 3 * nf);
  assert_int_equal(mvfit_model_faces(a, fa, 3 * nf, &nf), MVFIT_OK);
  assert_int_equal(mvfit_model_faces(b, fb, 3 * nf, &nf), MVFIT_OK);
  assert_memory_equal(fa, fb, sizeof(int32_t) * 3 * nf);
  free(fa), free(fb);
  const char *name = NULL;
  assert_int_equal(mvfit_model_name(a, &name), MVFIT_OK);
  assert_int_equal(strncmp(name, pkl, strlen(name)), 0); /* the file name without .pkl */
  assert_string_equal(pkl + strlen(name), ".pkl");
  for (unsigned seed = 1; seed <= 3; ++seed) {
    const double gap = forward_gap(a, b, seed);
    printf("%s vs %s: posed vertices and joints within %.1e m\n", pkl, npz, gap);
    assert_true(gap <= 1e-12); /* the same doubles through the same code: 0 */
  }
  mvfit_model_free(a);
  mvfit_model_free(b);
}

static void test_smpl(void **state) {
  (void)state;
  expect_same("smpl.pkl", "smpl.npz", 24, 10);          /* Python 2, protocol 2 */
  expect_same("smpl_p2.pkl", "smpl.npz", 24, 10);       /* Python 3, protocol 2 */
  expect_same("smpl_p4.pkl", "smpl.npz", 24, 10);       /* Python 3, protocol 4 */
  expect_same("smpl_fortran.pkl", "smpl.npz", 24, 10);  /* Fortran-order arrays */
  expect_same("smpl32.pkl", "smpl32.npz", 24, 10);      /* float32 arrays */
  expect_same("smpl_bigendian.pkl", "smpl.npz", 24, 10);  /* '>f8' and '>u4' arrays */
  expect_same("smpl_numpy2.pkl", "smpl.npz", 24, 10);     /* numpy._core.multiarray */
  expect_same("smpl_reconstructor.pkl", "smpl.npz", 24, 10); /* Ch by copy_reg._reconstructor */
}

static void test_smplh_smplx(void **state) {
  (void)state;
  expect_same("smplh.pkl", "smplh.npz", 52, 16);
  expect_same("smplx.pkl", "smplx.npz", 55, 300); /* the 100 expression columns set aside */
  /* SMPL-X's face embedding from both: face_0..face_67 in triangles. */
  mvfit_model *x = load("smplx.pkl");
  assert_int_equal(mvfit_model_num_landmarks(x), 68);
  int32_t idx = -1, tri[3];
  double w[3];
  assert_int_equal(mvfit_model_landmark_find(x, "face_17", &idx), MVFIT_OK);
  assert_int_equal(mvfit_model_landmark_triangle(tri, w, x, (size_t)idx), MVFIT_OK);
  assert_true(fabs(w[0] + w[1] + w[2] - 1.0) < 1e-12 && w[1] != 0.0);
  mvfit_model_free(x);
}

static long file_size(FILE *f) {
  fseek(f, 0, SEEK_END);
  const long n = ftell(f);
  fseek(f, 0, SEEK_SET);
  return n;
}

static void test_every_prefix_truncated(void **state) {
  (void)state;
  mvfit_model_free(load("tiny.pkl"));
  FILE *f = fopen(in_dir("tiny.pkl"), "rb");
  assert_non_null(f);
  const long n = file_size(f);
  unsigned char *bytes = malloc((size_t)n);
  assert_int_equal(fread(bytes, 1, (size_t)n, f), (size_t)n);
  fclose(f);
  const char *cut = in_dir("prefix.pkl");
  for (long len = 0; len < n; ++len) {
    FILE *o = fopen(cut, "wb");
    assert_non_null(o);
    assert_int_equal(fwrite(bytes, 1, (size_t)len, o), (size_t)len);
    fclose(o);
    mvfit_model *m = (mvfit_model *)1;
    const int rc = mvfit_model_load(&m, cut);
    assert_null(m);
    /* An empty file is not a pickle (the .npz reader refuses it); any other
     * prefix ends inside the pickle: cut short, never another error. */
    if (len == 0) assert_true(rc == MVFIT_EFORMAT || rc == MVFIT_ETRUNCATED);
    else if (rc != MVFIT_ETRUNCATED) fail_msg("prefix of %ld bytes: %s", len, mvfit_error_last()->message);
  }
  printf("tiny.pkl: all %ld prefixes refused as truncated\n", n);
  unlink(cut);
  free(bytes);
}

static void test_malformed(void **state) {
  (void)state;
  FILE *f = fopen(in_dir("malformed.txt"), "r");
  assert_non_null(f);
  char line[1024];
  int count = 0;
  while (fgets(line, sizeof line, f)) {
    char file[256], code[64];
    int used = 0;
    if (sscanf(line, "%255s %63s %n", file, code, &used) != 2) continue;
    char *needle = line + used;
    needle[strcspn(needle, "\n")] = '\0';
    mvfit_model *m = (mvfit_model *)1;
    const int rc = mvfit_model_load(&m, in_dir(file));
    const mvfit_error *e = mvfit_error_last();
    if (strcmp(mvfit_error_code_name(rc), code) != 0 || strstr(e->message, needle) == NULL)
      fail_msg("%s: want %s '%s', got %s: %s", file, code, needle, mvfit_error_code_name(rc), e->message);
    assert_null(m);
    assert_non_null(strstr(e->message, file)); /* the message names the file */
    ++count;
  }
  fclose(f);
  printf("%d malformed pickles refused with their code and message\n", count);
  assert_true(count >= 25);
  /* The os.system pickles asked for `touch PWNED`: nothing ran. */
  assert_int_equal(access(in_dir("PWNED"), F_OK), -1);
}

int main(int argc, char **argv) {
  if (argc < 2) {
    fprintf(stderr, "usage: %s FIXTURE_DIR\n", argv[0]);
    return 2;
  }
  g_dir = argv[1];
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_smpl),
      cmocka_unit_test(test_smplh_smplx),
      cmocka_unit_test(test_every_prefix_truncated),
      cmocka_unit_test(test_malformed),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
