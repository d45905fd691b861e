/* Keypoint files, sequences and person selection through the public C API. */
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
#include "common/shared_data.h"

static const char *kTwo =
    "{\"people\":[{\"pose_keypoints_2d\":[1,2,0.5,3,4,0,5,6,1]},"
    "{\"pose_keypoints_2d\":[10,20,0.9,30,40,0.8,50,60,0.7]}]}";

static int setup(void **state) {
  (void)state;
  scratch_open("kp_capi");
  mkdir(path_of("a"), 0700);
  mkdir(path_of("b"), 0700);
  write_file("one.json", kTwo);
  write_file("bad.json", "{\"people\":[{\"pose_keypoints_2d\":[1,2,3,4]}]}");
  write_file("a/x_000000000000_keypoints.json", kTwo);
  write_file("a/x_000000000001_keypoints.json", kTwo);
  write_file("b/y_000000000000_keypoints.json", "{\"people\":[]}");
  write_file("b/y_000000000001_keypoints.json", kTwo);
  return 0;
}

static int teardown(void **state) {
  (void)state;
  return scratch_remove();
}

static void test_read_file(void **state) {
  (void)state;
  uint32_t np = 0, nk = 0;
  /* Sizing call: the counts come back with MVFIT_EBUFSIZE. */
  expect_error(mvfit_keypoints_read_file(NULL, 0, &np, &nk, path_of("one.json"), NULL), MVFIT_EBUFSIZE,
               "capacity 0 < 18");
  assert_int_equal(np, 2);
  assert_int_equal(nk, 3);
  double buf[18];
  assert_int_equal(mvfit_keypoints_read_file(buf, 18, &np, &nk, path_of("one.json"), NULL), MVFIT_OK);
  assert_true(buf[0] == 1 && buf[9] == 10 && buf[17] == 0.7);
  /* Reader errors keep their codes and name the file. */
  expect_error(mvfit_keypoints_read_file(buf, 18, &np, &nk, path_of("bad.json"), NULL), MVFIT_ESHAPE,
               "bad.json: people[0].pose_keypoints_2d has 4 values, not a multiple of 3");
  expect_error(mvfit_keypoints_read_file(buf, 18, &np, &nk, path_of("none.json"), NULL), MVFIT_EIO,
               "cannot open");
  expect_error(mvfit_keypoints_read_file(buf, 18, &np, &nk, NULL, NULL), MVFIT_EINVAL, "path");
}

static void test_read_options(void **state) {
  (void)state;
  mvfit_keypoint_read_options o;
  assert_int_equal(mvfit_keypoint_read_options_init(&o, MVFIT_KEYPOINT_READ_OPTIONS_VERSION), MVFIT_OK);
  assert_int_equal(o.format, MVFIT_KEYPOINTS_AUTO);
  expect_error(mvfit_keypoint_read_options_init(&o, 7), MVFIT_EVERSION, "version 7");
  double buf[18];
  uint32_t np, nk;
  /* K fixed by a layout. */
  mvfit_layout *l = NULL;
  assert_int_equal(mvfit_layout_builtin(&l, "COCO_17"), MVFIT_OK);
  o.layout = l;
  expect_error(mvfit_keypoints_read_file(buf, 18, &np, &nk, path_of("one.json"), &o), MVFIT_ESHAPE,
               "has 3 keypoints, the layout has 17");
  o.num_keypoints = 25;
  expect_error(mvfit_keypoints_read_file(buf, 18, &np, &nk, path_of("one.json"), &o), MVFIT_EINVAL,
               "disagrees with layout 'COCO_17'");
  mvfit_layout_free(l);
  o.layout = NULL;
  o.num_keypoints = 3;
  o.format = MVFIT_KEYPOINTS_EASYMOCAP;
  expect_error(mvfit_keypoints_read_file(buf, 18, &np, &nk, path_of("one.json"), &o), MVFIT_EMISSING,
               "no \"annots\" key");
  o.format = 9;
  expect_error(mvfit_keypoints_read_file(buf, 18, &np, &nk, path_of("one.json"), &o), MVFIT_EINVAL,
               "format 9");
  o.format = MVFIT_KEYPOINTS_AUTO;
  o.version = 0;
  expect_error(mvfit_keypoints_read_file(buf, 18, &np, &nk, path_of("one.json"), &o), MVFIT_EVERSION,
               "version 0");
}

static void test_sequence_generated(void **state) {
  (void)state;
  mvfit_keypoint_sequence *s = NULL;
  assert_int_equal(mvfit_keypoint_sequence_read_root(&s, scratch_dir(), NULL), MVFIT_OK);
  size_t nv = 0, nf = 0;
  uint32_t nk = 0, np = 0;
  assert_int_equal(mvfit_keypoint_sequence_num_views(&nv, s), MVFIT_OK);
  assert_int_equal(mvfit_keypoint_sequence_num_frames(&nf, s), MVFIT_OK);
  assert_int_equal(mvfit_keypoint_sequence_num_keypoints(&nk, s), MVFIT_OK);
  assert_int_equal(nv, 2);
  assert_int_equal(nf, 2);
  assert_int_equal(nk, 3);
  const char *name = NULL;
  assert_int_equal(mvfit_keypoint_sequence_camera_name(&name, s, 1), MVFIT_OK);
  assert_string_equal(name, "b");
  int64_t number = -1;
  assert_int_equal(mvfit_keypoint_sequence_frame_number(&number, s, 1), MVFIT_OK);
  assert_int_equal(number, 1);
  assert_int_equal(mvfit_keypoint_sequence_num_people(&np, s, 0, 1), MVFIT_OK);
  assert_int_equal(np, 0);
  /* Frame 0: view b detected nobody -> zeros; person NULL = people[0]. */
  double fr[18];
  for (int i = 0; i < 18; ++i) fr[i] = -1;
  assert_int_equal(mvfit_keypoint_sequence_frame(fr, 18, s, 0, NULL), MVFIT_OK);
  assert_true(fr[0] == 1 && fr[8] == 1);
  for (int i = 9; i < 18; ++i) assert_true(fr[i] == 0);
  const int32_t pick[2] = {1, -1};
  assert_int_equal(mvfit_keypoint_sequence_frame(fr, 18, s, 1, pick), MVFIT_OK);
  assert_true(fr[0] == 10 && fr[9] == 0 && fr[11] == 0);
  const int32_t bad[2] = {2, 0};
  expect_error(mvfit_keypoint_sequence_frame(fr, 18, s, 1, bad), MVFIT_EINVAL, "person[0] = 2 out of range");
  expect_error(mvfit_keypoint_sequence_frame(fr, 17, s, 1, NULL), MVFIT_EBUFSIZE, "capacity 17 < 18");
  expect_error(mvfit_keypoint_sequence_frame(fr, 18, s, 2, NULL), MVFIT_EINVAL, "frame 2 out of range");
  double one[9];
  assert_int_equal(mvfit_keypoint_sequence_person(one, 9, s, 1, 1, 1), MVFIT_OK);
  assert_true(one[0] == 10);
  expect_error(mvfit_keypoint_sequence_person(one, 9, s, 0, 1, 0), MVFIT_EINVAL, "person 0 out of range");
  expect_error(mvfit_keypoint_sequence_camera_name(&name, s, 2), MVFIT_EINVAL, "view 2 out of range");
  mvfit_keypoint_sequence_free(s);
  mvfit_keypoint_sequence_free(NULL);
  /* Explicit folders; errors. */
  const char *dirs[2] = {path_of("a"), NULL};
  char a[512];
  strcpy(a, dirs[0]);
  dirs[0] = a;
  expect_error(mvfit_keypoint_sequence_read(&s, dirs, 2, NULL), MVFIT_EINVAL, "camera_dirs[1] is NULL");
  assert_null(s);
  assert_int_equal(mvfit_keypoint_sequence_read(&s, dirs, 1, NULL), MVFIT_OK);
  mvfit_keypoint_sequence_free(s);
  expect_error(mvfit_keypoint_sequence_read(&s, dirs, 0, NULL), MVFIT_EINVAL, "num_cameras");
  expect_error(mvfit_keypoint_sequence_read_root(&s, path_of("missing"), NULL), MVFIT_EIO,
               "not a readable folder");
  expect_error(mvfit_keypoint_sequence_num_views(&nv, NULL), MVFIT_EINVAL, "seq");
}

static void test_select_options(void **state) {
  (void)state;
  mvfit_select_options o;
  assert_int_equal(mvfit_select_options_init(&o, MVFIT_SELECT_OPTIONS_VERSION), MVFIT_OK);
  assert_int_equal(o.track, 1);
  assert_true(o.max_error_px == 50.0);
  assert_int_equal(o.triangulation.version, MVFIT_TRIANGULATE_OPTIONS_VERSION);
  expect_error(mvfit_select_options_init(&o, 3), MVFIT_EVERSION, "version 3");
}

/* The Pose2Sim balancing trial end to end through the C API. */
static void test_pose2sim_capi(void **state) {
  (void)state;
  MVFIT_SKIP_WITHOUT_SHARED_DATA("pose2sim-demo/S00_P00_T01_BalancingTrial/pose");
  char root[512], calib[512];
  snprintf(root, sizeof root, "%s/pose2sim-demo/S00_P00_T01_BalancingTrial/pose", MVFIT_SHARED_DATA);
  snprintf(calib, sizeof calib, "%s/pose2sim-demo/calibration/Calib_qualisys.toml", MVFIT_SHARED_DATA);
  mvfit_layout *l = NULL;
  assert_int_equal(mvfit_layout_builtin(&l, "BODY_25B"), MVFIT_OK);
  mvfit_keypoint_read_options ro = MVFIT_KEYPOINT_READ_OPTIONS_INIT;
  ro.layout = l;
  mvfit_keypoint_sequence *s = NULL;
  assert_int_equal(mvfit_keypoint_sequence_read_root(&s, root, &ro), MVFIT_OK);
  mvfit_layout_free(l); /* not retained */
  size_t nv, nf;
  assert_int_equal(mvfit_keypoint_sequence_num_views(&nv, s), MVFIT_OK);
  assert_int_equal(mvfit_keypoint_sequence_num_frames(&nf, s), MVFIT_OK);
  assert_int_equal(nv, 4);
  assert_int_equal(nf, 100);
  mvfit_rig *rig = NULL;
  assert_int_equal(mvfit_rig_load(&rig, calib), MVFIT_OK);
  int32_t person[400];
  double err[100];
  expect_error(mvfit_keypoint_sequence_select_all(person, 399, err, s, rig, NULL), MVFIT_EBUFSIZE,
               "capacity 399 < 400");
  assert_int_equal(mvfit_keypoint_sequence_select_all(person, 400, err, s, rig, NULL), MVFIT_OK);
  double fa[300], fb[300];
  for (size_t f = 0; f < nf; ++f) {
    for (size_t v = 0; v < 4; ++v) assert_true(person[f * 4 + v] >= 0);
    assert_true(err[f] < 30.0);
    /* Per-frame selection agrees with the tracked one, and fills the same buffer. */
    int32_t pf[4];
    double e1;
    assert_int_equal(mvfit_keypoint_sequence_select_frame(fa, 300, pf, &e1, s, f, rig, NULL), MVFIT_OK);
    assert_memory_equal(pf, &person[f * 4], sizeof pf);
    assert_int_equal(mvfit_keypoint_sequence_frame(fb, 300, s, f, &person[f * 4]), MVFIT_OK);
    assert_memory_equal(fa, fb, sizeof fa);
  }
  /* Bad options and a rig that does not match. */
  mvfit_select_options so = MVFIT_SELECT_OPTIONS_INIT;
  so.max_error_px = 0;
  expect_error(mvfit_keypoint_sequence_select_frame(fa, 300, NULL, NULL, s, 0, rig, &so), MVFIT_EINVAL,
               "max_error_px");
  so = (mvfit_select_options)MVFIT_SELECT_OPTIONS_INIT;
  so.triangulation.min_views = 1;
  expect_error(mvfit_keypoint_sequence_select_frame(fa, 300, NULL, NULL, s, 0, rig, &so), MVFIT_EINVAL,
               "min_views");
  mvfit_keypoint_sequence *g = NULL;
  assert_int_equal(mvfit_keypoint_sequence_read_root(&g, scratch_dir(), NULL), MVFIT_OK);
  expect_error(mvfit_keypoint_sequence_select_frame(fa, 300, NULL, NULL, g, 0, rig, NULL), MVFIT_EINVAL,
               "the rig has 4 cameras, the sequence 2 views");
  expect_error(mvfit_keypoint_sequence_select_all(person, 400, NULL, s, NULL, NULL), MVFIT_EINVAL, "rig");
  mvfit_keypoint_sequence_free(g);
  mvfit_rig_free(rig);
  mvfit_keypoint_sequence_free(s);
}

/* An index read in ranges gives the sequence read whole, and a selector fed its
 * own out_track chooses as select_all does, handing over exactly the
 * triangulation mvfit_triangulator_run gives (robust mode on) for its frame. */
static void test_index_and_selector(void **state) {
  (void)state;
  MVFIT_SKIP_WITHOUT_SHARED_DATA("pose2sim-demo/S00_P00_T01_BalancingTrial/pose");
  char root[512], calib[512], dirs[4][600];
  snprintf(root, sizeof root, "%s/pose2sim-demo/S00_P00_T01_BalancingTrial/pose", MVFIT_SHARED_DATA);
  snprintf(calib, sizeof calib, "%s/pose2sim-demo/calibration/Calib_qualisys.toml", MVFIT_SHARED_DATA);
  const char *dp[4];
  for (int v = 0; v < 4; ++v) {
    snprintf(dirs[v], sizeof dirs[v], "%s/cam0%d_json", root, v + 1);
    dp[v] = dirs[v];
  }
  mvfit_keypoint_sequence *s = NULL;
  assert_int_equal(mvfit_keypoint_sequence_read(&s, dp, 4, NULL), MVFIT_OK);
  mvfit_keypoint_index *ix = NULL;
  assert_int_equal(mvfit_keypoint_index_open(&ix, dp, 4, NULL), MVFIT_OK);
  size_t nf = 0;
  assert_int_equal(mvfit_keypoint_index_num_frames(&nf, ix), MVFIT_OK);
  assert_int_equal(nf, 100);
  expect_error(mvfit_keypoint_index_frame_number(&(int64_t){0}, ix, 100), MVFIT_EINVAL, "out of range");
  mvfit_rig *rig = NULL;
  assert_int_equal(mvfit_rig_load(&rig, calib), MVFIT_OK);
  int32_t person[400];
  assert_int_equal(mvfit_keypoint_sequence_select_all(person, 400, NULL, s, rig, NULL), MVFIT_OK);
  mvfit_select_options so = MVFIT_SELECT_OPTIONS_INIT;
  so.triangulation.robust = 1;
  mvfit_person_selector *sel = NULL;
  assert_int_equal(mvfit_person_selector_new(&sel, rig, 25, &so), MVFIT_OK);
  mvfit_triangulator *tri = NULL;
  assert_int_equal(mvfit_triangulator_new(&tri, rig, &so.triangulation), MVFIT_OK);
  double prev[75], track[75], pts[75], ref[75], fa[300], fb[300];
  mvfit_triangulated_info info[25], rinfo[25];
  int have_prev = 0, robust_differs = 0;
  for (size_t first = 0; first < nf; first += 30) { /* ranges of 30, the last of 10 */
    const size_t count = first + 30 <= nf ? 30 : nf - first;
    mvfit_keypoint_sequence *r = NULL;
    assert_int_equal(mvfit_keypoint_index_read(&r, ix, first, count), MVFIT_OK);
    for (size_t i = 0; i < count; ++i) {
      int64_t a = 0, b = 0, c = -1;
      assert_int_equal(mvfit_keypoint_sequence_frame_number(&a, r, i), MVFIT_OK);
      assert_int_equal(mvfit_keypoint_sequence_frame_number(&b, s, first + i), MVFIT_OK);
      assert_int_equal(mvfit_keypoint_index_frame_number(&c, ix, first + i), MVFIT_OK);
      assert_true(a == b && b == c);
      int32_t pf[4];
      double err = 0;
      assert_int_equal(mvfit_person_selector_select(fa, 300, pf, &err, pts, info, track, 25, sel, r, i,
                                                    have_prev ? prev : NULL),
                       MVFIT_OK);
      assert_memory_equal(pf, &person[(first + i) * 4], sizeof pf);
      assert_int_equal(mvfit_keypoint_sequence_frame(fb, 300, s, first + i, pf), MVFIT_OK);
      assert_memory_equal(fa, fb, sizeof fa);
      assert_int_equal(mvfit_triangulator_run(ref, rinfo, 25, tri, fa, 4, 25), MVFIT_OK);
      assert_memory_equal(pts, ref, sizeof pts);
      assert_memory_equal(info, rinfo, sizeof info);
      for (int k = 0; k < 75; ++k) robust_differs |= isfinite(pts[k]) && pts[k] != track[k];
      if (isfinite(err)) memcpy(prev, track, sizeof prev), have_prev = 1;
    }
    mvfit_keypoint_sequence_free(r);
  }
  assert_true(robust_differs); /* the robust mode did drop views: the check above had work to do */
  mvfit_triangulator_free(tri);
  mvfit_person_selector_free(sel);
  mvfit_rig_free(rig);
  mvfit_keypoint_index_free(ix);
  mvfit_keypoint_sequence_free(s);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_read_file),
      cmocka_unit_test(test_read_options),
      cmocka_unit_test(test_sequence_generated),
      cmocka_unit_test(test_select_options),
      cmocka_unit_test(test_pose2sim_capi),
      cmocka_unit_test(test_index_and_selector),
  };
  return mvfit_test_exit(cmocka_run_group_tests(tests, setup, teardown));
}
