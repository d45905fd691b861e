/* Layouts through the public C API: built-ins, custom layouts, and every
 * invalid description with its exact code and message. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <math.h>
#include <string.h>
#include <cmocka.h>

#include <mvfit/mvfit.h>

#include "common/capi_test.h"


static void test_builtin_via_capi(void **state) {
  (void)state;
  const char *names[4] = {"BODY_25", "BODY_25B", "COCO_17", "HALPE_26"};
  const uint32_t sizes[4] = {25, 25, 17, 26};
  for (uint32_t i = 0; i < 4; ++i) {
    assert_string_equal(mvfit_layout_builtin_name(i), names[i]);
    mvfit_layout *l = NULL;
    assert_int_equal(mvfit_layout_builtin(&l, names[i]), MVFIT_OK);
    assert_string_equal(mvfit_layout_name(l), names[i]);
    uint32_t k = 0, ne = 0, count = 0;
    assert_int_equal(mvfit_layout_num_keypoints(&k, l), MVFIT_OK);
    assert_int_equal(k, sizes[i]);
    assert_int_equal(mvfit_layout_num_edges(&ne, l), MVFIT_OK);
    assert_int_equal(ne, k - 1);
    int32_t edges[64];
    /* Too small a buffer is an error that still reports the count. */
    expect_error(mvfit_layout_edges(edges, ne - 1, &count, l), MVFIT_EBUFSIZE, "edges");
    assert_int_equal(count, ne);
    assert_int_equal(mvfit_layout_edges(edges, 32, &count, l), MVFIT_OK);
    for (uint32_t e = 0; e < 2 * ne; ++e) assert_true(edges[e] >= 0 && (uint32_t)edges[e] < k);
    for (uint32_t j = 0; j < k; ++j) {
      const char *n = NULL;
      uint32_t back = 99;
      assert_int_equal(mvfit_layout_keypoint_name(&n, l, j), MVFIT_OK);
      assert_int_equal(mvfit_layout_find_keypoint(&back, l, n), MVFIT_OK);
      assert_int_equal(back, j);
    }
    expect_error(mvfit_layout_keypoint_name(&names[0], l, k), MVFIT_EINVAL, "out of range");
    mvfit_layout_free(l);
  }
  /* The whole-body layouts follow (test_layout_whole checks their tables). */
  const char *whole[3] = {"BODY_25_HANDS_FACE", "COCO_WHOLEBODY_133", "HALPE_136"};
  const uint32_t whole_k[3] = {137, 133, 136};
  for (uint32_t i = 0; i < 3; ++i) {
    assert_string_equal(mvfit_layout_builtin_name(4 + i), whole[i]);
    mvfit_layout *l = NULL;
    uint32_t k = 0;
    assert_int_equal(mvfit_layout_builtin(&l, whole[i]), MVFIT_OK);
    assert_int_equal(mvfit_layout_num_keypoints(&k, l), MVFIT_OK);
    assert_int_equal(k, whole_k[i]);
    int32_t parts[137];
    size_t np = 0, counts[4] = {0, 0, 0, 0};
    assert_int_equal(mvfit_layout_parts(NULL, 0, &np, l), MVFIT_OK);
    assert_int_equal(np, k);
    assert_int_equal(mvfit_layout_parts(parts, 137, &np, l), MVFIT_OK);
    for (uint32_t j = 0; j < k; ++j) ++counts[parts[j]];
    assert_true(counts[MVFIT_PART_LEFT_HAND] == 21 && counts[MVFIT_PART_RIGHT_HAND] == 21);
    assert_true(counts[MVFIT_PART_FACE] == (i == 0 ? 70u : 68u));
    assert_int_equal(parts[0], MVFIT_PART_BODY);
    mvfit_layout_free(l);
  }
  assert_null(mvfit_layout_builtin_name(7));
}

static void test_builtin_lookup(void **state) {
  (void)state;
  mvfit_layout *l = NULL;
  assert_int_equal(mvfit_layout_builtin(&l, "body_25b"), MVFIT_OK);
  const char *n = NULL;
  assert_int_equal(mvfit_layout_keypoint_name(&n, l, 18), MVFIT_OK);
  assert_string_equal(n, "HeadTop");
  mvfit_attach_term t[4];
  uint32_t nt = 0;
  assert_int_equal(mvfit_layout_attachment(t, 4, &nt, l, 18), MVFIT_OK);
  assert_int_equal(nt, 1);
  assert_int_equal(t[0].joint, -1);
  assert_string_equal(t[0].landmark, "head_top");
  /* Upper neck is a blend of SMPL neck (12) and head (15). */
  assert_int_equal(mvfit_layout_attachment(t, 4, &nt, l, 17), MVFIT_OK);
  assert_int_equal(nt, 2);
  assert_int_equal(t[0].joint + t[1].joint, 27);
  expect_error(mvfit_layout_attachment(t, 1, &nt, l, 17), MVFIT_EBUFSIZE, "terms");
  double w = 0;
  assert_int_equal(mvfit_layout_weight(&w, l, 11), MVFIT_OK); /* LHip: full weight with its offset */
  assert_true(w == 1.0);
  assert_int_equal(mvfit_layout_weight(&w, l, 17), MVFIT_OK); /* UpperNeck: reduced */
  assert_true(w == 0.7);
  uint32_t idx;
  expect_error(mvfit_layout_find_keypoint(&idx, l, "Neck"), MVFIT_ENOTFOUND, "Neck");
  mvfit_layout_free(l);

  l = (mvfit_layout *)&idx; /* must be reset on failure */
  expect_error(mvfit_layout_builtin(&l, "BODY_135"), MVFIT_ENOTFOUND, "BODY_25, BODY_25B, COCO_17, HALPE_26");
  assert_null(l);
  expect_error(mvfit_layout_builtin(NULL, "BODY_25"), MVFIT_EINVAL, "out");
  expect_error(mvfit_layout_builtin(&l, NULL), MVFIT_EINVAL, "name");
  expect_error(mvfit_layout_num_keypoints(&idx, NULL), MVFIT_EINVAL, "layout");
  mvfit_layout_free(NULL);
  assert_null(mvfit_layout_name(NULL));
}

/* A valid 4-keypoint custom layout: pelvis -> knee -> toe (landmark), plus a
 * blend. The fixtures below each break one rule. */
typedef struct {
  const char *names[4];
  double weights[4];
  uint32_t counts[4];
  mvfit_attach_term terms[5];
  int32_t edges[6];
  mvfit_layout_desc desc;
} custom;

static void make_custom(custom *c) {
  memset(c, 0, sizeof *c);
  c->names[0] = "pelvis"; c->names[1] = "knee"; c->names[2] = "toe"; c->names[3] = "mid";
  for (int i = 0; i < 4; ++i) c->weights[i] = 1.0;
  c->weights[3] = 0.5;
  c->counts[0] = 1; c->counts[1] = 1; c->counts[2] = 1; c->counts[3] = 2;
  c->terms[0].joint = 0; c->terms[0].coef = 1;
  c->terms[1].joint = 4; c->terms[1].coef = 1;
  c->terms[2].joint = -1; c->terms[2].landmark = "left_big_toe"; c->terms[2].coef = 1;
  c->terms[3].joint = 1; c->terms[3].coef = 0.5;
  c->terms[4].joint = 2; c->terms[4].coef = 0.5;
  int32_t e[6] = {0, 1, 1, 2, 0, 3};
  memcpy(c->edges, e, sizeof e);
  assert_int_equal(mvfit_layout_desc_init(&c->desc, MVFIT_LAYOUT_DESC_VERSION), MVFIT_OK);
  c->desc.num_keypoints = 4;
  c->desc.name = "legs";
  c->desc.keypoint_names = c->names;
  c->desc.weights = c->weights;
  c->desc.term_counts = c->counts;
  c->desc.terms = c->terms;
  c->desc.num_edges = 3;
  c->desc.edges = c->edges;
}

static void expect_custom_error(custom *c, int code, const char *needle) {
  mvfit_layout *l = NULL;
  expect_error(mvfit_layout_new_custom(&l, &c->desc), code, needle);
  assert_null(l);
}

static void test_custom_valid(void **state) {
  (void)state;
  custom c;
  make_custom(&c);
  mvfit_layout *l = NULL;
  assert_int_equal(mvfit_layout_new_custom(&l, &c.desc), MVFIT_OK);
  /* The library copied everything: clobber the caller's arrays. */
  c.names[2] = "clobbered";
  c.terms[2].landmark = "clobbered";
  c.edges[3] = 0;
  assert_string_equal(mvfit_layout_name(l), "legs");
  const char *n;
  assert_int_equal(mvfit_layout_keypoint_name(&n, l, 2), MVFIT_OK);
  assert_string_equal(n, "toe");
  mvfit_attach_term t[2];
  uint32_t nt;
  assert_int_equal(mvfit_layout_attachment(t, 2, &nt, l, 2), MVFIT_OK);
  assert_string_equal(t[0].landmark, "left_big_toe");
  assert_int_equal(mvfit_layout_attachment(t, 2, &nt, l, 3), MVFIT_OK);
  assert_int_equal(nt, 2);
  assert_true(t[0].coef == 0.5 && t[1].joint == 2);
  int32_t e[6];
  uint32_t ne;
  assert_int_equal(mvfit_layout_edges(e, 3, &ne, l), MVFIT_OK);
  assert_int_equal(e[3], 2);
  double w;
  assert_int_equal(mvfit_layout_weight(&w, l, 3), MVFIT_OK);
  assert_true(w == 0.5);
  mvfit_layout_free(l);
  /* NULL weights = all 1, NULL name = "custom", no edges. */
  make_custom(&c);
  c.desc.weights = NULL;
  c.desc.name = NULL;
  c.desc.num_edges = 0;
  c.desc.edges = NULL;
  assert_int_equal(mvfit_layout_new_custom(&l, &c.desc), MVFIT_OK);
  assert_string_equal(mvfit_layout_name(l), "custom");
  assert_int_equal(mvfit_layout_weight(&w, l, 0), MVFIT_OK);
  assert_true(w == 1.0);
  mvfit_layout_free(l);
}

static void test_custom_edge_out_of_range(void **state) {
  (void)state;
  custom c;
  make_custom(&c);
  c.edges[5] = 4;
  expect_custom_error(&c, MVFIT_EINVAL, "edge 2 (0 -> 4): keypoint index outside 0..3");
  make_custom(&c);
  c.edges[0] = -1;
  expect_custom_error(&c, MVFIT_EINVAL, "edge 0 (-1 -> 1)");
}

static void test_custom_cycle(void **state) {
  (void)state;
  custom c;
  make_custom(&c);
  /* 0 -> 1 -> 2 -> 0 */
  c.edges[4] = 2; c.edges[5] = 0;
  expect_custom_error(&c, MVFIT_ETREE, "cycle");
}

static void test_custom_two_parents(void **state) {
  (void)state;
  custom c;
  make_custom(&c);
  c.edges[4] = 3; c.edges[5] = 2; /* 2 already has parent 1 */
  expect_custom_error(&c, MVFIT_ETREE, "keypoint 2 'toe' already has parent 1");
  make_custom(&c);
  c.edges[4] = 0; c.edges[5] = 1; /* duplicate edge */
  expect_custom_error(&c, MVFIT_ETREE, "already has parent 0");
}

static void test_custom_self_edge(void **state) {
  (void)state;
  custom c;
  make_custom(&c);
  c.edges[4] = 3; c.edges[5] = 3;
  expect_custom_error(&c, MVFIT_EINVAL, "joins a keypoint to itself");
}

static void test_custom_unknown_joint(void **state) {
  (void)state;
  custom c;
  make_custom(&c);
  c.terms[1].joint = 1024;
  expect_custom_error(&c, MVFIT_EINVAL, "keypoint 1 'knee' term 0: joint index 1024 outside 0..1023");
  make_custom(&c);
  c.terms[1].joint = -7;
  expect_custom_error(&c, MVFIT_EINVAL, "joint index -7 is negative");
  /* A joint the layout names but the model lacks (SMPL-X's jaw on a 24-joint
   * body) is an error when the layout meets the model, not before. */
  make_custom(&c);
  c.terms[1].joint = 24;
  mvfit_layout *l = NULL;
  mvfit_model *m = NULL;
  assert_int_equal(mvfit_layout_new_custom(&l, &c.desc), MVFIT_OK);
  assert_int_equal(mvfit_model_new_default(&m), MVFIT_OK);
  double kp[12];
  size_t n = 0;
  expect_error(mvfit_layout_keypoints(kp, 4, &n, l, m, NULL, 0, NULL, NULL), MVFIT_EINVAL,
               "keypoint 1 'knee' names joint 24 but model 'makehuman' has 24 joints (0..23)");
  mvfit_model_free(m);
  mvfit_layout_free(l);
}

static void test_custom_bad_terms(void **state) {
  (void)state;
  custom c;
  make_custom(&c);
  c.terms[2].landmark = NULL; /* joint -1 and no landmark */
  expect_custom_error(&c, MVFIT_EINVAL, "keypoint 2 'toe' term 0: neither a joint nor a landmark");
  make_custom(&c);
  c.terms[0].landmark = "nose"; /* both */
  expect_custom_error(&c, MVFIT_EINVAL, "both a joint and a landmark");
  make_custom(&c);
  c.terms[4].coef = 0.6;
  expect_custom_error(&c, MVFIT_EINVAL, "keypoint 3 'mid': blend coefficients sum to 1.1");
  make_custom(&c);
  c.counts[1] = 0;
  expect_custom_error(&c, MVFIT_EINVAL, "keypoint 1 'knee': no attachment term");
}

static void test_custom_bad_names_weights(void **state) {
  (void)state;
  custom c;
  make_custom(&c);
  c.names[3] = "knee";
  expect_custom_error(&c, MVFIT_EINVAL, "keypoint 3 'knee': duplicate keypoint name");
  make_custom(&c);
  c.names[1] = "";
  expect_custom_error(&c, MVFIT_EINVAL, "keypoint 1 has an empty name");
  make_custom(&c);
  c.names[1] = NULL;
  expect_custom_error(&c, MVFIT_EINVAL, "keypoint 1: name is NULL");
  make_custom(&c);
  c.weights[2] = -1;
  expect_custom_error(&c, MVFIT_EINVAL, "keypoint 2 'toe': weight must be finite and >= 0");
}

static void test_custom_bad_desc(void **state) {
  (void)state;
  custom c;
  make_custom(&c);
  c.desc.version = 99;
  expect_custom_error(&c, MVFIT_EVERSION, "version 99");
  make_custom(&c);
  c.desc.num_keypoints = 0;
  expect_custom_error(&c, MVFIT_EINVAL, "num_keypoints must be > 0");
  make_custom(&c);
  c.desc.edges = NULL;
  expect_custom_error(&c, MVFIT_EINVAL, "edges must not be NULL");
  make_custom(&c);
  c.desc.terms = NULL;
  expect_custom_error(&c, MVFIT_EINVAL, "terms");
  mvfit_layout *l;
  expect_error(mvfit_layout_new_custom(&l, NULL), MVFIT_EINVAL, "desc");
  mvfit_layout_desc d;
  expect_error(mvfit_layout_desc_init(&d, 3), MVFIT_EVERSION, "version 3");
  expect_error(mvfit_layout_desc_init(NULL, 1), MVFIT_EINVAL, "desc");
  make_custom(&c);
  c.desc.version = 0;
  expect_custom_error(&c, MVFIT_EVERSION, "version 0");
}

/* The custom layout with offsets: the knee 4 cm in front of the joint in the
 * frame of its parent, the left hip (joint 1); the blend's two hips 5 cm up in
 * their own frames. */
static void set_offsets(custom *c, mvfit_attach_offset off[5]) {
  memset(off, 0, 5 * sizeof *off);
  for (int t = 0; t < 5; ++t) off[t].frame_joint = -1;
  off[1].frame_joint = 1;
  off[1].offset[2] = 0.04;
  off[3].offset[1] = 0.05;
  off[4].offset[1] = 0.05;
  c->desc.term_offsets = off;
}

static void test_custom_offsets(void **state) {
  (void)state;
  custom c;
  mvfit_attach_offset off[5];
  make_custom(&c);
  set_offsets(&c, off);
  mvfit_layout *l = NULL;
  assert_int_equal(mvfit_layout_new_custom(&l, &c.desc), MVFIT_OK);
  off[1].offset[2] = 99; /* copied */
  size_t n = 0;
  assert_int_equal(mvfit_layout_attachment_offsets(NULL, 0, &n, l, 3), MVFIT_OK); /* count query */
  assert_int_equal(n, 2);
  mvfit_attach_offset got[2];
  n = 7;
  expect_error(mvfit_layout_attachment_offsets(got, 1, &n, l, 3), MVFIT_EBUFSIZE, "terms");
  assert_int_equal(n, 2);
  assert_int_equal(mvfit_layout_attachment_offsets(got, 2, NULL, l, 3), MVFIT_OK);
  assert_true(got[0].frame_joint == -1 && got[0].offset[1] == 0.05 && got[1].offset[1] == 0.05);
  assert_int_equal(mvfit_layout_attachment_offsets(got, 2, &n, l, 1), MVFIT_OK);
  assert_true(n == 1 && got[0].frame_joint == 1 && got[0].offset[2] == 0.04 && got[0].offset[0] == 0);
  assert_int_equal(mvfit_layout_attachment_offsets(got, 2, &n, l, 2), MVFIT_OK); /* landmark: none */
  assert_true(got[0].frame_joint == -1 && got[0].offset[0] == 0 && got[0].offset[1] == 0 && got[0].offset[2] == 0);
  expect_error(mvfit_layout_attachment_offsets(got, 2, &n, l, 4), MVFIT_EINVAL, "out of range");
  expect_error(mvfit_layout_attachment_offsets(NULL, 0, NULL, l, 0), MVFIT_EINVAL, "out_count");
  expect_error(mvfit_layout_attachment_offsets(got, 2, &n, NULL, 0), MVFIT_EINVAL, "layout");

  /* Where the points are: mvfit_layout_keypoints against the model's joints. */
  mvfit_model *m = NULL;
  assert_int_equal(mvfit_model_new_default(&m), MVFIT_OK);
  double pose[72] = {0}, trans[3] = {0.1, -0.2, 0.3}, j[72], kp[12];
  pose[3] = 1.5707963267948966; /* left hip flexed 90 degrees about x: z -> -y */
  assert_int_equal(mvfit_model_forward(m, NULL, 0, pose, trans, NULL, 0, j, 72), MVFIT_OK);
  assert_int_equal(mvfit_layout_keypoints(NULL, 0, &n, l, NULL, NULL, 0, NULL, NULL), MVFIT_OK);
  assert_int_equal(n, 4);
  assert_int_equal(mvfit_layout_keypoints(kp, 4, &n, l, m, NULL, 0, pose, trans), MVFIT_OK);
  for (int c2 = 0; c2 < 3; ++c2) assert_true(fabs(kp[c2] - j[c2]) < 1e-12); /* pelvis */
  /* Knee + R_x(90) (0, 0, 0.04) = knee + (0, -0.04, 0). */
  assert_true(fabs(kp[3] - j[12]) < 1e-12 && fabs(kp[4] - (j[13] - 0.04)) < 1e-12 && fabs(kp[5] - j[14]) < 1e-12);
  /* The left hip's 5 cm turns with its flexed frame (to +z), the right one's does not. */
  assert_true(fabs(kp[9] - 0.5 * (j[3] + j[6])) < 1e-12);
  assert_true(fabs(kp[10] - (0.5 * (j[4] + j[7]) + 0.025)) < 1e-12);
  assert_true(fabs(kp[11] - (0.5 * (j[5] + j[8]) + 0.025)) < 1e-12);
  expect_error(mvfit_layout_keypoints(kp, 3, &n, l, m, NULL, 0, pose, trans), MVFIT_EBUFSIZE, "capacity");
  pose[5] = NAN;
  expect_error(mvfit_layout_keypoints(kp, 4, &n, l, m, NULL, 0, pose, trans), MVFIT_ENONFINITE, "pose");
  expect_error(mvfit_layout_keypoints(kp, 4, &n, l, NULL, NULL, 0, NULL, NULL), MVFIT_EINVAL, "model");
  expect_error(mvfit_layout_keypoints(kp, 4, &n, l, m, NULL, 3, NULL, NULL), MVFIT_EINVAL, "betas");
  mvfit_model_free(m);
  mvfit_layout_free(l);

  /* A version-1 description ends before term_offsets: never read. */
  make_custom(&c);
  set_offsets(&c, off);
  off[1].offset[0] = NAN;
  c.desc.version = 1;
  assert_int_equal(mvfit_layout_new_custom(&l, &c.desc), MVFIT_OK);
  assert_int_equal(mvfit_layout_attachment_offsets(got, 2, &n, l, 1), MVFIT_OK);
  assert_true(got[0].offset[0] == 0 && got[0].offset[2] == 0 && got[0].frame_joint == -1);
  mvfit_layout_free(l);
  mvfit_layout_desc d1;
  memset(&d1, 0x5a, sizeof d1);
  assert_int_equal(mvfit_layout_desc_init(&d1, 1), MVFIT_OK);
  assert_true(d1.version == 1 && d1.terms == NULL && d1.num_edges == 0);
}

static void test_custom_bad_offsets(void **state) {
  (void)state;
  custom c;
  mvfit_attach_offset off[5];
  make_custom(&c);
  set_offsets(&c, off);
  off[1].offset[0] = NAN;
  expect_custom_error(&c, MVFIT_EINVAL, "keypoint 1 'knee' term 0: offset is not finite");
  make_custom(&c);
  set_offsets(&c, off);
  off[2].offset[0] = 0.01;
  expect_custom_error(&c, MVFIT_EINVAL, "keypoint 2 'toe' term 0: a landmark term cannot carry an offset");
  make_custom(&c);
  set_offsets(&c, off);
  off[1].frame_joint = 1024;
  expect_custom_error(&c, MVFIT_EINVAL, "offset frame joint 1024 outside 0..1023");
  make_custom(&c);
  set_offsets(&c, off);
  off[1].frame_joint = -2;
  expect_custom_error(&c, MVFIT_EINVAL, "offset frame joint -2");
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_builtin_via_capi),
      cmocka_unit_test(test_builtin_lookup),
      cmocka_unit_test(test_custom_valid),
      cmocka_unit_test(test_custom_edge_out_of_range),
      cmocka_unit_test(test_custom_cycle),
      cmocka_unit_test(test_custom_two_parents),
      cmocka_unit_test(test_custom_self_edge),
      cmocka_unit_test(test_custom_unknown_joint),
      cmocka_unit_test(test_custom_bad_terms),
      cmocka_unit_test(test_custom_bad_names_weights),
      cmocka_unit_test(test_custom_bad_desc),
      cmocka_unit_test(test_custom_offsets),
      cmocka_unit_test(test_custom_bad_offsets),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
