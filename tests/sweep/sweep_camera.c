/* Sweep entries of mvfit/camera.h and mvfit/triangulate.h. */
#include "sweep/sweep.h"

static void camera_desc_init(const sweep_fixture *fx) {
  (void)fx;
  EXPECT(mvfit_camera_desc_init(NULL), MVFIT_EINVAL);
}

static void rotation_to_matrix(const sweep_fixture *fx) {
  (void)fx;
  double r[3] = {0.1, 0.2, 0.3}, m[9];
  EXPECT(mvfit_rotation_to_matrix(NULL, r), MVFIT_EINVAL);
  EXPECT(mvfit_rotation_to_matrix(m, NULL), MVFIT_EINVAL);
  sweep_fill(m, 9);
  r[1] = NAN;
  EXPECT(mvfit_rotation_to_matrix(m, r), MVFIT_ENONFINITE);
  r[1] = INFINITY;
  EXPECT(mvfit_rotation_to_matrix(m, r), MVFIT_ENONFINITE);
  UNTOUCHED(m, 9);
}

static void rotation_from_matrix(const sweep_fixture *fx) {
  (void)fx;
  double m[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, r[3];
  EXPECT(mvfit_rotation_from_matrix(NULL, m), MVFIT_EINVAL);
  EXPECT(mvfit_rotation_from_matrix(r, NULL), MVFIT_EINVAL);
  sweep_fill(r, 3);
  m[4] = NAN;
  EXPECT(mvfit_rotation_from_matrix(r, m), MVFIT_ENONFINITE);
  m[4] = -1; /* det -1: a reflection */
  EXPECT(mvfit_rotation_from_matrix(r, m), MVFIT_EINVAL);
  m[4] = 1.01; /* not orthonormal */
  EXPECT(mvfit_rotation_from_matrix(r, m), MVFIT_EINVAL);
  UNTOUCHED(r, 3);
}

static void rig_load_options_init(const sweep_fixture *fx) {
  (void)fx;
  mvfit_rig_load_options o;
  EXPECT(mvfit_rig_load_options_init(NULL, MVFIT_RIG_LOAD_OPTIONS_VERSION), MVFIT_EINVAL);
  EXPECT(mvfit_rig_load_options_init(&o, 0), MVFIT_EVERSION);
  EXPECT(mvfit_rig_load_options_init(&o, MVFIT_RIG_LOAD_OPTIONS_VERSION + 1), MVFIT_EVERSION);
}

static void rig_new(const sweep_fixture *fx) {
  mvfit_camera_desc c[2];
  assert_int_equal(mvfit_rig_camera(&c[0], fx->rig, 0), MVFIT_OK);
  assert_int_equal(mvfit_rig_camera(&c[1], fx->rig, 1), MVFIT_OK);
  mvfit_rig *r = NULL;
  EXPECT(mvfit_rig_new(NULL, c, 2), MVFIT_EINVAL);
  EXPECT(mvfit_rig_new(&r, NULL, 2), MVFIT_EINVAL);
  EXPECT(mvfit_rig_new(&r, c, 0), MVFIT_EINVAL);
  c[1].fx = NAN;
  EXPECT(mvfit_rig_new(&r, c, 2), MVFIT_ENONFINITE);
  c[1].fx = -5;
  EXPECT(mvfit_rig_new(&r, c, 2), MVFIT_EINVAL);
  c[1].fx = 1400;
  c[1].translation[2] = INFINITY;
  EXPECT(mvfit_rig_new(&r, c, 2), MVFIT_ENONFINITE);
  c[1].translation[2] = 0;
  c[1].distortion[0] = NAN;
  EXPECT(mvfit_rig_new(&r, c, 2), MVFIT_ENONFINITE);
  c[1].distortion[0] = 0;
  c[1].rotation[8] = NAN;
  EXPECT(mvfit_rig_new(&r, c, 2), MVFIT_ENONFINITE);
  assert_int_equal(mvfit_rig_camera(&c[1], fx->rig, 1), MVFIT_OK);
  c[1].name[0] = '\0';
  EXPECT(mvfit_rig_new(&r, c, 2), MVFIT_EINVAL);
  assert_null(r);
}

static void rig_load(const sweep_fixture *fx) {
  mvfit_rig *r = NULL;
  EXPECT(mvfit_rig_load(NULL, sweep_path(fx, "c.toml")), MVFIT_EINVAL);
  EXPECT(mvfit_rig_load(&r, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_rig_load(&r, sweep_path(fx, "none.toml")), MVFIT_EIO);
  EXPECT(mvfit_rig_load(&r, sweep_path(fx, "truth.json")), MVFIT_EMISSING); /* JSON without "cameras" */
  assert_null(r);
}

static void rig_load_opts(const sweep_fixture *fx) {
  mvfit_rig *r = NULL;
  mvfit_rig_load_options o = MVFIT_RIG_LOAD_OPTIONS_INIT;
  assert_int_equal(mvfit_rig_save(fx->rig, sweep_path(fx, "rig.toml"), MVFIT_CALIB_AUTO), MVFIT_OK);
  EXPECT(mvfit_rig_load_opts(NULL, sweep_path(fx, "rig.toml"), &o), MVFIT_EINVAL);
  EXPECT(mvfit_rig_load_opts(&r, NULL, &o), MVFIT_EINVAL);
  o.version = 0;
  EXPECT(mvfit_rig_load_opts(&r, sweep_path(fx, "rig.toml"), &o), MVFIT_EVERSION);
  o = (mvfit_rig_load_options)MVFIT_RIG_LOAD_OPTIONS_INIT;
  o.format = 99;
  EXPECT(mvfit_rig_load_opts(&r, sweep_path(fx, "rig.toml"), &o), MVFIT_EINVAL);
  o.format = MVFIT_CALIB_AUTO;
  o.units_to_metres = NAN;
  EXPECT(mvfit_rig_load_opts(&r, sweep_path(fx, "rig.toml"), &o), MVFIT_EINVAL);
  o.units_to_metres = -0.001;
  EXPECT(mvfit_rig_load_opts(&r, sweep_path(fx, "rig.toml"), &o), MVFIT_EINVAL);
  o.units_to_metres = INFINITY;
  EXPECT(mvfit_rig_load_opts(&r, sweep_path(fx, "rig.toml"), &o), MVFIT_EINVAL);
  assert_null(r);
}

static void rig_load_pair(const sweep_fixture *fx) {
  mvfit_rig *r = NULL;
  const char *in = sweep_path(fx, "p_intri.yml"), *ex = sweep_path(fx, "p_extri.yml");
  assert_int_equal(mvfit_rig_save_pair(fx->rig, in, ex), MVFIT_OK);
  EXPECT(mvfit_rig_load_pair(NULL, in, ex, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_rig_load_pair(&r, NULL, ex, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_rig_load_pair(&r, in, NULL, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_rig_load_pair(&r, in, sweep_path(fx, "none.yml"), NULL), MVFIT_EIO);
  mvfit_rig_load_options o = MVFIT_RIG_LOAD_OPTIONS_INIT;
  o.version = 9;
  EXPECT(mvfit_rig_load_pair(&r, in, ex, &o), MVFIT_EVERSION);
  assert_null(r);
}

static void rig_save(const sweep_fixture *fx) {
  EXPECT(mvfit_rig_save(NULL, sweep_path(fx, "s.toml"), MVFIT_CALIB_AUTO), MVFIT_EINVAL);
  EXPECT(mvfit_rig_save(fx->rig, NULL, MVFIT_CALIB_AUTO), MVFIT_EINVAL);
  EXPECT(mvfit_rig_save(fx->rig, sweep_path(fx, "s.toml"), 99), MVFIT_EINVAL);
  EXPECT(mvfit_rig_save(fx->rig, sweep_path(fx, "s.toml"), -1), MVFIT_EINVAL);
  EXPECT(mvfit_rig_save(fx->rig, sweep_path(fx, "s.qca.txt"), MVFIT_CALIB_QUALISYS), MVFIT_EINVAL);
  EXPECT(mvfit_rig_save(fx->rig, sweep_path(fx, "s.txt"), MVFIT_CALIB_AUTO), MVFIT_EINVAL);
  EXPECT(mvfit_rig_save(fx->rig, sweep_path(fx, "no/dir/s.toml"), MVFIT_CALIB_AUTO), MVFIT_EIO);
}

static void rig_save_pair(const sweep_fixture *fx) {
  const char *in = sweep_path(fx, "q_intri.yml"), *ex = sweep_path(fx, "q_extri.yml");
  EXPECT(mvfit_rig_save_pair(NULL, in, ex), MVFIT_EINVAL);
  EXPECT(mvfit_rig_save_pair(fx->rig, NULL, ex), MVFIT_EINVAL);
  EXPECT(mvfit_rig_save_pair(fx->rig, in, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_rig_save_pair(fx->rig, sweep_path(fx, "no/dir/i.yml"), ex), MVFIT_EIO);
}

static void rig_free(const sweep_fixture *fx) {
  (void)fx;
  mvfit_rig_free(NULL);
}

static void rig_camera_count(const sweep_fixture *fx) {
  size_t n = 0;
  EXPECT(mvfit_rig_camera_count(NULL, fx->rig), MVFIT_EINVAL);
  EXPECT(mvfit_rig_camera_count(&n, NULL), MVFIT_EINVAL);
}

static void rig_camera(const sweep_fixture *fx) {
  mvfit_camera_desc d;
  EXPECT(mvfit_rig_camera(NULL, fx->rig, 0), MVFIT_EINVAL);
  EXPECT(mvfit_rig_camera(&d, NULL, 0), MVFIT_EINVAL);
  EXPECT(mvfit_rig_camera(&d, fx->rig, 2), MVFIT_EINVAL);
  EXPECT(mvfit_rig_camera(&d, fx->rig, SIZE_MAX), MVFIT_EINVAL);
}

static void rig_find_camera(const sweep_fixture *fx) {
  size_t i = 5;
  EXPECT(mvfit_rig_find_camera(NULL, fx->rig, "cam0"), MVFIT_EINVAL);
  EXPECT(mvfit_rig_find_camera(&i, NULL, "cam0"), MVFIT_EINVAL);
  EXPECT(mvfit_rig_find_camera(&i, fx->rig, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_rig_find_camera(&i, fx->rig, "cam7"), MVFIT_ENOTFOUND);
  assert_int_equal(i, 5);
}

static void rig_camera_centre(const sweep_fixture *fx) {
  double c[3];
  sweep_fill(c, 3);
  EXPECT(mvfit_rig_camera_centre(NULL, fx->rig, 0), MVFIT_EINVAL);
  EXPECT(mvfit_rig_camera_centre(c, NULL, 0), MVFIT_EINVAL);
  EXPECT(mvfit_rig_camera_centre(c, fx->rig, 2), MVFIT_EINVAL);
  UNTOUCHED(c, 3);
}

static void rig_project(const sweep_fixture *fx) {
  double pts[6] = {0, 1, 0, 0.1, 1.2, -0.1}, px[4], jac[12];
  sweep_fill(px, 4);
  EXPECT(mvfit_rig_project(NULL, jac, fx->rig, 0, pts, 2), MVFIT_EINVAL);
  EXPECT(mvfit_rig_project(px, jac, NULL, 0, pts, 2), MVFIT_EINVAL);
  EXPECT(mvfit_rig_project(px, jac, fx->rig, 0, NULL, 2), MVFIT_EINVAL);
  EXPECT(mvfit_rig_project(px, jac, fx->rig, 2, pts, 2), MVFIT_EINVAL);
  pts[4] = NAN;
  EXPECT(mvfit_rig_project(px, jac, fx->rig, 0, pts, 2), MVFIT_ENONFINITE);
  pts[4] = -INFINITY;
  EXPECT(mvfit_rig_project(px, NULL, fx->rig, 0, pts, 2), MVFIT_ENONFINITE);
  UNTOUCHED(px, 4);
}

static void rig_undistort(const sweep_fixture *fx) {
  double pix[4] = {100, 200, 900, 500}, out[4];
  sweep_fill(out, 4);
  EXPECT(mvfit_rig_undistort(NULL, fx->rig, 0, pix, 2, MVFIT_UNDISTORT_PIXELS), MVFIT_EINVAL);
  EXPECT(mvfit_rig_undistort(out, NULL, 0, pix, 2, MVFIT_UNDISTORT_PIXELS), MVFIT_EINVAL);
  EXPECT(mvfit_rig_undistort(out, fx->rig, 0, NULL, 2, MVFIT_UNDISTORT_PIXELS), MVFIT_EINVAL);
  EXPECT(mvfit_rig_undistort(out, fx->rig, 9, pix, 2, MVFIT_UNDISTORT_PIXELS), MVFIT_EINVAL);
  EXPECT(mvfit_rig_undistort(out, fx->rig, 0, pix, 2, 2), MVFIT_EINVAL);
  EXPECT(mvfit_rig_undistort(out, fx->rig, 0, pix, 2, -1), MVFIT_EINVAL);
  pix[3] = NAN;
  EXPECT(mvfit_rig_undistort(out, fx->rig, 0, pix, 2, MVFIT_UNDISTORT_NORMALIZED), MVFIT_ENONFINITE);
  UNTOUCHED(out, 4);
}

/* ---- triangulate.h ---- */

static void triangulate_options_init(const sweep_fixture *fx) {
  (void)fx;
  mvfit_triangulate_options o;
  EXPECT(mvfit_triangulate_options_init(NULL, MVFIT_TRIANGULATE_OPTIONS_VERSION), MVFIT_EINVAL);
  EXPECT(mvfit_triangulate_options_init(&o, 0), MVFIT_EVERSION);
  EXPECT(mvfit_triangulate_options_init(&o, MVFIT_TRIANGULATE_OPTIONS_VERSION + 1), MVFIT_EVERSION);
}

/* Options that must be rejected (each with its code) by every function taking them. */
typedef struct bad_tri_options {
  mvfit_triangulate_options o;
  int code;
} bad_tri_options;

static size_t bad_triangulate_options(bad_tri_options out[8]) { /* fills 7 */
  const mvfit_triangulate_options d = MVFIT_TRIANGULATE_OPTIONS_INIT;
  size_t n = 0;
  for (int k = 0; k < 8; ++k) out[k].o = d, out[k].code = MVFIT_EINVAL;
  out[n++].o.version = 0;
  out[0].code = MVFIT_EVERSION;
  out[n++].o.min_views = 1;
  out[n++].o.min_confidence = NAN;
  out[n++].o.robust_threshold_px = NAN;
  out[n++].o.robust_threshold_px = -1;
  out[n++].o.min_ray_angle_deg = NAN;
  out[n++].o.weighted = 2;
  return n;
}

static void triangulate(const sweep_fixture *fx) {
  double kp[2 * 3 * 3] = {0}, pts[9];
  mvfit_triangulated_info info[3];
  for (int i = 0; i < 18; i += 3) kp[i] = 900, kp[i + 1] = 500, kp[i + 2] = 0.9;
  sweep_fill(pts, 9);
  EXPECT(mvfit_triangulate(NULL, info, 3, fx->rig, kp, 2, 3, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_triangulate(pts, info, 3, NULL, kp, 2, 3, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_triangulate(pts, info, 3, fx->rig, NULL, 2, 3, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_triangulate(pts, info, 2, fx->rig, kp, 2, 3, NULL), MVFIT_EBUFSIZE);
  EXPECT(mvfit_triangulate(pts, info, 3, fx->rig, kp, 3, 3, NULL), MVFIT_ESHAPE);
  bad_tri_options bad[8];
  const size_t nb = bad_triangulate_options(bad);
  for (size_t k = 0; k < nb; ++k) EXPECT(mvfit_triangulate(pts, info, 3, fx->rig, kp, 2, 3, &bad[k].o), bad[k].code);
  UNTOUCHED(pts, 9);
  /* NaN observations are absent, not an error: the keypoint is missing. */
  kp[0] = NAN;
  kp[3 * 3 + 2] = NAN;
  EXPECT_OK(mvfit_triangulate(pts, info, 3, fx->rig, kp, 2, 3, NULL));
  assert_int_equal(info[0].status, MVFIT_TRI_MISSING);
  assert_true(isnan(pts[0]) && isnan(pts[1]) && isnan(pts[2]));
}

static void triangulator_new(const sweep_fixture *fx) {
  mvfit_triangulator *t = NULL;
  EXPECT(mvfit_triangulator_new(NULL, fx->rig, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_triangulator_new(&t, NULL, NULL), MVFIT_EINVAL);
  bad_tri_options bad[8];
  const size_t nb = bad_triangulate_options(bad);
  for (size_t k = 0; k < nb; ++k) EXPECT(mvfit_triangulator_new(&t, fx->rig, &bad[k].o), bad[k].code);
  assert_null(t);
}

static void triangulator_set_options(const sweep_fixture *fx) {
  const mvfit_triangulate_options d = MVFIT_TRIANGULATE_OPTIONS_INIT;
  EXPECT(mvfit_triangulator_set_options(NULL, &d), MVFIT_EINVAL);
  bad_tri_options bad[8];
  const size_t nb = bad_triangulate_options(bad);
  for (size_t k = 0; k < nb; ++k) EXPECT(mvfit_triangulator_set_options(fx->tri, &bad[k].o), bad[k].code);
  EXPECT_OK(mvfit_triangulator_set_options(fx->tri, &d));
}

static void triangulator_run(const sweep_fixture *fx) {
  double kp[18] = {0}, pts[9];
  mvfit_triangulated_info info[3];
  sweep_fill(pts, 9);
  EXPECT(mvfit_triangulator_run(NULL, info, 3, fx->tri, kp, 2, 3), MVFIT_EINVAL);
  EXPECT(mvfit_triangulator_run(pts, info, 3, NULL, kp, 2, 3), MVFIT_EINVAL);
  EXPECT(mvfit_triangulator_run(pts, info, 3, fx->tri, NULL, 2, 3), MVFIT_EINVAL);
  EXPECT(mvfit_triangulator_run(pts, info, 2, fx->tri, kp, 2, 3), MVFIT_EBUFSIZE);
  EXPECT(mvfit_triangulator_run(pts, info, 3, fx->tri, kp, 1, 3), MVFIT_ESHAPE);
  UNTOUCHED(pts, 9);
}

static void triangulator_free(const sweep_fixture *fx) {
  (void)fx;
  mvfit_triangulator_free(NULL);
}

const sweep_entry sweep_camera[] = {
    {"mvfit_camera_desc_init", camera_desc_init},
    {"mvfit_rotation_to_matrix", rotation_to_matrix},
    {"mvfit_rotation_from_matrix", rotation_from_matrix},
    {"mvfit_rig_load_options_init", rig_load_options_init},
    {"mvfit_rig_new", rig_new},
    {"mvfit_rig_load", rig_load},
    {"mvfit_rig_load_opts", rig_load_opts},
    {"mvfit_rig_load_pair", rig_load_pair},
    {"mvfit_rig_save", rig_save},
    {"mvfit_rig_save_pair", rig_save_pair},
    {"mvfit_rig_free", rig_free},
    {"mvfit_rig_camera_count", rig_camera_count},
    {"mvfit_rig_camera", rig_camera},
    {"mvfit_rig_find_camera", rig_find_camera},
    {"mvfit_rig_camera_centre", rig_camera_centre},
    {"mvfit_rig_project", rig_project},
    {"mvfit_rig_undistort", rig_undistort},
    {"mvfit_triangulate_options_init", triangulate_options_init},
    {"mvfit_triangulate", triangulate},
    {"mvfit_triangulator_new", triangulator_new},
    {"mvfit_triangulator_set_options", triangulator_set_options},
    {"mvfit_triangulator_run", triangulator_run},
    {"mvfit_triangulator_free", triangulator_free},
    {NULL, NULL},
};
