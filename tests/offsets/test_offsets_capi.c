/* Shift vectors through the public C API (mvfit/offsets.h): ground truth,
 * joint maps and offsets; learning recovers a planted offset and applying it
 * to a fit result reproduces the truth; every bad file and argument gives its
 * error code and a message naming the problem, and no handle. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#include <cmocka.h>

#include <mvfit/mvfit.h>

#include "common/capi_test.h"

static mvfit_model *g_model;

static int setup(void **state) {
  (void)state;
  scratch_open("offsets_capi");
  return mvfit_model_new_default(&g_model);
}

static int teardown(void **state) {
  (void)state;
  mvfit_model_free(g_model);
  return scratch_remove();
}

/* A bad ground-truth file: the code, a message naming `needle`, no handle. */
static void expect_bad_truth(const char *rel, const char *text, int code, const char *needle) {
  mvfit_truth *t = (mvfit_truth *)1;
  if (text) write_file(rel, text);
  expect_error(mvfit_truth_load(&t, path_of(rel), NULL), code, needle);
  assert_null(t);
}

static void test_bad_truth_files(void **state) {
  (void)state;
  expect_bad_truth("absent.json", NULL, MVFIT_EIO, "absent.json");
  expect_bad_truth("cut.json", "{\"joints\": [\"a\"], \"units\": \"m\", \"frames\": [{\"0\": [[1,", MVFIT_ETRUNCATED,
                   "cut.json");
  expect_bad_truth("shape.json", "{\"joints\": [\"a\", \"b\"], \"units\": \"m\", \"frames\": [{\"0\": [[1, 2, 3]]}]}",
                   MVFIT_ESHAPE, "frames[0]");
  expect_bad_truth("row.json", "{\"joints\": [\"a\"], \"units\": \"m\", \"frames\": [{\"0\": [[1, 2, 3, 4]]}]}",
                   MVFIT_ESHAPE, "joint 0");
  expect_bad_truth("nan.csv", "frame,joint,x,y,z\n0,a,1,nan,3\n", MVFIT_ENONFINITE, "nan");
  expect_bad_truth("big.json", "{\"joints\": [\"a\"], \"units\": \"m\", \"frames\": [{\"0\": [[1e400, 2, 3]]}]}",
                   MVFIT_ENONFINITE, "big.json");
  expect_bad_truth("empty.json", "{\"joints\": [\"a\"], \"units\": \"m\", \"frames\": []}", MVFIT_ENODATA, "empty");
  expect_bad_truth("nobody.json", "{\"joints\": [\"a\"], \"units\": \"m\", \"frames\": [{}, {}]}", MVFIT_ENODATA,
                   "nobody");
  expect_bad_truth("units.json", "{\"joints\": [\"a\"], \"units\": \"ft\", \"frames\": [{}]}", MVFIT_EUNITS, "ft");
  expect_bad_truth("nounits.json", "{\"joints\": [\"a\"], \"frames\": [{}]}", MVFIT_EMISSING, "units");
  expect_bad_truth("truth.txt", "", MVFIT_EFORMAT, ".json or .csv");
  {
    mvfit_truth *t = NULL;
    mvfit_truth_load_options o = MVFIT_TRUTH_LOAD_OPTIONS_INIT;
    write_file("plain.txt", "frame,joint,x,y,z\n0,a,1,2,3\n");
    o.format = MVFIT_TRUTH_CSV;
    assert_int_equal(mvfit_truth_load(&t, path_of("plain.txt"), &o), MVFIT_OK);
    mvfit_truth_free(t);
    o.version = 2;
    expect_error(mvfit_truth_load(&t, path_of("plain.txt"), &o), MVFIT_EVERSION, "version");
    o.version = 1;
    o.format = 7;
    expect_error(mvfit_truth_load(&t, path_of("plain.txt"), &o), MVFIT_EINVAL, "format");
    expect_error(mvfit_truth_load(NULL, path_of("plain.txt"), NULL), MVFIT_EINVAL, "NULL");
    expect_error(mvfit_truth_load_options_init(&o, 0), MVFIT_EVERSION, "version");
  }
}

static void test_truth_queries(void **state) {
  mvfit_truth *t = NULL;
  size_t n = 0, count = 0;
  int64_t first = 0, end = 0;
  const char *up = NULL, *name = NULL;
  double pts[6], small[3];
  (void)state;
  write_file("t.json",
             "{\"joints\": [\"a\", \"b\"], \"units\": \"mm\", \"up\": \"z\", \"first_frame\": 10, "
             "\"frames\": [{\"p\": [[1, 2, 3], null]}, {\"q\": [[4, 5, 6], [7, 8, 9]]}]}");
  assert_int_equal(mvfit_truth_load(&t, path_of("t.json"), NULL), MVFIT_OK);
  assert_int_equal(mvfit_truth_num_joints(&n, t), MVFIT_OK);
  assert_int_equal(n, 2);
  assert_int_equal(mvfit_truth_num_people(&n, t), MVFIT_OK);
  assert_int_equal(n, 2);
  assert_int_equal(mvfit_truth_joint_name(&name, t, 1), MVFIT_OK);
  assert_string_equal(name, "b");
  assert_int_equal(mvfit_truth_person_id(&name, t, 1), MVFIT_OK);
  assert_string_equal(name, "q");
  expect_error(mvfit_truth_joint_name(&name, t, 2), MVFIT_EINVAL, "out of range");
  assert_int_equal(mvfit_truth_frames(&first, &end, &up, t), MVFIT_OK);
  assert_true(first == 10 && end == 12);
  assert_string_equal(up, "z");
  /* The buffer protocol: a count query, a small buffer, then the rows. */
  mvfit_error_clear();
  assert_int_equal(mvfit_truth_points(NULL, 0, &count, t, 10, "p"), MVFIT_OK);
  assert_int_equal(count, 2);
  assert_int_equal(mvfit_error_last()->code, MVFIT_OK);
  count = 0;
  small[0] = 42;
  expect_error(mvfit_truth_points(small, 1, &count, t, 10, "p"), MVFIT_EBUFSIZE, "capacity");
  assert_int_equal(count, 2);
  assert_true(small[0] == 42);
  assert_int_equal(mvfit_truth_points(pts, 2, &count, t, 10, "p"), MVFIT_OK);
  assert_true(fabs(pts[0] - 0.001) < 1e-15 && fabs(pts[2] - 0.003) < 1e-15 && isnan(pts[3]));
  assert_int_equal(mvfit_truth_points(pts, 2, NULL, t, 10, "q"), MVFIT_OK); /* absent: NaN rows */
  assert_true(isnan(pts[0]) && isnan(pts[5]));
  assert_int_equal(mvfit_truth_points(pts, 2, NULL, t, 99, "q"), MVFIT_OK); /* outside the take */
  assert_true(isnan(pts[0]));
  expect_error(mvfit_truth_points(pts, 2, NULL, t, 10, "r"), MVFIT_ENOTFOUND, "'r'");
  mvfit_truth_free(t);
  mvfit_truth_free(NULL);
}

static void test_joint_maps(void **state) {
  mvfit_joint_map *m = (mvfit_joint_map *)1;
  mvfit_layout *b25 = NULL, *b25b = NULL;
  const char *name = NULL;
  size_t n = 0, count = 0;
  double pts[3 * 49], out[3 * 15];
  int i;
  (void)state;
  expect_error(mvfit_joint_map_builtin(&m, "shelves"), MVFIT_ENOTFOUND, "shelf");
  assert_null(m);
  assert_string_equal(mvfit_joint_map_builtin_name(0), "shelf");
  assert_null(mvfit_joint_map_builtin_name(3));
  assert_int_equal(mvfit_layout_builtin(&b25, "BODY_25"), MVFIT_OK);
  assert_int_equal(mvfit_layout_builtin(&b25b, "BODY_25B"), MVFIT_OK);
  assert_int_equal(mvfit_joint_map_builtin(&m, "SHELF_BODY25"), MVFIT_OK);
  assert_int_equal(mvfit_joint_map_num_entries(&n, m), MVFIT_OK);
  assert_int_equal(n, 15);
  assert_int_equal(mvfit_joint_map_truth_name(&name, m, 14), MVFIT_OK);
  assert_string_equal(name, "pelvis");
  for (i = 0; i < 3 * 49; ++i) pts[i] = i;
  assert_int_equal(mvfit_joint_map_points(out, 15, &count, m, b25, pts, 49), MVFIT_OK);
  assert_int_equal(count, 15);
  assert_true(out[0] == pts[3 * (24 + 11)]); /* right_ankle = RAnkle */
  assert_true(out[3 * 13] == pts[3 * 15]);   /* top_head = joint:head */
  /* A map naming a point the layout lacks, a keypoint without a layout, wrong counts. */
  expect_error(mvfit_joint_map_points(out, 15, NULL, m, b25b, pts, 49), MVFIT_ENOTFOUND, "Neck");
  expect_error(mvfit_joint_map_points(out, 15, NULL, m, NULL, pts, 24), MVFIT_EINVAL, "no layout");
  expect_error(mvfit_joint_map_points(out, 15, NULL, m, b25, pts, 48), MVFIT_EINVAL, "expected 49");
  mvfit_joint_map_free(m);

  /* Files and arrays: midpoints, an unknown SMPL name, a point mapped twice. */
  write_file("map.json",
             "{\"format\": \"mvfit-joint-map-1\", \"joints\": [{\"truth\": \"mid\", \"midpoint\": "
             "[\"joint:left_hip\", \"joint:right_hip\"]}, {\"truth\": \"n\", \"point\": \"joint:neck\"}]}");
  assert_int_equal(mvfit_joint_map_load(&m, path_of("map.json")), MVFIT_OK);
  assert_int_equal(mvfit_joint_map_points(out, 2, NULL, m, NULL, pts, 24), MVFIT_OK);
  assert_true(out[0] == 0.5 * (pts[3] + pts[6]) && out[3] == pts[36]);
  mvfit_joint_map_free(m);
  write_file("badmap.json",
             "{\"format\": \"mvfit-joint-map-1\", \"joints\": [{\"truth\": \"n\", \"point\": \"joint:nek\"}]}");
  expect_error(mvfit_joint_map_load(&m, path_of("badmap.json")), MVFIT_ENOTFOUND, "nek");
  assert_null(m);
  expect_error(mvfit_joint_map_load(&m, path_of("nomap.json")), MVFIT_EIO, "nomap.json");
  {
    const char *truth[2] = {"a", "b"}, *pa[2] = {"joint:neck", "joint:neck"}, *pb[2] = {NULL, "joint:head"};
    assert_int_equal(mvfit_joint_map_new(&m, "arrays", truth, pa, pb, 2), MVFIT_OK);
    mvfit_joint_map_free(m);
    expect_error(mvfit_joint_map_new(&m, "arrays", truth, pa, NULL, 2), MVFIT_EINVAL, "already stands");
    assert_null(m);
    expect_error(mvfit_joint_map_new(&m, NULL, truth, pa, NULL, 0), MVFIT_EINVAL, "count");
  }
  mvfit_layout_free(b25);
  mvfit_layout_free(b25b);
}

/* R = A B for row-major 3x3. */
static void mul3(double *r, const double *a, const double *b) {
  int i, j, k;
  for (i = 0; i < 3; ++i)
    for (j = 0; j < 3; ++j) {
      r[3 * i + j] = 0;
      for (k = 0; k < 3; ++k) r[3 * i + j] += a[3 * i + k] * b[3 * k + j];
    }
}

static void rot_apply(double *out, const double *R, const double *v) {
  int i;
  for (i = 0; i < 3; ++i) out[i] = R[3 * i] * v[0] + R[3 * i + 1] * v[1] + R[3 * i + 2] * v[2];
}

/* Learning from joints whose truth is fitted + R_carrier d (pelvis frame for
 * the hip, the left hip's frame for the knee) recovers d; saved, loaded and
 * applied to a fit result, it lands on R_carrier d from the fitted joint. */
static void test_learn_save_apply(void **state) {
  enum { F = 12 };
  const char *names[3] = {"hip", "knee", "pelvis_mid"};
  const char *pa[3] = {"joint:left_hip", "joint:left_knee", "joint:left_hip"};
  const char *pb[3] = {NULL, NULL, "joint:right_hip"};
  const double d_hip[3] = {0.03, -0.05, 0.01}, d_knee[3] = {-0.01, 0.02, 0.04};
  static double poses[F * 72], points[F * 72], truth[F * 9];
  mvfit_joint_map *map = NULL;
  mvfit_offsets *off = NULL, *back = NULL;
  mvfit_offset_samples s;
  mvfit_offsets_learn_options lo;
  mvfit_offset_info info;
  unsigned seed = 5;
  size_t n = 0, f;
  int i;
  (void)state;
  for (f = 0; f < F; ++f) {
    double R0[9], R1[9], G1[9], w[3];
    for (i = 0; i < 72; ++i) {
      seed = seed * 1103515245u + 12345u;
      poses[72 * f + i] = ((seed >> 8) % 2001 - 1000) / 1000.0 * (i < 3 ? 1.5 : 0.5);
    }
    assert_int_equal(mvfit_model_forward(g_model, NULL, 0, &poses[72 * f], NULL, NULL, 0, &points[72 * f], 72), 0);
    assert_int_equal(mvfit_rotation_to_matrix(R0, &poses[72 * f]), 0);
    assert_int_equal(mvfit_rotation_to_matrix(R1, &poses[72 * f + 3]), 0);
    mul3(G1, R0, R1);
    rot_apply(w, R0, d_hip);
    for (i = 0; i < 3; ++i) truth[9 * f + i] = points[72 * f + 3 + i] + w[i];
    rot_apply(w, G1, d_knee);
    for (i = 0; i < 3; ++i) truth[9 * f + 3 + i] = points[72 * f + 12 + i] + w[i];
    for (i = 0; i < 3; ++i) truth[9 * f + 6 + i] = NAN;
  }
  assert_int_equal(mvfit_joint_map_new(&map, "t", names, pa, pb, 3), MVFIT_OK);
  assert_int_equal(mvfit_offset_samples_init(&s, MVFIT_OFFSET_SAMPLES_VERSION), MVFIT_OK);
  s.num_frames = F;
  s.num_points = 24;
  s.poses = poses;
  s.points = points;
  s.num_truth_joints = 3;
  s.truth_joint_names = names;
  s.truth = truth;
  assert_int_equal(mvfit_offsets_learn_options_init(&lo, MVFIT_OFFSETS_LEARN_OPTIONS_VERSION), MVFIT_OK);
  lo.note = "planted";
  assert_int_equal(mvfit_offsets_learn(&off, g_model, NULL, map, &s, &lo), MVFIT_OK);
  assert_int_equal(mvfit_offsets_count(&n, off), MVFIT_OK);
  assert_int_equal(n, 2);
  {
    const char *ln = NULL; /* joints only: no layout needed */
    assert_int_equal(mvfit_offsets_layout_name(&ln, off), MVFIT_OK);
    assert_string_equal(ln, "");
  }
  info.version = MVFIT_OFFSET_INFO_VERSION;
  assert_int_equal(mvfit_offsets_get(&info, off, 1), MVFIT_OK);
  assert_string_equal(info.point, "joint:left_knee");
  assert_int_equal(info.frame_joint, 1);
  assert_int_equal(info.samples, F);
  for (i = 0; i < 3; ++i) assert_true(fabs(info.offset[i] - d_knee[i]) < 1e-12); /* 12 exact samples */
  assert_true(info.rms_after < 1e-12);

  /* Save and load: the same numbers. */
  assert_int_equal(mvfit_offsets_save(off, path_of("o.json")), MVFIT_OK);
  assert_int_equal(mvfit_offsets_load(&back, path_of("o.json")), MVFIT_OK);
  assert_int_equal(mvfit_offsets_get(&info, back, 0), MVFIT_OK);
  assert_string_equal(info.point, "joint:left_hip");
  assert_int_equal(info.frame_joint, 0);
  for (i = 0; i < 3; ++i) assert_true(fabs(info.offset[i] - d_hip[i]) < 1e-12);

  /* Applied to raw points: the truth; to a fit result: the result's joints moved the same way. */
  {
    double moved[72], res_joints[72], res_pose[72], want[72];
    size_t count = 0;
    mvfit_fitter *fitter = NULL;
    const mvfit_fit_result *r = NULL;
    assert_int_equal(mvfit_offsets_apply(moved, 24, &count, back, g_model, NULL, &poses[0], &points[0], 24), MVFIT_OK);
    assert_int_equal(count, 24);
    for (i = 0; i < 3; ++i) assert_true(fabs(moved[3 + i] - truth[i]) < 1e-12 && fabs(moved[12 + i] - truth[3 + i]) < 1e-12);
    assert_true(moved[0] == points[0] && moved[71] == points[71]);
    assert_int_equal(mvfit_fitter_new(&fitter, g_model, NULL), MVFIT_OK);
    assert_int_equal(mvfit_fitter_fit_3d(NULL, fitter, &points[72], NULL, 24), MVFIT_OK);
    assert_int_equal(mvfit_fitter_last_result(&r, fitter), MVFIT_OK);
    assert_int_equal(mvfit_offsets_apply_result(moved, 24, &count, back, r, NULL), MVFIT_OK);
    assert_int_equal(mvfit_fit_result_joints(r, res_joints, 72), MVFIT_OK);
    assert_int_equal(mvfit_fit_result_params(r, NULL, 0, NULL, res_pose, NULL), MVFIT_OK);
    assert_int_equal(mvfit_offsets_apply(want, 24, NULL, back, g_model, NULL, res_pose, res_joints, 24), MVFIT_OK);
    for (i = 0; i < 72; ++i) assert_true(fabs(moved[i] - want[i]) < 1e-12);
    for (i = 0; i < 3; ++i) assert_true(fabs(moved[3 + i] - res_joints[3 + i]) > 0 || d_hip[i] == 0);
    expect_error(mvfit_offsets_apply_result(moved, 23, &count, back, r, NULL), MVFIT_EBUFSIZE, "capacity");
    assert_int_equal(count, 24);
    res_pose[7] = NAN;
    expect_error(mvfit_offsets_apply(want, 24, NULL, back, g_model, NULL, res_pose, res_joints, 24), MVFIT_ENONFINITE,
                 "pose value 7");
    mvfit_fitter_free(fitter);
  }

  /* Learning errors: nothing paired, an unknown truth joint, a bad version, a wrong point count. */
  {
    mvfit_offsets *o = (mvfit_offsets *)1;
    static double nan_truth[F * 9];
    const char *other[3] = {"hip", "knee", "hips"};
    for (i = 0; i < F * 9; ++i) nan_truth[i] = NAN;
    s.truth = nan_truth;
    expect_error(mvfit_offsets_learn(&o, g_model, NULL, map, &s, NULL), MVFIT_ENODATA, "no frame");
    assert_null(o);
    s.truth = truth;
    s.truth_joint_names = other;
    expect_error(mvfit_offsets_learn(&o, g_model, NULL, map, &s, NULL), MVFIT_ENOTFOUND, "pelvis_mid");
    s.truth_joint_names = names;
    s.num_points = 49;
    expect_error(mvfit_offsets_learn(&o, g_model, NULL, map, &s, NULL), MVFIT_EINVAL, "expected 24");
    s.num_points = 24;
    s.version = 9;
    expect_error(mvfit_offsets_learn(&o, g_model, NULL, map, &s, NULL), MVFIT_EVERSION, "mvfit_offset_samples");
    s.version = MVFIT_OFFSET_SAMPLES_VERSION;
    lo.min_samples = 0;
    expect_error(mvfit_offsets_learn(&o, g_model, NULL, map, &s, &lo), MVFIT_EINVAL, "min_samples");
    expect_error(mvfit_offsets_learn(&o, NULL, NULL, map, &s, NULL), MVFIT_EINVAL, "model");
    info.version = 0;
    expect_error(mvfit_offsets_get(&info, off, 0), MVFIT_EVERSION, "mvfit_offset_info");
    info.version = MVFIT_OFFSET_INFO_VERSION;
    expect_error(mvfit_offsets_get(&info, off, 2), MVFIT_EINVAL, "out of range");
  }
  mvfit_offsets_free(off);
  mvfit_offsets_free(back);
  mvfit_offsets_free(NULL);
  mvfit_joint_map_free(map);
}

static void test_bad_offsets_files(void **state) {
  mvfit_offsets *o = (mvfit_offsets *)1;
  mvfit_layout *b25b = NULL;
  double pose[72] = {0}, pts[3 * 49] = {0};
  (void)state;
  expect_error(mvfit_offsets_load(&o, path_of("none.json")), MVFIT_EIO, "none.json");
  assert_null(o);
  write_file("cut.json", "{\"format\": \"mvfit-offsets-1\", \"units\": \"m\", \"offsets\": [");
  expect_error(mvfit_offsets_load(&o, path_of("cut.json")), MVFIT_ETRUNCATED, "cut.json");
  write_file("mm.json", "{\"format\": \"mvfit-offsets-1\", \"units\": \"mm\", \"offsets\": []}");
  expect_error(mvfit_offsets_load(&o, path_of("mm.json")), MVFIT_EUNITS, "metres");
  write_file("kp.json",
             "{\"format\": \"mvfit-offsets-1\", \"units\": \"m\", \"layout\": \"BODY_25\", \"offsets\": [{\"point\": "
             "\"keypoint:MidHip\", \"frame_joint\": \"pelvis\", \"offset\": [0, 0.1, 0]}]}");
  assert_int_equal(mvfit_offsets_load(&o, path_of("kp.json")), MVFIT_OK);
  {
    const char *ln = NULL;
    assert_int_equal(mvfit_offsets_layout_name(&ln, o), MVFIT_OK);
    assert_string_equal(ln, "BODY_25");
  }
  assert_int_equal(mvfit_layout_builtin(&b25b, "BODY_25B"), MVFIT_OK);
  expect_error(mvfit_offsets_apply(pts, 49, NULL, o, g_model, b25b, pose, pts, 49), MVFIT_EINVAL, "layout BODY_25");
  pose[4] = NAN;
  expect_error(mvfit_offsets_apply(pts, 24, NULL, o, g_model, NULL, pose, pts, 24), MVFIT_EINVAL, "no layout");
  mvfit_offsets_free(o);
  mvfit_layout_free(b25b);
  expect_error(mvfit_offsets_save(NULL, path_of("x.json")), MVFIT_EINVAL, "NULL");
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_bad_truth_files), cmocka_unit_test(test_truth_queries),
      cmocka_unit_test(test_joint_maps),      cmocka_unit_test(test_learn_save_apply),
      cmocka_unit_test(test_bad_offsets_files),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
