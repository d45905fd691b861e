/* Sweep entries of mvfit/offsets.h (the fixture's truth: joints a, b, person
 * "0", frame 0; the map: built-in "shelf"; the offsets: one joint offset). */
#include "sweep/sweep.h"

static void truth_load_options_init(const sweep_fixture *fx) {
  (void)fx;
  mvfit_truth_load_options o;
  EXPECT(mvfit_truth_load_options_init(NULL, MVFIT_TRUTH_LOAD_OPTIONS_VERSION), MVFIT_EINVAL);
  EXPECT(mvfit_truth_load_options_init(&o, 0), MVFIT_EVERSION);
  EXPECT(mvfit_truth_load_options_init(&o, MVFIT_TRUTH_LOAD_OPTIONS_VERSION + 1), MVFIT_EVERSION);
}

static void truth_load(const sweep_fixture *fx) {
  mvfit_truth *t = NULL;
  mvfit_truth_load_options o = MVFIT_TRUTH_LOAD_OPTIONS_INIT;
  const char *p = sweep_path(fx, "truth.json");
  EXPECT(mvfit_truth_load(NULL, p, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_truth_load(&t, NULL, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_truth_load(&t, sweep_path(fx, "none.json"), NULL), MVFIT_EIO);
  o.version = 0;
  EXPECT(mvfit_truth_load(&t, p, &o), MVFIT_EVERSION);
  o = (mvfit_truth_load_options)MVFIT_TRUTH_LOAD_OPTIONS_INIT;
  o.format = 3;
  EXPECT(mvfit_truth_load(&t, p, &o), MVFIT_EINVAL);
  assert_null(t);
}

static void truth_free(const sweep_fixture *fx) {
  (void)fx;
  mvfit_truth_free(NULL);
}

static void truth_num_joints(const sweep_fixture *fx) {
  size_t n = 0;
  EXPECT(mvfit_truth_num_joints(NULL, fx->truth), MVFIT_EINVAL);
  EXPECT(mvfit_truth_num_joints(&n, NULL), MVFIT_EINVAL);
}

static void truth_num_people(const sweep_fixture *fx) {
  size_t n = 0;
  EXPECT(mvfit_truth_num_people(NULL, fx->truth), MVFIT_EINVAL);
  EXPECT(mvfit_truth_num_people(&n, NULL), MVFIT_EINVAL);
}

static void truth_joint_name(const sweep_fixture *fx) {
  const char *s = NULL;
  EXPECT(mvfit_truth_joint_name(NULL, fx->truth, 0), MVFIT_EINVAL);
  EXPECT(mvfit_truth_joint_name(&s, NULL, 0), MVFIT_EINVAL);
  EXPECT(mvfit_truth_joint_name(&s, fx->truth, 2), MVFIT_EINVAL);
}

static void truth_person_id(const sweep_fixture *fx) {
  const char *s = NULL;
  EXPECT(mvfit_truth_person_id(NULL, fx->truth, 0), MVFIT_EINVAL);
  EXPECT(mvfit_truth_person_id(&s, NULL, 0), MVFIT_EINVAL);
  EXPECT(mvfit_truth_person_id(&s, fx->truth, 1), MVFIT_EINVAL);
}

static void truth_frames(const sweep_fixture *fx) {
  int64_t a = 0, b = 0;
  EXPECT(mvfit_truth_frames(&a, &b, NULL, NULL), MVFIT_EINVAL);
  EXPECT_OK(mvfit_truth_frames(NULL, NULL, NULL, fx->truth)); /* any output may be NULL */
}

static void truth_points(const sweep_fixture *fx) {
  double out[6];
  size_t n = 0;
  sweep_fill(out, 6);
  EXPECT(mvfit_truth_points(out, 2, &n, NULL, 0, "0"), MVFIT_EINVAL);
  EXPECT(mvfit_truth_points(out, 2, &n, fx->truth, 0, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_truth_points(NULL, 2, &n, fx->truth, 0, "0"), MVFIT_EINVAL);
  EXPECT(mvfit_truth_points(out, 1, &n, fx->truth, 0, "0"), MVFIT_EBUFSIZE);
  assert_int_equal(n, 2);
  EXPECT(mvfit_truth_points(out, 2, &n, fx->truth, 0, "7"), MVFIT_ENOTFOUND);
  UNTOUCHED(out, 6);
}

static void joint_map_builtin(const sweep_fixture *fx) {
  (void)fx;
  mvfit_joint_map *m = NULL;
  EXPECT(mvfit_joint_map_builtin(NULL, "shelf"), MVFIT_EINVAL);
  EXPECT(mvfit_joint_map_builtin(&m, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_joint_map_builtin(&m, "shelves"), MVFIT_ENOTFOUND);
  assert_null(m);
}

static void joint_map_builtin_name(const sweep_fixture *fx) {
  (void)fx;
  size_t n = 0;
  while (mvfit_joint_map_builtin_name(n)) ++n;
  assert_int_equal(n, 3);
  assert_null(mvfit_joint_map_builtin_name(SIZE_MAX));
}

static void joint_map_load(const sweep_fixture *fx) {
  mvfit_joint_map *m = NULL;
  EXPECT(mvfit_joint_map_load(NULL, sweep_path(fx, "truth.json")), MVFIT_EINVAL);
  EXPECT(mvfit_joint_map_load(&m, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_joint_map_load(&m, sweep_path(fx, "none.json")), MVFIT_EIO);
  EXPECT(mvfit_joint_map_load(&m, sweep_path(fx, "seq/a/a_000000000000_keypoints.json")), MVFIT_EMISSING);
  assert_null(m);
}

static void joint_map_new(const sweep_fixture *fx) {
  (void)fx;
  mvfit_joint_map *m = NULL;
  const char *truth[2] = {"a", "b"}, *pa[2] = {"joint:pelvis", "joint:left_hip"}, *bad[2] = {"joint:pelvis", NULL};
  const char *unknown[2] = {"joint:pelvis", "joint:tail"};
  EXPECT(mvfit_joint_map_new(NULL, NULL, truth, pa, NULL, 2), MVFIT_EINVAL);
  EXPECT(mvfit_joint_map_new(&m, NULL, NULL, pa, NULL, 2), MVFIT_EINVAL);
  EXPECT(mvfit_joint_map_new(&m, NULL, truth, NULL, NULL, 2), MVFIT_EINVAL);
  EXPECT(mvfit_joint_map_new(&m, NULL, truth, pa, NULL, 0), MVFIT_EINVAL);
  EXPECT(mvfit_joint_map_new(&m, NULL, truth, bad, NULL, 2), MVFIT_EINVAL);
  EXPECT(mvfit_joint_map_new(&m, NULL, truth, unknown, NULL, 2), MVFIT_ENOTFOUND);
  truth[1] = "a";
  EXPECT(mvfit_joint_map_new(&m, NULL, truth, pa, NULL, 2), MVFIT_EINVAL); /* a joint mapped twice */
  truth[1] = NULL;
  EXPECT(mvfit_joint_map_new(&m, NULL, truth, pa, NULL, 2), MVFIT_EINVAL);
  assert_null(m);
}

static void joint_map_free(const sweep_fixture *fx) {
  (void)fx;
  mvfit_joint_map_free(NULL);
}

static void joint_map_num_entries(const sweep_fixture *fx) {
  size_t n = 0;
  EXPECT(mvfit_joint_map_num_entries(NULL, fx->map), MVFIT_EINVAL);
  EXPECT(mvfit_joint_map_num_entries(&n, NULL), MVFIT_EINVAL);
}

static void joint_map_truth_name(const sweep_fixture *fx) {
  const char *s = NULL;
  EXPECT(mvfit_joint_map_truth_name(NULL, fx->map, 0), MVFIT_EINVAL);
  EXPECT(mvfit_joint_map_truth_name(&s, NULL, 0), MVFIT_EINVAL);
  EXPECT(mvfit_joint_map_truth_name(&s, fx->map, 15), MVFIT_EINVAL);
}

static void joint_map_points(const sweep_fixture *fx) {
  double out[45], pts[72];
  size_t n = 0;
  memcpy(pts, fx->joints, sizeof pts);
  sweep_fill(out, 45);
  EXPECT(mvfit_joint_map_points(out, 15, &n, NULL, NULL, pts, 24), MVFIT_EINVAL);
  EXPECT(mvfit_joint_map_points(NULL, 15, &n, fx->map, NULL, pts, 24), MVFIT_EINVAL);
  EXPECT(mvfit_joint_map_points(out, 15, &n, fx->map, NULL, NULL, 24), MVFIT_EINVAL);
  EXPECT(mvfit_joint_map_points(out, 15, &n, fx->map, NULL, pts, 23), MVFIT_EINVAL);
  EXPECT(mvfit_joint_map_points(out, 15, &n, fx->map, fx->layout, pts, 24), MVFIT_EINVAL); /* 24 != 24 + 25 */
  EXPECT(mvfit_joint_map_points(out, 14, &n, fx->map, NULL, pts, 24), MVFIT_EBUFSIZE);
  assert_int_equal(n, 15);
  UNTOUCHED(out, 45);
  pts[0] = NAN; /* a point the fit does not have: a NaN row, not an error */
  EXPECT_OK(mvfit_joint_map_points(out, 15, &n, fx->map, NULL, pts, 24));
}

static void offsets_learn_options_init(const sweep_fixture *fx) {
  (void)fx;
  mvfit_offsets_learn_options o;
  EXPECT(mvfit_offsets_learn_options_init(NULL, MVFIT_OFFSETS_LEARN_OPTIONS_VERSION), MVFIT_EINVAL);
  EXPECT(mvfit_offsets_learn_options_init(&o, 0), MVFIT_EVERSION);
  EXPECT(mvfit_offsets_learn_options_init(&o, MVFIT_OFFSETS_LEARN_OPTIONS_VERSION + 1), MVFIT_EVERSION);
}

static void offset_samples_init(const sweep_fixture *fx) {
  (void)fx;
  mvfit_offset_samples s;
  EXPECT(mvfit_offset_samples_init(NULL, MVFIT_OFFSET_SAMPLES_VERSION), MVFIT_EINVAL);
  EXPECT(mvfit_offset_samples_init(&s, 0), MVFIT_EVERSION);
  EXPECT(mvfit_offset_samples_init(&s, MVFIT_OFFSET_SAMPLES_VERSION + 1), MVFIT_EVERSION);
}

static void offsets_learn(const sweep_fixture *fx) {
  mvfit_offsets *o = NULL;
  mvfit_joint_map *map = NULL;
  const char *truth_names[1] = {"hip"}, *pa[1] = {"joint:left_hip"};
  assert_int_equal(mvfit_joint_map_new(&map, NULL, truth_names, pa, NULL, 1), MVFIT_OK);
  double pose[72] = {0}, pts[72], truth[3] = {0.1, 0.2, 0.3};
  memcpy(pts, fx->joints, sizeof pts);
  mvfit_offset_samples s = MVFIT_OFFSET_SAMPLES_INIT;
  s.num_frames = 1;
  s.num_points = 24;
  s.poses = pose;
  s.points = pts;
  s.num_truth_joints = 1;
  s.truth_joint_names = truth_names;
  s.truth = truth;
  mvfit_offsets_learn_options lo = MVFIT_OFFSETS_LEARN_OPTIONS_INIT;
  EXPECT_OK(mvfit_offsets_learn(&o, fx->model, NULL, map, &s, &lo)); /* the base case */
  mvfit_offsets_free(o);
  o = NULL;
  EXPECT(mvfit_offsets_learn(NULL, fx->model, NULL, map, &s, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_offsets_learn(&o, NULL, NULL, map, &s, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_offsets_learn(&o, fx->model, NULL, NULL, &s, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_offsets_learn(&o, fx->model, NULL, map, NULL, NULL), MVFIT_EINVAL);
  s.num_points = 25;
  EXPECT(mvfit_offsets_learn(&o, fx->model, NULL, map, &s, NULL), MVFIT_EINVAL);
  s.num_points = 24;
  s.version = 0;
  EXPECT(mvfit_offsets_learn(&o, fx->model, NULL, map, &s, NULL), MVFIT_EVERSION);
  s.version = MVFIT_OFFSET_SAMPLES_VERSION;
  lo.version = 0;
  EXPECT(mvfit_offsets_learn(&o, fx->model, NULL, map, &s, &lo), MVFIT_EVERSION);
  s.poses = NULL;
  EXPECT(mvfit_offsets_learn(&o, fx->model, NULL, map, &s, NULL), MVFIT_EINVAL);
  s.poses = pose;
  pose[5] = NAN;
  EXPECT(mvfit_offsets_learn(&o, fx->model, NULL, map, &s, NULL), MVFIT_ENONFINITE);
  pose[5] = 0;
  pts[3] = INFINITY;
  EXPECT(mvfit_offsets_learn(&o, fx->model, NULL, map, &s, NULL), MVFIT_ENONFINITE);
  pts[3] = NAN; /* the fitted point missing in the only frame: nothing paired */
  EXPECT(mvfit_offsets_learn(&o, fx->model, NULL, map, &s, NULL), MVFIT_ENODATA);
  pts[3] = fx->joints[3];
  truth[1] = -INFINITY;
  EXPECT(mvfit_offsets_learn(&o, fx->model, NULL, map, &s, NULL), MVFIT_ENONFINITE);
  truth[1] = 0.2;
  truth_names[0] = "knee";
  EXPECT(mvfit_offsets_learn(&o, fx->model, NULL, map, &s, NULL), MVFIT_ENOTFOUND);
  assert_null(o);
  mvfit_joint_map_free(map);
}

static void offsets_load(const sweep_fixture *fx) {
  mvfit_offsets *o = NULL;
  EXPECT(mvfit_offsets_load(NULL, sweep_path(fx, "offsets.json")), MVFIT_EINVAL);
  EXPECT(mvfit_offsets_load(&o, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_offsets_load(&o, sweep_path(fx, "none.json")), MVFIT_EIO);
  EXPECT(mvfit_offsets_load(&o, sweep_path(fx, "truth.json")), MVFIT_EMISSING); /* no "format" */
  assert_null(o);
}

static void offsets_save(const sweep_fixture *fx) {
  EXPECT(mvfit_offsets_save(NULL, sweep_path(fx, "o.json")), MVFIT_EINVAL);
  EXPECT(mvfit_offsets_save(fx->offsets, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_offsets_save(fx->offsets, sweep_path(fx, "no/dir/o.json")), MVFIT_EIO);
}

static void offsets_free(const sweep_fixture *fx) {
  (void)fx;
  mvfit_offsets_free(NULL);
}

static void offsets_count(const sweep_fixture *fx) {
  size_t n = 0;
  EXPECT(mvfit_offsets_count(NULL, fx->offsets), MVFIT_EINVAL);
  EXPECT(mvfit_offsets_count(&n, NULL), MVFIT_EINVAL);
}

static void offsets_layout_name(const sweep_fixture *fx) {
  const char *s = NULL;
  EXPECT(mvfit_offsets_layout_name(NULL, fx->offsets), MVFIT_EINVAL);
  EXPECT(mvfit_offsets_layout_name(&s, NULL), MVFIT_EINVAL);
}

static void offsets_get(const sweep_fixture *fx) {
  mvfit_offset_info info;
  memset(&info, 0, sizeof info);
  info.version = MVFIT_OFFSET_INFO_VERSION;
  EXPECT(mvfit_offsets_get(NULL, fx->offsets, 0), MVFIT_EINVAL);
  EXPECT(mvfit_offsets_get(&info, NULL, 0), MVFIT_EINVAL);
  EXPECT(mvfit_offsets_get(&info, fx->offsets, 1), MVFIT_EINVAL);
  info.version = 0;
  EXPECT(mvfit_offsets_get(&info, fx->offsets, 0), MVFIT_EVERSION);
}

static void offsets_apply(const sweep_fixture *fx) {
  double out[72], pose[72] = {0}, pts[72];
  size_t n = 0;
  memcpy(pts, fx->joints, sizeof pts);
  sweep_fill(out, 72);
  EXPECT(mvfit_offsets_apply(NULL, 24, &n, fx->offsets, fx->model, NULL, pose, pts, 24), MVFIT_EINVAL);
  EXPECT(mvfit_offsets_apply(out, 24, &n, NULL, fx->model, NULL, pose, pts, 24), MVFIT_EINVAL);
  EXPECT(mvfit_offsets_apply(out, 24, &n, fx->offsets, NULL, NULL, pose, pts, 24), MVFIT_EINVAL);
  EXPECT(mvfit_offsets_apply(out, 24, &n, fx->offsets, fx->model, NULL, NULL, pts, 24), MVFIT_EINVAL);
  EXPECT(mvfit_offsets_apply(out, 24, &n, fx->offsets, fx->model, NULL, pose, NULL, 24), MVFIT_EINVAL);
  EXPECT(mvfit_offsets_apply(out, 24, &n, fx->offsets, fx->model, NULL, pose, pts, 23), MVFIT_EINVAL);
  EXPECT(mvfit_offsets_apply(out, 23, &n, fx->offsets, fx->model, NULL, pose, pts, 24), MVFIT_EBUFSIZE);
  assert_int_equal(n, 24);
  pose[9] = NAN;
  EXPECT(mvfit_offsets_apply(out, 24, &n, fx->offsets, fx->model, NULL, pose, pts, 24), MVFIT_ENONFINITE);
  UNTOUCHED(out, 72);
}

static void offsets_apply_result(const sweep_fixture *fx) {
  double out[72];
  size_t n = 0;
  sweep_fill(out, 72);
  EXPECT(mvfit_offsets_apply_result(NULL, 24, &n, fx->offsets, fx->result, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_offsets_apply_result(out, 24, &n, NULL, fx->result, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_offsets_apply_result(out, 24, &n, fx->offsets, NULL, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_offsets_apply_result(out, 23, &n, fx->offsets, fx->result, NULL), MVFIT_EBUFSIZE);
  EXPECT(mvfit_offsets_apply_result(out, 49, &n, fx->offsets, fx->result, fx->layout), MVFIT_ESHAPE);
  UNTOUCHED(out, 72);
}

const sweep_entry sweep_offsets[] = {
    {"mvfit_truth_load_options_init", truth_load_options_init},
    {"mvfit_truth_load", truth_load},
    {"mvfit_truth_free", truth_free},
    {"mvfit_truth_num_joints", truth_num_joints},
    {"mvfit_truth_num_people", truth_num_people},
    {"mvfit_truth_joint_name", truth_joint_name},
    {"mvfit_truth_person_id", truth_person_id},
    {"mvfit_truth_frames", truth_frames},
    {"mvfit_truth_points", truth_points},
    {"mvfit_joint_map_builtin", joint_map_builtin},
    {"mvfit_joint_map_builtin_name", joint_map_builtin_name},
    {"mvfit_joint_map_load", joint_map_load},
    {"mvfit_joint_map_new", joint_map_new},
    {"mvfit_joint_map_free", joint_map_free},
    {"mvfit_joint_map_num_entries", joint_map_num_entries},
    {"mvfit_joint_map_truth_name", joint_map_truth_name},
    {"mvfit_joint_map_points", joint_map_points},
    {"mvfit_offsets_learn_options_init", offsets_learn_options_init},
    {"mvfit_offset_samples_init", offset_samples_init},
    {"mvfit_offsets_learn", offsets_learn},
    {"mvfit_offsets_load", offsets_load},
    {"mvfit_offsets_save", offsets_save},
    {"mvfit_offsets_free", offsets_free},
    {"mvfit_offsets_count", offsets_count},
    {"mvfit_offsets_layout_name", offsets_layout_name},
    {"mvfit_offsets_get", offsets_get},
    {"mvfit_offsets_apply", offsets_apply},
    {"mvfit_offsets_apply_result", offsets_apply_result},
    {NULL, NULL},
};
