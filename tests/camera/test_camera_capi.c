/* Cameras, rigs, calibration files and triangulation through the public C API. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <cmocka.h>

#include <mvfit/mvfit.h>

#include "common/shared_data.h"

#define DEMO MVFIT_SHARED_DATA "/pose2sim-demo/calibration/Calib_qualisys.toml"

/* Four cameras on a ring of radius 4 m looking at (0, 0, 1); world z is up. */
static void ring(mvfit_camera_desc cams[4]) {
  for (int v = 0; v < 4; ++v) {
    mvfit_camera_desc *c = &cams[v];
    assert_int_equal(mvfit_camera_desc_init(c), MVFIT_OK);
    snprintf(c->name, sizeof c->name, "cam%d", v);
    c->width = 1920;
    c->height = 1080;
    c->fx = 1200;
    c->fy = 1200;
    c->cx = 960;
    c->cy = 540;
    c->distortion_model = MVFIT_DISTORTION_OPENCV;
    c->distortion[0] = -0.2;
    c->distortion[1] = 0.04;
    c->distortion[2] = 0.001;
    const double a = 2 * M_PI * v / 4 + 0.3;
    const double C[3] = {4 * cos(a), 4 * sin(a), 1.5};
    double z[3] = {-C[0], -C[1], 1.0 - C[2]};
    const double nz = sqrt(z[0] * z[0] + z[1] * z[1] + z[2] * z[2]);
    for (int i = 0; i < 3; ++i) z[i] /= nz;
    double x[3] = {z[1], -z[0], 0}; /* z x up */
    const double nx = sqrt(x[0] * x[0] + x[1] * x[1]);
    x[0] /= nx;
    x[1] /= nx;
    const double y[3] = {z[1] * x[2] - z[2] * x[1], z[2] * x[0] - z[0] * x[2], z[0] * x[1] - z[1] * x[0]};
    for (int i = 0; i < 3; ++i) {
      c->rotation[i] = x[i];
      c->rotation[3 + i] = y[i];
      c->rotation[6 + i] = z[i];
    }
    for (int r = 0; r < 3; ++r)
      c->translation[r] = -(c->rotation[3 * r] * C[0] + c->rotation[3 * r + 1] * C[1] + c->rotation[3 * r + 2] * C[2]);
  }
}

static mvfit_rig *make_rig(void) {
  mvfit_camera_desc cams[4];
  ring(cams);
  mvfit_rig *rig = NULL;
  assert_int_equal(mvfit_rig_new(&rig, cams, 4), MVFIT_OK);
  assert_non_null(rig);
  return rig;
}

static void test_rig_from_structs(void **state) {
  (void)state;
  mvfit_rig *rig = make_rig();
  size_t n = 0, idx = 99;
  assert_int_equal(mvfit_rig_camera_count(&n, rig), MVFIT_OK);
  assert_int_equal(n, 4);
  assert_int_equal(mvfit_rig_find_camera(&idx, rig, "cam2"), MVFIT_OK);
  assert_int_equal(idx, 2);
  assert_int_equal(mvfit_rig_find_camera(&idx, rig, "nope"), MVFIT_ENOTFOUND);
  assert_non_null(strstr(mvfit_error_last()->message, "nope"));
  mvfit_camera_desc d;
  assert_int_equal(mvfit_rig_camera(&d, rig, 1), MVFIT_OK);
  assert_string_equal(d.name, "cam1");
  assert_true(d.fx == 1200 && d.distortion[0] == -0.2);
  assert_int_equal(mvfit_rig_camera(&d, rig, 4), MVFIT_EINVAL);
  double c[3];
  assert_int_equal(mvfit_rig_camera_centre(c, rig, 0), MVFIT_OK);
  assert_true(fabs(c[2] - 1.5) < 1e-12 && fabs(hypot(c[0], c[1]) - 4) < 1e-12);
  mvfit_rig_free(rig);
  mvfit_rig_free(NULL);
}

static void test_rig_new_errors(void **state) {
  (void)state;
  mvfit_camera_desc cams[4];
  mvfit_rig *rig = NULL;
  ring(cams);
  cams[1].fx = 0;
  assert_int_equal(mvfit_rig_new(&rig, cams, 4), MVFIT_EINVAL);
  assert_non_null(strstr(mvfit_error_last()->message, "cameras[1]"));
  ring(cams);
  cams[2].rotation[0] = 1.5;
  assert_int_equal(mvfit_rig_new(&rig, cams, 4), MVFIT_EINVAL);
  assert_non_null(strstr(mvfit_error_last()->message, "rotation"));
  ring(cams);
  cams[3].translation[1] = NAN;
  assert_int_equal(mvfit_rig_new(&rig, cams, 4), MVFIT_ENONFINITE);
  ring(cams);
  strcpy(cams[3].name, "cam0");
  assert_int_equal(mvfit_rig_new(&rig, cams, 4), MVFIT_EINVAL);
  assert_non_null(strstr(mvfit_error_last()->message, "duplicate"));
  ring(cams);
  memset(cams[0].name, 'x', sizeof cams[0].name);
  assert_int_equal(mvfit_rig_new(&rig, cams, 4), MVFIT_EINVAL);
  ring(cams);
  cams[0].distortion_model = 7;
  assert_int_equal(mvfit_rig_new(&rig, cams, 4), MVFIT_EINVAL);
  ring(cams);
  assert_int_equal(mvfit_rig_new(&rig, cams, 0), MVFIT_EINVAL);
  assert_int_equal(mvfit_rig_new(NULL, cams, 4), MVFIT_EINVAL);
  assert_null(rig);
}

static void test_project_and_undistort(void **state) {
  (void)state;
  mvfit_rig *rig = make_rig();
  const double pts[6] = {0.1, -0.2, 1.1, 0.3, 0.3, 0.4};
  double px[4], J[12];
  assert_int_equal(mvfit_rig_project(px, J, rig, 1, pts, 2), MVFIT_OK);
  /* Jacobian against central differences. */
  for (int p = 0; p < 2; ++p)
    for (int k = 0; k < 3; ++k) {
      double a[3], b[3], pa[2], pb[2];
      memcpy(a, pts + 3 * p, sizeof a);
      memcpy(b, pts + 3 * p, sizeof b);
      a[k] += 1e-6;
      b[k] -= 1e-6;
      assert_int_equal(mvfit_rig_project(pa, NULL, rig, 1, a, 1), MVFIT_OK);
      assert_int_equal(mvfit_rig_project(pb, NULL, rig, 1, b, 1), MVFIT_OK);
      for (int r = 0; r < 2; ++r) assert_true(fabs((pa[r] - pb[r]) / 2e-6 - J[6 * p + 3 * r + k]) < 1e-6 * 2000);
    }
  /* Undistorting the projections and re-projecting without distortion agree. */
  double und[4];
  assert_int_equal(mvfit_rig_undistort(und, rig, 1, px, 2, MVFIT_UNDISTORT_NORMALIZED), MVFIT_OK);
  mvfit_camera_desc d;
  assert_int_equal(mvfit_rig_camera(&d, rig, 1), MVFIT_OK);
  for (int p = 0; p < 2; ++p) {
    double xc[3];
    for (int r = 0; r < 3; ++r)
      xc[r] = d.rotation[3 * r] * pts[3 * p] + d.rotation[3 * r + 1] * pts[3 * p + 1] + d.rotation[3 * r + 2] * pts[3 * p + 2] + d.translation[r];
    assert_true(fabs(und[2 * p] - xc[0] / xc[2]) < 1e-12 && fabs(und[2 * p + 1] - xc[1] / xc[2]) < 1e-12);
  }
  /* A point behind the camera: NaN, not an error. */
  double cen[3];
  assert_int_equal(mvfit_rig_camera_centre(cen, rig, 1), MVFIT_OK);
  const double behind[3] = {2 * cen[0], 2 * cen[1], cen[2]};
  assert_int_equal(mvfit_rig_project(px, NULL, rig, 1, behind, 1), MVFIT_OK);
  assert_true(isnan(px[0]) && isnan(px[1]));
  const double bad[3] = {NAN, 0, 0};
  assert_int_equal(mvfit_rig_project(px, NULL, rig, 1, bad, 1), MVFIT_ENONFINITE);
  assert_int_equal(mvfit_rig_undistort(und, rig, 1, px, 1, 5), MVFIT_EINVAL);
  mvfit_rig_free(rig);
}

static void test_rotation_helpers(void **state) {
  (void)state;
  const double r[3] = {0.3, -1.1, 0.2};
  double R[9], r2[3];
  assert_int_equal(mvfit_rotation_to_matrix(R, r), MVFIT_OK);
  assert_int_equal(mvfit_rotation_from_matrix(r2, R), MVFIT_OK);
  for (int i = 0; i < 3; ++i) assert_true(fabs(r[i] - r2[i]) < 1e-12);
  R[0] *= 2;
  assert_int_equal(mvfit_rotation_from_matrix(r2, R), MVFIT_EINVAL);
}

static void test_load_and_convert_demo(void **state) {
  (void)state;
  MVFIT_SKIP_WITHOUT_SHARED_DATA("pose2sim-demo/calibration/Calib_qualisys.toml");
  mvfit_rig *rig = NULL, *back = NULL;
  assert_int_equal(mvfit_rig_load(&rig, DEMO), MVFIT_OK);
  size_t n = 0;
  assert_int_equal(mvfit_rig_camera_count(&n, rig), MVFIT_OK);
  assert_int_equal(n, 4);
  const char *outs[3] = {MVFIT_BINARY_DIR "/h4_capi.json", MVFIT_BINARY_DIR "/h4_capi.yml", MVFIT_BINARY_DIR "/h4_capi.toml"};
  for (int k = 0; k < 3; ++k) {
    assert_int_equal(mvfit_rig_save(rig, outs[k], MVFIT_CALIB_AUTO), MVFIT_OK);
    assert_int_equal(mvfit_rig_load(&back, outs[k]), MVFIT_OK);
    for (size_t i = 0; i < 4; ++i) {
      mvfit_camera_desc a, b;
      assert_int_equal(mvfit_rig_camera(&a, rig, i), MVFIT_OK);
      assert_int_equal(mvfit_rig_camera(&b, back, i), MVFIT_OK);
      assert_string_equal(a.name, b.name);
      assert_true(a.fx == b.fx && a.cy == b.cy && a.distortion[1] == b.distortion[1] && a.translation[2] == b.translation[2]);
      for (int j = 0; j < 9; ++j) assert_true(fabs(a.rotation[j] - b.rotation[j]) < 1e-14);
    }
    mvfit_rig_free(back);
    back = NULL;
  }
  assert_int_equal(mvfit_rig_save_pair(rig, MVFIT_BINARY_DIR "/h4_capi_intri.yml", MVFIT_BINARY_DIR "/h4_capi_extri.yml"), MVFIT_OK);
  assert_int_equal(mvfit_rig_load_pair(&back, MVFIT_BINARY_DIR "/h4_capi_intri.yml", MVFIT_BINARY_DIR "/h4_capi_extri.yml", NULL), MVFIT_OK);
  mvfit_rig_free(back);
  assert_int_equal(mvfit_rig_save(rig, MVFIT_BINARY_DIR "/h4.qca.txt", MVFIT_CALIB_QUALISYS), MVFIT_EINVAL);
  /* Options: versioned, and a wrong unit scale is applied as asked. */
  mvfit_rig_load_options o = MVFIT_RIG_LOAD_OPTIONS_INIT;
  o.units_to_metres = 1000;
  assert_int_equal(mvfit_rig_load_opts(&back, DEMO, &o), MVFIT_OK);
  mvfit_camera_desc a, b;
  assert_int_equal(mvfit_rig_camera(&a, rig, 0), MVFIT_OK);
  assert_int_equal(mvfit_rig_camera(&b, back, 0), MVFIT_OK);
  assert_true(fabs(b.translation[0] - 1000 * a.translation[0]) < 1e-9);
  mvfit_rig_free(back);
  o.version = 99;
  assert_int_equal(mvfit_rig_load_opts(&back, DEMO, &o), MVFIT_EVERSION);
  assert_int_equal(mvfit_rig_load_options_init(&o, 99), MVFIT_EVERSION);
  mvfit_rig_free(rig);
}

static void test_load_errors(void **state) {
  (void)state;
  mvfit_rig *rig = NULL;
  assert_int_equal(mvfit_rig_load(&rig, "/nonexistent/calib.toml"), MVFIT_EIO);
  assert_non_null(strstr(mvfit_error_last()->message, "/nonexistent/calib.toml"));
  assert_non_null(strstr(mvfit_error_last()->message, "mvfit_rig_load"));
  assert_int_equal(mvfit_rig_load(&rig, NULL), MVFIT_EINVAL);
  const char *p = MVFIT_BINARY_DIR "/h4_empty.toml";
  FILE *f = fopen(p, "w");
  assert_non_null(f);
  fclose(f);
  assert_int_equal(mvfit_rig_load(&rig, p), MVFIT_EFORMAT);
  assert_non_null(strstr(mvfit_error_last()->message, "empty"));
  assert_null(rig);
}

static void test_triangulate(void **state) {
  (void)state;
  mvfit_rig *rig = make_rig();
  enum { K = 5 };
  double truth[K][3], kp[4][K][3];
  for (int k = 0; k < K; ++k) {
    truth[k][0] = 0.1 * k - 0.2;
    truth[k][1] = 0.05 * k;
    truth[k][2] = 0.6 + 0.2 * k;
  }
  for (size_t v = 0; v < 4; ++v)
    for (int k = 0; k < K; ++k) {
      double px[2];
      assert_int_equal(mvfit_rig_project(px, NULL, rig, v, truth[k], 1), MVFIT_OK);
      kp[v][k][0] = px[0];
      kp[v][k][1] = px[1];
      kp[v][k][2] = 0.8;
    }
  for (int v = 1; v < 4; ++v) kp[v][3][2] = 0; /* keypoint 3: one view only */
  double out[K][3];
  mvfit_triangulated_info info[K];
  assert_int_equal(mvfit_triangulate(&out[0][0], info, K, rig, &kp[0][0][0], 4, K, NULL), MVFIT_OK);
  for (int k = 0; k < K; ++k) {
    if (k == 3) {
      assert_int_equal(info[k].status, MVFIT_TRI_MISSING);
      assert_true(isnan(out[k][0]) && isnan(out[k][1]) && isnan(out[k][2]));
      assert_true(isnan(info[k].reproj_error_px));
      continue;
    }
    assert_int_equal(info[k].status, MVFIT_TRI_OK);
    assert_int_equal(info[k].views_used, 4);
    assert_true(info[k].view_mask == 0xF);
    assert_true(fabs(info[k].confidence - 0.8) < 1e-12);
    assert_true(info[k].reproj_error_px < 1e-6);
    for (int i = 0; i < 3; ++i) assert_true(fabs(out[k][i] - truth[k][i]) < 1e-6);
  }
  /* Buffers and shapes. */
  assert_int_equal(mvfit_triangulate(&out[0][0], info, K - 1, rig, &kp[0][0][0], 4, K, NULL), MVFIT_EBUFSIZE);
  assert_int_equal(mvfit_triangulate(&out[0][0], info, K, rig, &kp[0][0][0], 3, K, NULL), MVFIT_ESHAPE);
  assert_int_equal(mvfit_triangulate(&out[0][0], NULL, K, rig, &kp[0][0][0], 4, K, NULL), MVFIT_OK);
  mvfit_triangulate_options o;
  assert_int_equal(mvfit_triangulate_options_init(&o, MVFIT_TRIANGULATE_OPTIONS_VERSION), MVFIT_OK);
  assert_int_equal(o.min_views, 2);
  assert_int_equal(o.weighted, 1);
  assert_int_equal(o.robust, 1);
  assert_true(o.robust_threshold_px == 15.0);
  assert_int_equal(mvfit_triangulate_options_init(&o, 2), MVFIT_EVERSION);
  o.version = 0;
  assert_int_equal(mvfit_triangulate(&out[0][0], info, K, rig, &kp[0][0][0], 4, K, &o), MVFIT_EVERSION);
  mvfit_triangulate_options bad = MVFIT_TRIANGULATE_OPTIONS_INIT;
  bad.min_views = 1;
  assert_int_equal(mvfit_triangulate(&out[0][0], info, K, rig, &kp[0][0][0], 4, K, &bad), MVFIT_EINVAL);
  assert_non_null(strstr(mvfit_error_last()->message, "min_views"));

  /* The reusable handle, robust mode, outlier in view 0 of keypoint 0. */
  mvfit_triangulate_options ro = MVFIT_TRIANGULATE_OPTIONS_INIT;
  ro.robust = 1;
  mvfit_triangulator *tri = NULL;
  assert_int_equal(mvfit_triangulator_new(&tri, rig, &ro), MVFIT_OK);
  mvfit_rig_free(rig); /* the triangulator keeps its own copy */
  kp[0][0][0] += 80;
  assert_int_equal(mvfit_triangulator_run(&out[0][0], info, K, tri, &kp[0][0][0], 4, K), MVFIT_OK);
  assert_int_equal(info[0].status, MVFIT_TRI_OK);
  printf("robust: mask %#llx err %g\n", (unsigned long long)info[0].view_mask, info[0].reproj_error_px);
  assert_true(info[0].view_mask == 0xE);
  for (int i = 0; i < 3; ++i) assert_true(fabs(out[0][i] - truth[0][i]) < 1e-6);
  assert_int_equal(mvfit_triangulator_set_options(tri, &bad), MVFIT_EINVAL);
  assert_int_equal(mvfit_triangulator_run(&out[0][0], info, K, NULL, &kp[0][0][0], 4, K), MVFIT_EINVAL);
  mvfit_triangulator_free(tri);
  mvfit_triangulator_free(NULL);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_rig_from_structs),     cmocka_unit_test(test_rig_new_errors),
      cmocka_unit_test(test_project_and_undistort), cmocka_unit_test(test_rotation_helpers),
      cmocka_unit_test(test_load_and_convert_demo), cmocka_unit_test(test_load_errors),
      cmocka_unit_test(test_triangulate),
  };
  return mvfit_test_exit(cmocka_run_group_tests(tests, NULL, NULL));
}
