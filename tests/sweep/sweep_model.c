/* Sweep entries of mvfit/model.h. */
#include <stdint.h>
#include "sweep/sweep.h"

static void model_load(const sweep_fixture *fx) {
  mvfit_model *m = (mvfit_model *)fx; /* any non-NULL value: must come back NULL */
  EXPECT(mvfit_model_load(NULL, "x.npz"), MVFIT_EINVAL);
  EXPECT(mvfit_model_load(&m, NULL), MVFIT_EINVAL);
  assert_null(m);
  m = (mvfit_model *)fx;
  EXPECT(mvfit_model_load(&m, sweep_path(fx, "none.npz")), MVFIT_EIO);
  assert_null(m);
  EXPECT(mvfit_model_load(&m, fx->dir), MVFIT_EIO); /* a folder */
  EXPECT(mvfit_model_load(&m, sweep_path(fx, "truth.json")), MVFIT_EFORMAT);
  assert_null(m);
}

static void model_new_default(const sweep_fixture *fx) {
  (void)fx;
  EXPECT(mvfit_model_new_default(NULL), MVFIT_EINVAL);
}

static void model_free(const sweep_fixture *fx) {
  (void)fx;
  mvfit_model_free(NULL);
}

#define COUNT_ENTRY(fn)                                          \
  static void fn(const sweep_fixture *fx) {                      \
    EXPECT(mvfit_##fn(NULL), MVFIT_EINVAL);                      \
    assert_true(mvfit_##fn(fx->model) >= 0);                     \
  }
COUNT_ENTRY(model_num_vertices)
COUNT_ENTRY(model_num_faces)
COUNT_ENTRY(model_num_joints)
COUNT_ENTRY(model_num_betas)
COUNT_ENTRY(model_num_landmarks)

static void model_num_expression(const sweep_fixture *fx) {
  size_t n = 99;
  EXPECT(mvfit_model_num_expression(&n, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_model_num_expression(NULL, fx->model), MVFIT_EINVAL);
  EXPECT_OK(mvfit_model_num_expression(&n, fx->model));
  assert_int_equal(n, 0); /* the default body */
}

static void model_forward_expression(const sweep_fixture *fx) {
  const mvfit_model *m = fx->model;
  const size_t nv = (size_t)mvfit_model_num_vertices(m);
  double betas[10] = {0}, e[1] = {0}, pose[72] = {0}, trans[3] = {0}, j[72], *v = malloc(3 * nv * sizeof *v);
  EXPECT(mvfit_model_forward_expression(NULL, 0, j, 24, NULL, NULL, 0, NULL, 0, NULL, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_model_forward_expression(NULL, 0, j, 24, m, NULL, 2, NULL, 0, NULL, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_model_forward_expression(NULL, 0, j, 24, m, NULL, 0, e, 1, NULL, NULL), MVFIT_EINVAL); /* none */
  EXPECT(mvfit_model_forward_expression(NULL, 0, j, 24, m, betas, 11, NULL, 0, NULL, NULL), MVFIT_EINVAL);
  pose[7] = NAN;
  EXPECT(mvfit_model_forward_expression(NULL, 0, j, 24, m, betas, 10, NULL, 0, pose, trans), MVFIT_ENONFINITE);
  pose[7] = 0;
  trans[1] = INFINITY;
  EXPECT(mvfit_model_forward_expression(NULL, 0, j, 24, m, betas, 10, NULL, 0, pose, trans), MVFIT_ENONFINITE);
  trans[1] = 0;
  sweep_fill(j, 72);
  sweep_fill(v, 3 * nv);
  EXPECT(mvfit_model_forward_expression(NULL, 0, j, 23, m, NULL, 0, NULL, 0, NULL, NULL), MVFIT_EBUFSIZE);
  EXPECT(mvfit_model_forward_expression(v, nv - 1, j, 24, m, NULL, 0, NULL, 0, NULL, NULL), MVFIT_EBUFSIZE);
  UNTOUCHED(j, 72);
  UNTOUCHED(v, 3 * nv);
  free(v);
}

static void model_get_info(const sweep_fixture *fx) {
  mvfit_model_info info = MVFIT_MODEL_INFO_INIT;
  EXPECT(mvfit_model_get_info(NULL, &info), MVFIT_EINVAL);
  EXPECT(mvfit_model_get_info(fx->model, NULL), MVFIT_EINVAL);
  info.version = 0;
  EXPECT(mvfit_model_get_info(fx->model, &info), MVFIT_EVERSION);
  info.version = MVFIT_MODEL_INFO_VERSION + 1;
  EXPECT(mvfit_model_get_info(fx->model, &info), MVFIT_EVERSION);
}

static void model_name(const sweep_fixture *fx) {
  const char *s = NULL;
  EXPECT(mvfit_model_name(NULL, &s), MVFIT_EINVAL);
  EXPECT(mvfit_model_name(fx->model, NULL), MVFIT_EINVAL);
}

static void model_faces(const sweep_fixture *fx) {
  int32_t buf[8] = {-7, -7, -7, -7, -7, -7, -7, -7};
  size_t count = 0;
  EXPECT(mvfit_model_faces(NULL, buf, 8, &count), MVFIT_EINVAL);
  EXPECT(mvfit_model_faces(fx->model, NULL, 8, &count), MVFIT_EINVAL);
  EXPECT(mvfit_model_faces(fx->model, buf, 8, &count), MVFIT_EBUFSIZE);
  assert_int_equal(count, (size_t)mvfit_model_num_faces(fx->model)); /* set even then */
  for (int i = 0; i < 8; ++i) assert_int_equal(buf[i], -7);         /* nothing written */
  EXPECT(mvfit_model_faces(fx->model, buf, 8, NULL), MVFIT_EBUFSIZE);
}

static void model_parents(const sweep_fixture *fx) {
  int32_t buf[24];
  for (int i = 0; i < 24; ++i) buf[i] = 99;
  EXPECT(mvfit_model_parents(NULL, buf, 24), MVFIT_EINVAL);
  EXPECT(mvfit_model_parents(fx->model, NULL, 24), MVFIT_EINVAL);
  EXPECT(mvfit_model_parents(fx->model, buf, 23), MVFIT_EBUFSIZE);
  EXPECT(mvfit_model_parents(fx->model, buf, 0), MVFIT_EBUFSIZE);
  for (int i = 0; i < 24; ++i) assert_int_equal(buf[i], 99);
}

static void model_joint_parents(const sweep_fixture *fx) {
  int32_t buf[24];
  size_t n = 0;
  for (int i = 0; i < 24; ++i) buf[i] = 99;
  EXPECT(mvfit_model_joint_parents(buf, 24, &n, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_model_joint_parents(NULL, 24, &n, fx->model), MVFIT_EINVAL);
  EXPECT(mvfit_model_joint_parents(buf, 23, &n, fx->model), MVFIT_EBUFSIZE);
  assert_int_equal(n, 24);
  for (int i = 0; i < 24; ++i) assert_int_equal(buf[i], 99);
  n = 0;
  EXPECT_OK(mvfit_model_joint_parents(NULL, 0, &n, fx->model)); /* the count */
  assert_int_equal(n, 24);
}

static void model_joint_name(const sweep_fixture *fx) {
  const char *s = NULL;
  EXPECT(mvfit_model_joint_name(NULL, 0, &s), MVFIT_EINVAL);
  EXPECT(mvfit_model_joint_name(fx->model, 0, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_model_joint_name(fx->model, -1, &s), MVFIT_EINVAL);
  EXPECT(mvfit_model_joint_name(fx->model, 24, &s), MVFIT_EINVAL);
  EXPECT(mvfit_model_joint_name(fx->model, INT32_MAX, &s), MVFIT_EINVAL);
}

static void model_joint_find(const sweep_fixture *fx) {
  int32_t i = 7;
  EXPECT(mvfit_model_joint_find(NULL, "pelvis", &i), MVFIT_EINVAL);
  EXPECT(mvfit_model_joint_find(fx->model, NULL, &i), MVFIT_EINVAL);
  EXPECT(mvfit_model_joint_find(fx->model, "pelvis", NULL), MVFIT_EINVAL);
  EXPECT(mvfit_model_joint_find(fx->model, "Pelvis", &i), MVFIT_ENOTFOUND); /* case-sensitive */
  EXPECT(mvfit_model_joint_find(fx->model, "", &i), MVFIT_ENOTFOUND);
  assert_int_equal(i, 7);
}

static void model_landmark_find(const sweep_fixture *fx) {
  int32_t i = 7;
  EXPECT(mvfit_model_landmark_find(NULL, "nose", &i), MVFIT_EINVAL);
  EXPECT(mvfit_model_landmark_find(fx->model, NULL, &i), MVFIT_EINVAL);
  EXPECT(mvfit_model_landmark_find(fx->model, "nose", NULL), MVFIT_EINVAL);
  EXPECT(mvfit_model_landmark_find(fx->model, "tail", &i), MVFIT_ENOTFOUND);
  assert_int_equal(i, 7);
}

static void model_landmark_name(const sweep_fixture *fx) {
  const char *s = NULL;
  const int32_t n = mvfit_model_num_landmarks(fx->model);
  EXPECT(mvfit_model_landmark_name(NULL, 0, &s), MVFIT_EINVAL);
  EXPECT(mvfit_model_landmark_name(fx->model, 0, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_model_landmark_name(fx->model, -1, &s), MVFIT_EINVAL);
  EXPECT(mvfit_model_landmark_name(fx->model, n, &s), MVFIT_EINVAL);
}

static void model_landmark_vertex(const sweep_fixture *fx) {
  int32_t v = 7;
  const int32_t n = mvfit_model_num_landmarks(fx->model);
  EXPECT(mvfit_model_landmark_vertex(NULL, 0, &v), MVFIT_EINVAL);
  EXPECT(mvfit_model_landmark_vertex(fx->model, 0, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_model_landmark_vertex(fx->model, -1, &v), MVFIT_EINVAL);
  EXPECT(mvfit_model_landmark_vertex(fx->model, n, &v), MVFIT_EINVAL);
  assert_int_equal(v, 7);
}

static void model_landmark_triangle(const sweep_fixture *fx) {
  int32_t t[3] = {7, 7, 7};
  double w[3] = {0.5, 0.5, 0.5};
  const size_t n = (size_t)mvfit_model_num_landmarks(fx->model);
  EXPECT(mvfit_model_landmark_triangle(t, w, NULL, 0), MVFIT_EINVAL);
  EXPECT(mvfit_model_landmark_triangle(NULL, w, fx->model, 0), MVFIT_EINVAL);
  EXPECT(mvfit_model_landmark_triangle(t, NULL, fx->model, 0), MVFIT_EINVAL);
  EXPECT(mvfit_model_landmark_triangle(t, w, fx->model, n), MVFIT_EINVAL);
  EXPECT(mvfit_model_landmark_triangle(t, w, fx->model, SIZE_MAX), MVFIT_EINVAL);
  assert_true(t[0] == 7 && w[0] == 0.5); /* nothing written */
  EXPECT_OK(mvfit_model_landmark_triangle(t, w, fx->model, 0)); /* the default body: vertex landmarks */
  int32_t v = -1;
  EXPECT_OK(mvfit_model_landmark_vertex(fx->model, 0, &v));
  assert_true(t[0] == v && t[1] == v && t[2] == v && w[0] == 1.0 && w[1] == 0.0 && w[2] == 0.0);
}

static void model_forward(const sweep_fixture *fx) {
  const mvfit_model *m = fx->model;
  const size_t nv = 3 * (size_t)mvfit_model_num_vertices(m);
  double betas[11] = {0}, pose[72] = {0}, trans[3] = {0}, j[72], *v = malloc(nv * sizeof *v);
  EXPECT(mvfit_model_forward(NULL, NULL, 0, NULL, NULL, NULL, 0, j, 72), MVFIT_EINVAL);
  EXPECT(mvfit_model_forward(m, NULL, 2, NULL, NULL, NULL, 0, j, 72), MVFIT_EINVAL);  /* betas NULL */
  EXPECT(mvfit_model_forward(m, betas, 11, NULL, NULL, NULL, 0, j, 72), MVFIT_EINVAL); /* > 10 betas */
  betas[3] = NAN;
  EXPECT(mvfit_model_forward(m, betas, 10, pose, trans, NULL, 0, j, 72), MVFIT_ENONFINITE);
  betas[3] = 0;
  pose[40] = INFINITY;
  EXPECT(mvfit_model_forward(m, betas, 10, pose, trans, NULL, 0, j, 72), MVFIT_ENONFINITE);
  pose[40] = 0;
  trans[2] = -NAN;
  EXPECT(mvfit_model_forward(m, betas, 10, pose, trans, NULL, 0, j, 72), MVFIT_ENONFINITE);
  trans[2] = 0;
  sweep_fill(j, 72);
  sweep_fill(v, nv);
  EXPECT(mvfit_model_forward(m, NULL, 0, NULL, NULL, NULL, 0, j, 71), MVFIT_EBUFSIZE);
  EXPECT(mvfit_model_forward(m, NULL, 0, NULL, NULL, v, nv - 1, NULL, 0), MVFIT_EBUFSIZE);
  EXPECT(mvfit_model_forward(m, NULL, 0, NULL, NULL, v, nv, j, 71), MVFIT_EBUFSIZE);
  UNTOUCHED(j, 72);
  UNTOUCHED(v, nv);
  free(v);
}

static void model_save_npz(const sweep_fixture *fx) {
  EXPECT(mvfit_model_save_npz(NULL, sweep_path(fx, "m.npz")), MVFIT_EINVAL);
  EXPECT(mvfit_model_save_npz(fx->model, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_model_save_npz(fx->model, sweep_path(fx, "no/such/dir/m.npz")), MVFIT_EIO);
  EXPECT(mvfit_model_save_npz(fx->model, fx->dir), MVFIT_EIO); /* a folder */
}

const sweep_entry sweep_model[] = {
    {"mvfit_model_load", model_load},
    {"mvfit_model_new_default", model_new_default},
    {"mvfit_model_free", model_free},
    {"mvfit_model_num_vertices", model_num_vertices},
    {"mvfit_model_num_faces", model_num_faces},
    {"mvfit_model_num_joints", model_num_joints},
    {"mvfit_model_num_betas", model_num_betas},
    {"mvfit_model_num_landmarks", model_num_landmarks},
    {"mvfit_model_get_info", model_get_info},
    {"mvfit_model_name", model_name},
    {"mvfit_model_faces", model_faces},
    {"mvfit_model_parents", model_parents},
    {"mvfit_model_joint_parents", model_joint_parents},
    {"mvfit_model_joint_name", model_joint_name},
    {"mvfit_model_joint_find", model_joint_find},
    {"mvfit_model_landmark_find", model_landmark_find},
    {"mvfit_model_landmark_name", model_landmark_name},
    {"mvfit_model_landmark_vertex", model_landmark_vertex},
    {"mvfit_model_landmark_triangle", model_landmark_triangle},
    {"mvfit_model_forward", model_forward},
    {"mvfit_model_forward_expression", model_forward_expression},
    {"mvfit_model_num_expression", model_num_expression},
    {"mvfit_model_save_npz", model_save_npz},
    {NULL, NULL},
};
