/* The model C API, black-box: every malformed-model case is its own test that
 * checks the exact code (and that the message names the culprit), plus the
 * queries, buffers, forward against a numpy LBS reference, save/load and the
 * default model. argv[1]: files of make_models.py; argv[2]: a scratch dir. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <cmocka.h>
#include <pthread.h>

#include <mvfit/mvfit.h>

#define N 40
#define F 30
#define B 4

static const char *g_dir, *g_tmp;

static char *path_in(const char *dir, const char *name) {
  static char buf[4][4096];
  static int slot;
  char *p = buf[slot++ % 4];
  snprintf(p, sizeof buf[0], "%s/%s", dir, name);
  return p;
}

static void expect_load(const char *file, int code, const char *needle) {
  mvfit_model *m = (mvfit_model *)(uintptr_t)1; /* must be reset to NULL */
  mvfit_error_clear();
  int rc = mvfit_model_load(&m, path_in(g_dir, file));
  const mvfit_error *e = mvfit_error_last();
  if (rc != code || e->code != code || (needle && !strstr(e->message, needle)))
    fail_msg("%s: got %s '%s', expected %s with '%s'", file, mvfit_error_code_name(rc), e->message,
             mvfit_error_code_name(code), needle ? needle : "");
  assert_null(m);
}

static mvfit_model *load_ok(const char *file) {
  mvfit_model *m = NULL;
  int rc = mvfit_model_load(&m, path_in(g_dir, file));
  if (rc != MVFIT_OK) fail_msg("%s: %s", file, mvfit_error_last()->message);
  assert_non_null(m);
  return m;
}

/* One test per malformed file: name, expected code, a message fragment. */
#define LOAD_CASE(name, code, needle) \
  static void test_##name(void **s) { (void)s; expect_load(#name ".npz", code, needle); }
LOAD_CASE(missing_v_template, MVFIT_EMISSING, "'v_template'")
LOAD_CASE(missing_shapedirs, MVFIT_EMISSING, "'shapedirs'")
LOAD_CASE(missing_J_regressor, MVFIT_EMISSING, "'J_regressor'")
LOAD_CASE(missing_weights, MVFIT_EMISSING, "'weights'")
LOAD_CASE(missing_kintree_table, MVFIT_EMISSING, "'kintree_table'")
LOAD_CASE(missing_f, MVFIT_EMISSING, "'f'")
LOAD_CASE(missing_landmark_vertices, MVFIT_EMISSING, "'landmark_vertices'")
LOAD_CASE(missing_landmark_names, MVFIT_EMISSING, "'landmark_names'")
LOAD_CASE(shape_v_template, MVFIT_ESHAPE, "'v_template' must have shape (N, 3) with N >= 1, got (40, 4)")
LOAD_CASE(shape_shapedirs, MVFIT_ESHAPE, "'shapedirs' must have shape (N, 3, B) = (40, 3, B), got (40, 2, 4)")
LOAD_CASE(shape_shapedirs_n, MVFIT_ESHAPE, "got (39, 3, 4)")
LOAD_CASE(shape_posedirs, MVFIT_ESHAPE, "'posedirs' must have shape (N, 3, 9(J-1)) = (40, 3, 207), got (40, 3, 200)")
LOAD_CASE(shape_J_regressor, MVFIT_ESHAPE, "'J_regressor' must have shape (J, N) = (24, 40) (J from kintree_table), got (23, 40)")
LOAD_CASE(shape_J_regressor_n, MVFIT_ESHAPE, "got (24, 41)")
LOAD_CASE(shape_weights, MVFIT_ESHAPE, "'weights' must have shape (N, J) = (40, 24) (J from kintree_table), got (40, 23)")
LOAD_CASE(shape_kintree_table, MVFIT_ESHAPE, "'J_regressor' must have shape (J, N) = (23, 40) (J from kintree_table), got (24, 40)")
LOAD_CASE(shape_f, MVFIT_ESHAPE, "'f' must have shape (F, 3), got (30, 4)")
LOAD_CASE(shape_landmarks, MVFIT_ESHAPE, "'landmark_vertices'")
LOAD_CASE(dtype_v_template, MVFIT_ESHAPE, "'v_template' has non-numeric dtype '<U1'")
LOAD_CASE(dtype_weights_complex, MVFIT_ESHAPE, "'weights': unsupported dtype '<c16'")
LOAD_CASE(dtype_landmark_names, MVFIT_ESHAPE, "'landmark_names' must be a string array")
LOAD_CASE(nan_v_template, MVFIT_ENONFINITE, "v_template: non-finite value nan at row 5, column 1")
LOAD_CASE(inf_v_template, MVFIT_ENONFINITE, "v_template: non-finite value inf at row 0, column 0")
LOAD_CASE(nan_shapedirs, MVFIT_ENONFINITE, "shapedirs: non-finite value nan at row 7, column 3")
LOAD_CASE(inf_posedirs, MVFIT_ENONFINITE, "posedirs: non-finite value -inf at row 23, column 100")
LOAD_CASE(nan_J_regressor, MVFIT_ENONFINITE, "J_regressor: non-finite value nan at row 3, column 9")
LOAD_CASE(inf_weights, MVFIT_ENONFINITE, "weights: non-finite value inf at row 4, column 4")
LOAD_CASE(nan_f32, MVFIT_ENONFINITE, "v_template")
LOAD_CASE(tree_cycle, MVFIT_ETREE, "joint 4 is on a cycle")
LOAD_CASE(tree_self, MVFIT_ETREE, "joint 10 is its own parent")
LOAD_CASE(tree_two_roots, MVFIT_ETREE, "joint 12 is a second root")
LOAD_CASE(tree_out_of_range, MVFIT_ETREE, "joint 16 has out-of-range parent 24")
LOAD_CASE(tree_negative, MVFIT_ETREE, "joint 16 has out-of-range parent -5")
LOAD_CASE(tree_uint32_max, MVFIT_ETREE, "joint 3 has out-of-range parent 4294967295")
LOAD_CASE(weights_row, MVFIT_EWEIGHTS, "weights: row 6 sums to 1.002")
LOAD_CASE(faces_range, MVFIT_EINVAL, "face 2 has vertex index 40 out of range 0..39")
LOAD_CASE(landmark_range, MVFIT_EINVAL, "landmark 'nose' (entry 0) has vertex 40")
LOAD_CASE(text, MVFIT_EFORMAT, "not a zip archive")
LOAD_CASE(zip_without_npy, MVFIT_EFORMAT, "without .npy members")
LOAD_CASE(zip_bad_npy, MVFIT_EFORMAT, "bad .npy header")

static void test_nonexistent_and_directory(void **s) {
  (void)s;
  expect_load("no_such_file.npz", MVFIT_EIO, "cannot open");
  mvfit_model *m = NULL;
  assert_int_equal(mvfit_model_load(&m, g_dir), MVFIT_EIO);
  assert_non_null(strstr(mvfit_error_last()->message, "directory"));
  assert_null(m);
}

/* Prefixes of a valid file, cut at several lengths, are all "truncated". */
static void check_truncations(const char *file) {
  FILE *fp = fopen(path_in(g_dir, file), "rb");
  assert_non_null(fp);
  fseek(fp, 0, SEEK_END);
  long size = ftell(fp);
  fseek(fp, 0, SEEK_SET);
  unsigned char *bytes = malloc((size_t)size);
  assert_int_equal(fread(bytes, 1, (size_t)size, fp), (size_t)size);
  fclose(fp);
  const long cuts[] = {0, 1, 2, 3, 4, 29, 30, 64, 100, 1000, size / 3, size / 2,
                       size - 1000, size - 100, size - 23, size - 22, size - 21, size - 1};
  for (size_t k = 0; k < sizeof cuts / sizeof cuts[0]; ++k) {
    const char *cut = path_in(g_tmp, "cut.npz");
    FILE *out = fopen(cut, "wb");
    assert_non_null(out);
    assert_int_equal(fwrite(bytes, 1, (size_t)cuts[k], out), (size_t)cuts[k]);
    fclose(out);
    mvfit_model *m = NULL;
    int rc = mvfit_model_load(&m, cut);
    if (rc != MVFIT_ETRUNCATED)
      fail_msg("%s cut at %ld of %ld bytes: got %s '%s'", file, cuts[k], size,
               mvfit_error_code_name(rc), mvfit_error_last()->message);
    assert_null(m);
  }
  free(bytes);
}
static void test_truncated(void **s) { (void)s; check_truncations("valid.npz"); }
static void test_truncated_compressed(void **s) { (void)s; check_truncations("valid_compressed.npz"); }

static void test_null_arguments(void **s) {
  (void)s;
  mvfit_model *m = NULL;
  assert_int_equal(mvfit_model_load(NULL, "x.npz"), MVFIT_EINVAL);
  assert_int_equal(mvfit_model_load(&m, NULL), MVFIT_EINVAL);
  assert_non_null(strstr(mvfit_error_last()->message, "path must not be NULL"));
  assert_int_equal(mvfit_model_new_default(NULL), MVFIT_EINVAL);
  mvfit_model_free(NULL); /* no-op */
  assert_int_equal(mvfit_model_num_vertices(NULL), MVFIT_EINVAL);
  assert_int_equal(mvfit_model_num_faces(NULL), MVFIT_EINVAL);
  assert_int_equal(mvfit_model_num_joints(NULL), MVFIT_EINVAL);
  assert_int_equal(mvfit_model_num_betas(NULL), MVFIT_EINVAL);
  assert_int_equal(mvfit_model_num_landmarks(NULL), MVFIT_EINVAL);
  mvfit_model_info info = MVFIT_MODEL_INFO_INIT;
  assert_int_equal(mvfit_model_get_info(NULL, &info), MVFIT_EINVAL);
  m = load_ok("valid.npz");
  const char *str = NULL;
  int32_t i32 = 0, buf[72];
  assert_int_equal(mvfit_model_get_info(m, NULL), MVFIT_EINVAL);
  assert_int_equal(mvfit_model_name(m, NULL), MVFIT_EINVAL);
  assert_int_equal(mvfit_model_name(NULL, &str), MVFIT_EINVAL);
  assert_int_equal(mvfit_model_faces(NULL, buf, 72, NULL), MVFIT_EINVAL);
  assert_int_equal(mvfit_model_faces(m, NULL, 10, NULL), MVFIT_EINVAL);
  assert_int_equal(mvfit_model_parents(m, NULL, 24), MVFIT_EINVAL);
  assert_int_equal(mvfit_model_parents(NULL, buf, 24), MVFIT_EINVAL);
  assert_int_equal(mvfit_model_joint_name(m, 0, NULL), MVFIT_EINVAL);
  assert_int_equal(mvfit_model_joint_name(NULL, 0, &str), MVFIT_EINVAL);
  assert_int_equal(mvfit_model_joint_find(m, NULL, &i32), MVFIT_EINVAL);
  assert_int_equal(mvfit_model_joint_find(m, "pelvis", NULL), MVFIT_EINVAL);
  assert_int_equal(mvfit_model_landmark_find(m, NULL, &i32), MVFIT_EINVAL);
  assert_int_equal(mvfit_model_landmark_find(NULL, "nose", &i32), MVFIT_EINVAL);
  assert_int_equal(mvfit_model_landmark_name(NULL, 0, &str), MVFIT_EINVAL);
  assert_int_equal(mvfit_model_landmark_vertex(NULL, 0, &i32), MVFIT_EINVAL);
  double v[3 * N];
  assert_int_equal(mvfit_model_forward(NULL, NULL, 0, NULL, NULL, v, 3 * N, NULL, 0), MVFIT_EINVAL);
  assert_int_equal(mvfit_model_forward(m, NULL, 2, NULL, NULL, v, 3 * N, NULL, 0), MVFIT_EINVAL);
  assert_int_equal(mvfit_model_save_npz(m, NULL), MVFIT_EINVAL);
  assert_int_equal(mvfit_model_save_npz(NULL, "x.npz"), MVFIT_EINVAL);
  mvfit_model_free(m);
}

static const int32_t kSmplParents[24] = {-1, 0, 0, 0, 1, 2, 3, 4, 5, 6, 7, 8,
                                         9, 9, 9, 12, 13, 14, 16, 17, 18, 19, 20, 21};

static void test_queries(void **s) {
  (void)s;
  mvfit_model *m = load_ok("valid.npz");
  assert_int_equal(mvfit_model_num_vertices(m), N);
  assert_int_equal(mvfit_model_num_faces(m), F);
  assert_int_equal(mvfit_model_num_joints(m), 24);
  assert_int_equal(mvfit_model_num_betas(m), B);
  assert_int_equal(mvfit_model_num_landmarks(m), 0); /* 40 vertices: no SMPL defaults */
  const char *name = NULL;
  assert_int_equal(mvfit_model_name(m, &name), MVFIT_OK);
  assert_string_equal(name, "valid");

  mvfit_model_info info = MVFIT_MODEL_INFO_INIT;
  assert_int_equal(mvfit_model_get_info(m, &info), MVFIT_OK);
  assert_int_equal(info.num_vertices, N);
  assert_int_equal(info.num_faces, F);
  assert_int_equal(info.num_joints, 24);
  assert_int_equal(info.num_betas, B);
  assert_int_equal(info.num_pose_params, 72);
  assert_int_equal(info.has_pose_correctives, 1);
  double v[3 * N];
  assert_int_equal(mvfit_model_forward(m, NULL, 0, NULL, NULL, v, 3 * N, NULL, 0), MVFIT_OK);
  double lo = 1e9, hi = -1e9;
  for (int i = 0; i < N; ++i) {
    lo = fmin(lo, v[3 * i + 1]);
    hi = fmax(hi, v[3 * i + 1]);
  }
  assert_true(fabs(info.rest_height - (hi - lo)) < 1e-12);
  assert_true(fabs(info.rest_min[1] - lo) < 1e-12 && fabs(info.rest_max[1] - hi) < 1e-12);
  info.version = 99;
  assert_int_equal(mvfit_model_get_info(m, &info), MVFIT_EVERSION);

  int32_t faces[3 * F + 1];
  size_t count = 0;
  assert_int_equal(mvfit_model_faces(m, NULL, 0, &count), MVFIT_OK); /* size query */
  assert_int_equal(count, F);
  faces[3 * F - 1] = -7;
  assert_int_equal(mvfit_model_faces(m, faces, 3 * F - 1, &count), MVFIT_EBUFSIZE);
  assert_int_equal(count, F);
  assert_int_equal(faces[3 * F - 1], -7); /* nothing written */
  assert_int_equal(mvfit_model_faces(m, faces, 3 * F + 1, NULL), MVFIT_OK);
  for (int k = 0; k < 3 * F; ++k) assert_true(faces[k] >= 0 && faces[k] < N);

  int32_t parents[24];
  assert_int_equal(mvfit_model_parents(m, parents, 23), MVFIT_EBUFSIZE);
  assert_int_equal(mvfit_model_parents(m, parents, 24), MVFIT_OK);
  assert_memory_equal(parents, kSmplParents, sizeof parents); /* root forced to -1 */

  assert_int_equal(mvfit_model_joint_name(m, 0, &name), MVFIT_OK);
  assert_string_equal(name, "pelvis");
  assert_int_equal(mvfit_model_joint_name(m, 16, &name), MVFIT_OK);
  assert_string_equal(name, "left_shoulder");
  assert_int_equal(mvfit_model_joint_name(m, 23, &name), MVFIT_OK);
  assert_string_equal(name, "right_hand");
  assert_int_equal(mvfit_model_joint_name(m, 24, &name), MVFIT_EINVAL);
  assert_int_equal(mvfit_model_joint_name(m, -1, &name), MVFIT_EINVAL);
  int32_t idx = -1;
  assert_int_equal(mvfit_model_joint_find(m, "left_knee", &idx), MVFIT_OK);
  assert_int_equal(idx, 4);
  assert_int_equal(mvfit_model_joint_find(m, "tail", &idx), MVFIT_ENOTFOUND);
  assert_int_equal(mvfit_model_landmark_find(m, "nose", &idx), MVFIT_ENOTFOUND);
  assert_int_equal(mvfit_model_landmark_name(m, 0, &name), MVFIT_EINVAL);
  mvfit_model_free(m);
}

static void test_landmarks(void **s) {
  (void)s;
  mvfit_model *m = load_ok("valid_landmarks.npz");
  assert_int_equal(mvfit_model_num_landmarks(m), 3);
  int32_t idx = -1, vid = -1;
  const char *name = NULL;
  assert_int_equal(mvfit_model_landmark_find(m, "left_heel", &idx), MVFIT_OK);
  assert_int_equal(idx, 1);
  assert_int_equal(mvfit_model_landmark_vertex(m, idx, &vid), MVFIT_OK);
  assert_int_equal(vid, 17);
  assert_int_equal(mvfit_model_landmark_name(m, 2, &name), MVFIT_OK);
  assert_string_equal(name, "right_big_toe");
  assert_int_equal(mvfit_model_landmark_find(m, "chin", &idx), MVFIT_ENOTFOUND);
  assert_non_null(strstr(mvfit_error_last()->message, "'chin'"));
  assert_int_equal(mvfit_model_landmark_name(m, 3, &name), MVFIT_EINVAL);
  assert_int_equal(mvfit_model_landmark_vertex(m, -1, &vid), MVFIT_EINVAL);
  mvfit_model_free(m);
  m = load_ok("valid_landmarks_bytes.npz"); /* '|S' names, uint16 ids */
  assert_int_equal(mvfit_model_landmark_find(m, "chin", &idx), MVFIT_OK);
  assert_int_equal(mvfit_model_landmark_vertex(m, idx, &vid), MVFIT_OK);
  assert_int_equal(idx * 10 + vid, 12);
  mvfit_model_free(m);
}

static double *read_doubles(const char *file, size_t n) {
  double *d = malloc(n * sizeof *d);
  FILE *fp = fopen(path_in(g_dir, file), "rb");
  assert_non_null(fp);
  assert_int_equal(fread(d, sizeof *d, n, fp), n);
  fclose(fp);
  return d;
}

static double max_diff(const double *a, const double *b, size_t n) {
  double m = 0;
  for (size_t k = 0; k < n; ++k) m = fmax(m, fabs(a[k] - b[k]));
  return m;
}

/* forward_in.bin: betas(3) pose(72) trans(3); forward_out.bin: rest vertices,
 * rest joints (zero pose, no trans: v_template + shapedirs * betas), then the
 * posed vertices and joints of numpy's smplx-style LBS. */
static void test_forward_vs_numpy(void **s) {
  (void)s;
  mvfit_model *m = load_ok("valid.npz");
  double *in = read_doubles("forward_in.bin", 78);
  double *ref = read_doubles("forward_out.bin", 2 * (3 * N + 72));
  double v[3 * N], j[72];
  assert_int_equal(mvfit_model_forward(m, in, 3, NULL, NULL, v, 3 * N, j, 72), MVFIT_OK);
  assert_true(max_diff(v, ref, 3 * N) < 1e-12);
  assert_true(max_diff(j, ref + 3 * N, 72) < 1e-12);
  assert_int_equal(mvfit_model_forward(m, in, 3, in + 3, in + 75, v, 3 * N, j, 72), MVFIT_OK);
  printf("forward vs numpy LBS: vertices %.3g, joints %.3g\n",
         max_diff(v, ref + 3 * N + 72, 3 * N), max_diff(j, ref + 6 * N + 72, 72));
  assert_true(max_diff(v, ref + 3 * N + 72, 3 * N) < 1e-10);
  assert_true(max_diff(j, ref + 6 * N + 72, 72) < 1e-10);
  /* Joints only gives the same joints (to rounding: another code path). */
  double j2[72];
  assert_int_equal(mvfit_model_forward(m, in, 3, in + 3, in + 75, NULL, 0, j2, 72), MVFIT_OK);
  assert_true(max_diff(j, j2, 72) < 1e-12);
  free(in);
  free(ref);
  mvfit_model_free(m);
}

static void test_forward_errors(void **s) {
  (void)s;
  mvfit_model *m = load_ok("valid.npz");
  double betas[5] = {0}, pose[72] = {0}, v[3 * N], j[72];
  assert_int_equal(mvfit_model_forward(m, betas, 5, pose, NULL, v, 3 * N, j, 72), MVFIT_EINVAL);
  assert_non_null(strstr(mvfit_error_last()->message, "num_betas 5"));
  pose[17] = NAN;
  assert_int_equal(mvfit_model_forward(m, betas, 4, pose, NULL, v, 3 * N, j, 72), MVFIT_ENONFINITE);
  assert_non_null(strstr(mvfit_error_last()->message, "pose[17]"));
  pose[17] = 0;
  betas[2] = INFINITY;
  assert_int_equal(mvfit_model_forward(m, betas, 4, pose, NULL, v, 3 * N, j, 72), MVFIT_ENONFINITE);
  betas[2] = 0;
  double trans[3] = {0, NAN, 0};
  assert_int_equal(mvfit_model_forward(m, betas, 4, pose, trans, v, 3 * N, j, 72), MVFIT_ENONFINITE);
  v[3 * N - 2] = 123.0;
  assert_int_equal(mvfit_model_forward(m, betas, 4, pose, NULL, v, 3 * N - 1, j, 72), MVFIT_EBUFSIZE);
  assert_true(v[3 * N - 2] == 123.0);
  assert_int_equal(mvfit_model_forward(m, betas, 4, pose, NULL, v, 3 * N, j, 71), MVFIT_EBUFSIZE);
  assert_int_equal(mvfit_model_forward(m, betas, 4, pose, NULL, NULL, 0, NULL, 0), MVFIT_OK);
  mvfit_model_free(m);
}

/* Two loads of the same content must give identical forward results. */
static void expect_same_model(mvfit_model *a, mvfit_model *b, double tol) {
  assert_int_equal(mvfit_model_num_vertices(a), mvfit_model_num_vertices(b));
  assert_int_equal(mvfit_model_num_faces(a), mvfit_model_num_faces(b));
  assert_int_equal(mvfit_model_num_betas(a), mvfit_model_num_betas(b));
  assert_int_equal(mvfit_model_num_landmarks(a), mvfit_model_num_landmarks(b));
  const int nv = mvfit_model_num_vertices(a), nf = mvfit_model_num_faces(a);
  double betas[16], pose[72], *va = malloc(24 * (size_t)nv), *vb = malloc(24 * (size_t)nv);
  for (int k = 0; k < 16; ++k) betas[k] = 0.3 * sin(k + 1.0);
  for (int k = 0; k < 72; ++k) pose[k] = 0.4 * cos(3.0 * k);
  const size_t nb = (size_t)mvfit_model_num_betas(a) < 16 ? (size_t)mvfit_model_num_betas(a) : 16;
  assert_int_equal(mvfit_model_forward(a, betas, nb, pose, NULL, va, 3 * (size_t)nv, NULL, 0), 0);
  assert_int_equal(mvfit_model_forward(b, betas, nb, pose, NULL, vb, 3 * (size_t)nv, NULL, 0), 0);
  assert_true(max_diff(va, vb, 3 * (size_t)nv) <= tol);
  int32_t *fa = malloc(12 * (size_t)nf + 4), *fb = malloc(12 * (size_t)nf + 4);
  assert_int_equal(mvfit_model_faces(a, fa, 3 * (size_t)nf, NULL), 0);
  assert_int_equal(mvfit_model_faces(b, fb, 3 * (size_t)nf, NULL), 0);
  assert_memory_equal(fa, fb, 12 * (size_t)nf);
  for (int k = 0; k < mvfit_model_num_landmarks(a); ++k) {
    const char *na, *nb2;
    int32_t ia, ib;
    assert_int_equal(mvfit_model_landmark_name(a, k, &na), 0);
    assert_int_equal(mvfit_model_landmark_name(b, k, &nb2), 0);
    assert_string_equal(na, nb2);
    mvfit_model_landmark_vertex(a, k, &ia);
    mvfit_model_landmark_vertex(b, k, &ib);
    assert_int_equal(ia, ib);
  }
  free(va);
  free(vb);
  free(fa);
  free(fb);
}

static void test_variants_load_identically(void **s) {
  (void)s;
  mvfit_model *ref = load_ok("valid.npz");
  mvfit_model *c = load_ok("valid_compressed.npz");
  mvfit_model *fo = load_ok("valid_fortran_be.npz");
  mvfit_model *f32 = load_ok("valid_f32.npz");
  mvfit_model *tol = load_ok("weights_tolerance.npz");
  expect_same_model(ref, c, 0.0);
  expect_same_model(ref, fo, 0.0);
  expect_same_model(ref, f32, 1e-6);
  mvfit_model_free(ref);
  mvfit_model_free(c);
  mvfit_model_free(fo);
  mvfit_model_free(f32);
  mvfit_model_free(tol);
}

/* posedirs is optional: absent or all zero, the model has no pose correctives, and
 * both give the same bodies; a model with them poses differently. Saved, a model
 * without them gets a zero posedirs (SMPL tools need the key) and loads the same. */
static void test_posedirs_optional(void **s) {
  (void)s;
  mvfit_model *none = load_ok("missing_posedirs.npz"), *zero = load_ok("zero_posedirs.npz");
  mvfit_model *with = load_ok("valid.npz"), *back = NULL;
  mvfit_model_info info = MVFIT_MODEL_INFO_INIT;
  assert_int_equal(mvfit_model_get_info(none, &info), MVFIT_OK);
  assert_int_equal(info.has_pose_correctives, 0);
  assert_int_equal(mvfit_model_get_info(zero, &info), MVFIT_OK);
  assert_int_equal(info.has_pose_correctives, 0);
  double pose[72], a[3 * N], b[3 * N], c[3 * N];
  for (int k = 0; k < 72; ++k) pose[k] = 0.3 * sin(1.7 * k);
  assert_int_equal(mvfit_model_forward(none, NULL, 0, pose, NULL, a, 3 * N, NULL, 0), MVFIT_OK);
  assert_int_equal(mvfit_model_forward(zero, NULL, 0, pose, NULL, b, 3 * N, NULL, 0), MVFIT_OK);
  assert_int_equal(mvfit_model_forward(with, NULL, 0, pose, NULL, c, 3 * N, NULL, 0), MVFIT_OK);
  double same = 0, differ = 0;
  for (int k = 0; k < 3 * N; ++k) {
    same = fmax(same, fabs(a[k] - b[k]));
    differ = fmax(differ, fabs(a[k] - c[k]));
  }
  assert_true(same == 0.0);
  assert_true(differ > 1e-3); /* the valid model's correctives (0.01 x a pose feature) */
  const char *p = path_in(g_tmp, "no_posedirs.npz");
  assert_int_equal(mvfit_model_save_npz(none, p), MVFIT_OK);
  assert_int_equal(mvfit_model_load(&back, p), MVFIT_OK);
  expect_same_model(none, back, 0.0);
  assert_int_equal(mvfit_model_get_info(back, &info), MVFIT_OK);
  assert_int_equal(info.has_pose_correctives, 0);
  mvfit_model_free(back);
  mvfit_model_free(none);
  mvfit_model_free(zero);
  mvfit_model_free(with);
}

static void test_save_roundtrip(void **s) {
  (void)s;
  mvfit_model *a = load_ok("valid_landmarks.npz"), *b = NULL;
  const char *p = path_in(g_tmp, "saved.npz");
  assert_int_equal(mvfit_model_save_npz(a, p), MVFIT_OK);
  assert_int_equal(mvfit_model_load(&b, p), MVFIT_OK);
  expect_same_model(a, b, 0.0);
  mvfit_model_free(b);
  assert_int_equal(mvfit_model_save_npz(a, path_in(g_tmp, "no/such/dir/x.npz")), MVFIT_EIO);
  mvfit_model_free(a);
}

static void test_default_model(void **s) {
  (void)s;
  mvfit_model *m = NULL, *r = NULL;
  int rc = mvfit_model_new_default(&m);
  if (rc != MVFIT_OK) fail_msg("mvfit_model_new_default: %s", mvfit_error_last()->message);
  mvfit_model_info info = MVFIT_MODEL_INFO_INIT;
  assert_int_equal(mvfit_model_get_info(m, &info), MVFIT_OK);
  printf("default model: %d vertices, %d faces, %d betas, %d landmarks, height %.3f m\n",
         info.num_vertices, info.num_faces, info.num_betas, info.num_landmarks, info.rest_height);
  assert_true(info.num_vertices > 1000);
  assert_true(info.num_faces > 1000);
  assert_int_equal(info.num_joints, 24);
  assert_int_equal(info.num_betas, 10);
  assert_int_equal(info.has_pose_correctives, 0);
  assert_true(info.rest_height > 1.6 && info.rest_height < 1.8);
  int32_t idx;
  for (const char *const *n = (const char *const[]){"nose", "left_heel", "right_big_toe", NULL}; *n; ++n)
    if (mvfit_model_landmark_find(m, *n, &idx) != MVFIT_OK) fail_msg("no landmark %s", *n);
  /* A golden record of the embedded body (it must not drift unnoticed: the
   * accuracy bounds of every suite rest on it): its sizes, and the joints and
   * three vertices of a fixed shape and pose, as written, to 1e-9 m (the data
   * are float64; any change of the data, the joint regressor or the skinning
   * moves them by far more). */
  {
    double betas[10], pose[72], trans[3] = {0.1, -0.2, 0.3}, j[72];
    static double v[3 * 20000];
    for (int i = 0; i < 10; ++i) betas[i] = 0.3 * sin(1.0 + i);
    for (int i = 0; i < 72; ++i) pose[i] = 0.4 * sin(0.7 * i);
    assert_true(info.num_vertices * 3 <= (int)(sizeof v / sizeof v[0]));
    assert_int_equal(mvfit_model_forward(m, betas, 10, pose, trans, v, sizeof v / sizeof v[0], j, 72), MVFIT_OK);
    static const double kJoints[3][3] = {{0.100000000, -0.426410943, 0.300209354},    /* pelvis */
                                         {-0.288008564, -0.281180861, 0.678533163},  /* head */
                                         {-0.342380743, -1.009308737, 0.606932409}}; /* right hand */
    static const double kVerts[3][3] = {{-0.245778893, -0.214162416, 0.754258631},
                                        {-0.116812734, -1.270129912, 0.662408825},
                                        {-0.318321536, -0.201457553, 0.739166047}};
    const int ji[3] = {0, 15, 23}, vi[3] = {0, 6690, 13379};
    double worst = 0;
    for (int k = 0; k < 3; ++k)
      for (int c = 0; c < 3; ++c) {
        worst = fmax(worst, fabs(j[3 * ji[k] + c] - kJoints[k][c]));
        worst = fmax(worst, fabs(v[3 * vi[k] + c] - kVerts[k][c]));
      }
    printf("default model vs its golden record: largest difference %.2g m; now: %d %d %.9f\n", worst,
           info.num_vertices, info.num_faces, info.rest_height);
    for (int k = 0; k < 3; ++k)  /* what to record if the body changes on purpose */
      printf("  joint %d %.9f %.9f %.9f, vertex %d %.9f %.9f %.9f\n", ji[k], j[3 * ji[k]], j[3 * ji[k] + 1],
             j[3 * ji[k] + 2], vi[k], v[3 * vi[k]], v[3 * vi[k] + 1], v[3 * vi[k] + 2]);
    assert_int_equal(info.num_vertices, 13380);
    assert_int_equal(info.num_faces, 26756);
    assert_true(fabs(info.rest_height - 1.694716424) < 1e-9);
    assert_true(worst < 1e-9);
  }
  const char *p = path_in(g_tmp, "makehuman.npz");
  assert_int_equal(mvfit_model_save_npz(m, p), MVFIT_OK);
  assert_int_equal(mvfit_model_load(&r, p), MVFIT_OK);
  expect_same_model(m, r, 0.0);
  mvfit_model_free(r);
  mvfit_model_free(m);
}

/* One model, used from several threads at once, gives the same answers. */
static mvfit_model *g_shared;
static void *thread_forward(void *arg) {
  double *out = arg, pose[72];
  for (int k = 0; k < 72; ++k) pose[k] = 0.2 * sin(k);
  for (int it = 0; it < 50; ++it)
    if (mvfit_model_forward(g_shared, NULL, 0, pose, NULL, out, 3 * N, NULL, 0) != 0) out[0] = NAN;
  return NULL;
}
static void test_shared_across_threads(void **s) {
  (void)s;
  g_shared = load_ok("valid.npz");
  double res[4][3 * N];
  pthread_t t[4];
  for (int k = 0; k < 4; ++k) assert_int_equal(pthread_create(&t[k], NULL, thread_forward, res[k]), 0);
  for (int k = 0; k < 4; ++k) pthread_join(t[k], NULL);
  for (int k = 1; k < 4; ++k) assert_memory_equal(res[0], res[k], sizeof res[0]);
  assert_false(isnan(res[0][0]));
  mvfit_model_free(g_shared);
}

int main(int argc, char **argv) {
  if (argc < 3) {
    fprintf(stderr, "usage: %s MODEL_DIR TMP_DIR\n", argv[0]);
    return 2;
  }
  g_dir = argv[1];
  g_tmp = argv[2];
  mkdir(g_tmp, 0755);
#define T(name) cmocka_unit_test(test_##name)
  const struct CMUnitTest tests[] = {
      T(missing_v_template), T(missing_shapedirs), T(missing_J_regressor),
      T(missing_weights), T(missing_kintree_table), T(missing_f), T(missing_landmark_vertices),
      T(missing_landmark_names), T(shape_v_template), T(shape_shapedirs), T(shape_shapedirs_n),
      T(shape_posedirs), T(shape_J_regressor), T(shape_J_regressor_n), T(shape_weights),
      T(shape_kintree_table), T(shape_f), T(shape_landmarks), T(dtype_v_template),
      T(dtype_weights_complex), T(dtype_landmark_names), T(nan_v_template), T(inf_v_template),
      T(nan_shapedirs), T(inf_posedirs), T(nan_J_regressor), T(inf_weights), T(nan_f32),
      T(tree_cycle), T(tree_self), T(tree_two_roots), T(tree_out_of_range), T(tree_negative),
      T(tree_uint32_max), T(weights_row), T(faces_range), T(landmark_range), T(text),
      T(zip_without_npy), T(zip_bad_npy), T(nonexistent_and_directory), T(truncated),
      T(truncated_compressed), T(null_arguments), T(queries), T(landmarks),
      T(forward_vs_numpy), T(forward_errors), T(variants_load_identically), T(posedirs_optional), T(save_roundtrip),
      T(default_model), T(shared_across_threads),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
