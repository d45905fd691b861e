/* Sweep entries of mvfit/layout.h. */
#include "sweep/sweep.h"

static void layout_desc_init(const sweep_fixture *fx) {
  (void)fx;
  mvfit_layout_desc d;
  EXPECT(mvfit_layout_desc_init(NULL, MVFIT_LAYOUT_DESC_VERSION), MVFIT_EINVAL);
  EXPECT(mvfit_layout_desc_init(&d, 0), MVFIT_EVERSION);
  EXPECT(mvfit_layout_desc_init(&d, MVFIT_LAYOUT_DESC_VERSION + 1), MVFIT_EVERSION);
}

static void layout_builtin(const sweep_fixture *fx) {
  (void)fx;
  mvfit_layout *l = NULL;
  EXPECT(mvfit_layout_builtin(NULL, "BODY_25"), MVFIT_EINVAL);
  EXPECT(mvfit_layout_builtin(&l, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_layout_builtin(&l, "BODY_99"), MVFIT_ENOTFOUND);
  EXPECT(mvfit_layout_builtin(&l, ""), MVFIT_ENOTFOUND);
  assert_null(l);
}

static void layout_parts(const sweep_fixture *fx) {
  int32_t p[25];
  size_t n = 0;
  EXPECT(mvfit_layout_parts(p, 25, &n, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_layout_parts(NULL, 0, NULL, fx->layout), MVFIT_EINVAL); /* a query needs out_count */
  EXPECT(mvfit_layout_parts(NULL, 25, &n, fx->layout), MVFIT_EINVAL);
  n = 0;
  EXPECT(mvfit_layout_parts(p, 24, &n, fx->layout), MVFIT_EBUFSIZE);
  assert_true(n == 25); /* the count comes back with the error */
}

static void layout_builtin_name(const sweep_fixture *fx) {
  (void)fx;
  uint32_t n = 0;
  while (mvfit_layout_builtin_name(n)) ++n;
  assert_int_equal(n, 7); /* 4 body, 3 whole-body layouts */
  assert_null(mvfit_layout_builtin_name(UINT32_MAX));
}

/* A valid two-keypoint description: a joint and an offset joint, one edge. */
typedef struct desc_parts {
  const char *names[2];
  double weights[2];
  uint32_t counts[2];
  mvfit_attach_term terms[2];
  mvfit_attach_offset offsets[2];
  int32_t edges[2];
  mvfit_layout_desc d;
} desc_parts;

static void make_desc(desc_parts *p) {
  memset(p, 0, sizeof *p);
  p->names[0] = "a";
  p->names[1] = "b";
  p->weights[0] = p->weights[1] = 1.0;
  p->counts[0] = p->counts[1] = 1;
  p->terms[0].joint = 1;
  p->terms[1].joint = 4;
  p->terms[0].coef = p->terms[1].coef = 1.0;
  p->offsets[0].frame_joint = p->offsets[1].frame_joint = -1;
  p->offsets[1].offset[1] = 0.05;
  p->edges[0] = 0;
  p->edges[1] = 1;
  p->d = (mvfit_layout_desc)MVFIT_LAYOUT_DESC_INIT;
  p->d.num_keypoints = 2;
  p->d.keypoint_names = p->names;
  p->d.weights = p->weights;
  p->d.term_counts = p->counts;
  p->d.terms = p->terms;
  p->d.num_edges = 1;
  p->d.edges = p->edges;
  p->d.term_offsets = p->offsets;
}

static void layout_new_custom(const sweep_fixture *fx) {
  (void)fx;
  desc_parts p;
  mvfit_layout *l = NULL;
  make_desc(&p);
  EXPECT_OK(mvfit_layout_new_custom(&l, &p.d)); /* the base case is valid */
  mvfit_layout_free(l);
  l = NULL;
  EXPECT(mvfit_layout_new_custom(NULL, &p.d), MVFIT_EINVAL);
  EXPECT(mvfit_layout_new_custom(&l, NULL), MVFIT_EINVAL);
  p.d.version = 0;
  EXPECT(mvfit_layout_new_custom(&l, &p.d), MVFIT_EVERSION);
  make_desc(&p);
  p.d.num_keypoints = 0;
  EXPECT(mvfit_layout_new_custom(&l, &p.d), MVFIT_EINVAL);
  make_desc(&p);
  p.d.keypoint_names = NULL;
  EXPECT(mvfit_layout_new_custom(&l, &p.d), MVFIT_EINVAL);
  make_desc(&p);
  p.names[1] = NULL;
  EXPECT(mvfit_layout_new_custom(&l, &p.d), MVFIT_EINVAL);
  make_desc(&p);
  p.d.term_counts = NULL;
  EXPECT(mvfit_layout_new_custom(&l, &p.d), MVFIT_EINVAL);
  make_desc(&p);
  p.d.terms = NULL;
  EXPECT(mvfit_layout_new_custom(&l, &p.d), MVFIT_EINVAL);
  make_desc(&p);
  p.d.edges = NULL;
  EXPECT(mvfit_layout_new_custom(&l, &p.d), MVFIT_EINVAL);
  make_desc(&p);
  p.weights[0] = NAN;
  EXPECT(mvfit_layout_new_custom(&l, &p.d), MVFIT_EINVAL);
  make_desc(&p);
  p.terms[1].coef = NAN;
  EXPECT(mvfit_layout_new_custom(&l, &p.d), MVFIT_EINVAL);
  make_desc(&p);
  p.offsets[1].offset[2] = INFINITY;
  EXPECT(mvfit_layout_new_custom(&l, &p.d), MVFIT_EINVAL);
  make_desc(&p);
  p.terms[0].joint = -1; /* a landmark term without a name */
  EXPECT(mvfit_layout_new_custom(&l, &p.d), MVFIT_EINVAL);
  make_desc(&p);
  p.edges[1] = 2;
  EXPECT(mvfit_layout_new_custom(&l, &p.d), MVFIT_EINVAL);
  assert_null(l);
}

static void layout_free(const sweep_fixture *fx) {
  (void)fx;
  mvfit_layout_free(NULL);
}

static void layout_name(const sweep_fixture *fx) {
  assert_null(mvfit_layout_name(NULL));
  assert_string_equal(mvfit_layout_name(fx->layout), "BODY_25");
}

static void layout_num_keypoints(const sweep_fixture *fx) {
  uint32_t n = 0;
  EXPECT(mvfit_layout_num_keypoints(NULL, fx->layout), MVFIT_EINVAL);
  EXPECT(mvfit_layout_num_keypoints(&n, NULL), MVFIT_EINVAL);
}

static void layout_keypoint_name(const sweep_fixture *fx) {
  const char *s = NULL;
  EXPECT(mvfit_layout_keypoint_name(NULL, fx->layout, 0), MVFIT_EINVAL);
  EXPECT(mvfit_layout_keypoint_name(&s, NULL, 0), MVFIT_EINVAL);
  EXPECT(mvfit_layout_keypoint_name(&s, fx->layout, 25), MVFIT_EINVAL);
  EXPECT(mvfit_layout_keypoint_name(&s, fx->layout, UINT32_MAX), MVFIT_EINVAL);
}

static void layout_find_keypoint(const sweep_fixture *fx) {
  uint32_t i = 3;
  EXPECT(mvfit_layout_find_keypoint(NULL, fx->layout, "Nose"), MVFIT_EINVAL);
  EXPECT(mvfit_layout_find_keypoint(&i, NULL, "Nose"), MVFIT_EINVAL);
  EXPECT(mvfit_layout_find_keypoint(&i, fx->layout, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_layout_find_keypoint(&i, fx->layout, "nose"), MVFIT_ENOTFOUND); /* exact match */
  assert_int_equal(i, 3);
}

static void layout_weight(const sweep_fixture *fx) {
  double w = -1;
  EXPECT(mvfit_layout_weight(NULL, fx->layout, 0), MVFIT_EINVAL);
  EXPECT(mvfit_layout_weight(&w, NULL, 0), MVFIT_EINVAL);
  EXPECT(mvfit_layout_weight(&w, fx->layout, 25), MVFIT_EINVAL);
  assert_true(w == -1);
}

static void layout_num_edges(const sweep_fixture *fx) {
  uint32_t n = 0;
  EXPECT(mvfit_layout_num_edges(NULL, fx->layout), MVFIT_EINVAL);
  EXPECT(mvfit_layout_num_edges(&n, NULL), MVFIT_EINVAL);
}

static void layout_edges(const sweep_fixture *fx) {
  int32_t e[4] = {-9, -9, -9, -9};
  uint32_t n = 0, want = 0;
  assert_int_equal(mvfit_layout_num_edges(&want, fx->layout), MVFIT_OK);
  EXPECT(mvfit_layout_edges(e, 2, &n, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_layout_edges(NULL, 30, &n, fx->layout), MVFIT_EINVAL);
  EXPECT(mvfit_layout_edges(e, 2, &n, fx->layout), MVFIT_EBUFSIZE);
  assert_int_equal(n, want); /* the count comes back with the error */
  for (int i = 0; i < 4; ++i) assert_int_equal(e[i], -9);
  EXPECT(mvfit_layout_edges(NULL, 0, &n, fx->layout), MVFIT_EBUFSIZE);
}

static void layout_attachment(const sweep_fixture *fx) {
  mvfit_attach_term t[1];
  uint32_t n = 0, midhip = 0;
  assert_int_equal(mvfit_layout_find_keypoint(&midhip, fx->layout, "MidHip"), MVFIT_OK);
  EXPECT(mvfit_layout_attachment(t, 1, &n, NULL, 0), MVFIT_EINVAL);
  EXPECT(mvfit_layout_attachment(t, 1, &n, fx->layout, 25), MVFIT_EINVAL);
  EXPECT(mvfit_layout_attachment(NULL, 1, &n, fx->layout, 0), MVFIT_EINVAL);
  EXPECT(mvfit_layout_attachment(t, 0, &n, fx->layout, midhip), MVFIT_EBUFSIZE);
  assert_true(n >= 1);
}

static void layout_attachment_offsets(const sweep_fixture *fx) {
  mvfit_attach_offset o[1];
  size_t n = 0;
  EXPECT(mvfit_layout_attachment_offsets(o, 1, &n, NULL, 0), MVFIT_EINVAL);
  EXPECT(mvfit_layout_attachment_offsets(o, 1, &n, fx->layout, 25), MVFIT_EINVAL);
  EXPECT(mvfit_layout_attachment_offsets(o, 1, &n, fx->layout, SIZE_MAX), MVFIT_EINVAL);
  EXPECT(mvfit_layout_attachment_offsets(NULL, 0, NULL, fx->layout, 0), MVFIT_EINVAL); /* a query needs out_count */
  EXPECT(mvfit_layout_attachment_offsets(NULL, 1, &n, fx->layout, 0), MVFIT_EINVAL);
  EXPECT(mvfit_layout_attachment_offsets(o, 0, &n, fx->layout, 0), MVFIT_EBUFSIZE);
}

const sweep_entry sweep_layout[] = {
    {"mvfit_layout_desc_init", layout_desc_init},
    {"mvfit_layout_builtin", layout_builtin},
    {"mvfit_layout_builtin_name", layout_builtin_name},
    {"mvfit_layout_new_custom", layout_new_custom},
    {"mvfit_layout_free", layout_free},
    {"mvfit_layout_name", layout_name},
    {"mvfit_layout_num_keypoints", layout_num_keypoints},
    {"mvfit_layout_keypoint_name", layout_keypoint_name},
    {"mvfit_layout_find_keypoint", layout_find_keypoint},
    {"mvfit_layout_weight", layout_weight},
    {"mvfit_layout_num_edges", layout_num_edges},
    {"mvfit_layout_edges", layout_edges},
    {"mvfit_layout_attachment", layout_attachment},
    {"mvfit_layout_attachment_offsets", layout_attachment_offsets},
    {"mvfit_layout_parts", layout_parts},
    {NULL, NULL},
};
