/* Sweep entries of mvfit/export.h. Every rejected call must also leave no file. */
#include <unistd.h>

#include "sweep/sweep.h"

static void no_file(const char *path, int line) {
  if (access(path, F_OK) == 0) fail_msg("line %d: %s left %s behind", line, sweep_current, path);
}
#define NO_FILE(p) no_file((p), __LINE__)

/* One triangle. */
static const double kTri[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
static const int32_t kFace[3] = {0, 1, 2};

static void mesh_write(const sweep_fixture *fx) {
  const char *p = sweep_path(fx, "bad.obj");
  double v[9];
  memcpy(v, kTri, sizeof v);
  int32_t f[3] = {0, 1, 3};
  EXPECT(mvfit_mesh_write(NULL, MVFIT_MESH_OBJ, v, 3, kFace, 1), MVFIT_EINVAL);
  EXPECT(mvfit_mesh_write(p, MVFIT_MESH_OBJ, NULL, 3, kFace, 1), MVFIT_EINVAL);
  EXPECT(mvfit_mesh_write(p, MVFIT_MESH_OBJ, v, 3, NULL, 1), MVFIT_EINVAL);
  EXPECT(mvfit_mesh_write(p, 2, v, 3, kFace, 1), MVFIT_EINVAL);
  EXPECT(mvfit_mesh_write(p, -1, v, 3, kFace, 1), MVFIT_EINVAL);
  EXPECT(mvfit_mesh_write(p, MVFIT_MESH_PLY, v, 3, f, 1), MVFIT_EINVAL); /* vertex 3 of 3 */
  f[2] = -1;
  EXPECT(mvfit_mesh_write(p, MVFIT_MESH_OBJ, v, 3, f, 1), MVFIT_EINVAL);
  v[4] = NAN;
  EXPECT(mvfit_mesh_write(p, MVFIT_MESH_OBJ, v, 3, kFace, 1), MVFIT_ENONFINITE);
  NO_FILE(p);
  EXPECT(mvfit_mesh_write(sweep_path(fx, "no/dir/m.obj"), MVFIT_MESH_OBJ, kTri, 3, kFace, 1), MVFIT_EIO);
}

static void glb_options_init(const sweep_fixture *fx) {
  (void)fx;
  mvfit_glb_options o;
  EXPECT(mvfit_glb_options_init(NULL, MVFIT_GLB_OPTIONS_VERSION), MVFIT_EINVAL);
  EXPECT(mvfit_glb_options_init(&o, 0), MVFIT_EVERSION);
  EXPECT(mvfit_glb_options_init(&o, MVFIT_GLB_OPTIONS_VERSION + 1), MVFIT_EVERSION);
}

/* A two-joint skin over the triangle. */
typedef struct skin_parts {
  double v[9], w[6], joints[6];
  int32_t parents[2];
  mvfit_skin s;
} skin_parts;

static void make_skin(skin_parts *p) {
  memcpy(p->v, kTri, sizeof p->v);
  const double w[6] = {1, 0, 0.5, 0.5, 0, 1}, j[6] = {0, 0, 0, 0.5, 0.5, 0};
  memcpy(p->w, w, sizeof w);
  memcpy(p->joints, j, sizeof j);
  p->parents[0] = -1;
  p->parents[1] = 0;
  mvfit_skin s = {p->v, kFace, p->w, p->joints, p->parents, NULL, 3, 1, 2, 0};
  p->s = s;
}

static void glb_write(const sweep_fixture *fx) {
  const char *p = sweep_path(fx, "bad.glb");
  skin_parts k;
  double poses[6] = {0}, trans[3] = {0};
  mvfit_glb_options o = MVFIT_GLB_OPTIONS_INIT;
  make_skin(&k);
  EXPECT_OK(mvfit_glb_write(sweep_path(fx, "good.glb"), &k.s, poses, trans, 1, NULL)); /* the base case */
  EXPECT(mvfit_glb_write(NULL, &k.s, poses, trans, 1, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_glb_write(p, NULL, poses, trans, 1, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_glb_write(p, &k.s, NULL, trans, 1, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_glb_write(p, &k.s, poses, NULL, 1, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_glb_write(p, &k.s, poses, trans, 0, NULL), MVFIT_EINVAL);
  poses[4] = NAN;
  EXPECT(mvfit_glb_write(p, &k.s, poses, trans, 1, NULL), MVFIT_ENONFINITE);
  poses[4] = 0;
  trans[0] = INFINITY;
  EXPECT(mvfit_glb_write(p, &k.s, poses, trans, 1, NULL), MVFIT_ENONFINITE);
  trans[0] = 0;
  k.v[2] = NAN;
  EXPECT(mvfit_glb_write(p, &k.s, poses, trans, 1, NULL), MVFIT_ENONFINITE);
  make_skin(&k);
  k.joints[4] = NAN;
  EXPECT(mvfit_glb_write(p, &k.s, poses, trans, 1, NULL), MVFIT_ENONFINITE);
  make_skin(&k);
  k.w[3] = NAN;
  EXPECT(mvfit_glb_write(p, &k.s, poses, trans, 1, NULL), MVFIT_ENONFINITE);
  make_skin(&k);
  k.parents[1] = 1; /* its own parent */
  EXPECT(mvfit_glb_write(p, &k.s, poses, trans, 1, NULL), MVFIT_ETREE);
  make_skin(&k);
  k.s.weights = NULL;
  EXPECT(mvfit_glb_write(p, &k.s, poses, trans, 1, NULL), MVFIT_EINVAL);
  make_skin(&k);
  k.s.reserved_ = 1;
  EXPECT(mvfit_glb_write(p, &k.s, poses, trans, 1, NULL), MVFIT_EINVAL);
  make_skin(&k);
  k.s.num_vertices = 2; /* face vertex 2 out of range */
  EXPECT(mvfit_glb_write(p, &k.s, poses, trans, 1, NULL), MVFIT_EINVAL);
  make_skin(&k);
  o.version = 0;
  EXPECT(mvfit_glb_write(p, &k.s, poses, trans, 1, &o), MVFIT_EVERSION);
  o = (mvfit_glb_options)MVFIT_GLB_OPTIONS_INIT;
  o.fps = 0;
  EXPECT(mvfit_glb_write(p, &k.s, poses, trans, 1, &o), MVFIT_EINVAL);
  o.fps = NAN;
  EXPECT(mvfit_glb_write(p, &k.s, poses, trans, 1, &o), MVFIT_EINVAL);
  NO_FILE(p);
  EXPECT(mvfit_glb_write(sweep_path(fx, "no/dir/x.glb"), &k.s, poses, trans, 1, NULL), MVFIT_EIO);
}

static void glb_write_model(const sweep_fixture *fx) {
  const char *p = sweep_path(fx, "bad_model.glb");
  double betas[11] = {0}, poses[72] = {0}, trans[3] = {0};
  EXPECT(mvfit_glb_write_model(NULL, fx->model, NULL, 0, poses, trans, 1, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_glb_write_model(p, NULL, NULL, 0, poses, trans, 1, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_glb_write_model(p, fx->model, NULL, 2, poses, trans, 1, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_glb_write_model(p, fx->model, betas, 11, poses, trans, 1, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_glb_write_model(p, fx->model, NULL, 0, NULL, trans, 1, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_glb_write_model(p, fx->model, NULL, 0, poses, NULL, 1, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_glb_write_model(p, fx->model, NULL, 0, poses, trans, 0, NULL), MVFIT_EINVAL);
  betas[1] = NAN;
  EXPECT(mvfit_glb_write_model(p, fx->model, betas, 2, poses, trans, 1, NULL), MVFIT_ENONFINITE);
  poses[30] = NAN;
  EXPECT(mvfit_glb_write_model(p, fx->model, NULL, 0, poses, trans, 1, NULL), MVFIT_ENONFINITE);
  poses[30] = 0;
  trans[2] = -INFINITY;
  EXPECT(mvfit_glb_write_model(p, fx->model, NULL, 0, poses, trans, 1, NULL), MVFIT_ENONFINITE);
  trans[2] = 0;
  mvfit_glb_options o = MVFIT_GLB_OPTIONS_INIT;
  o.version = 7;
  EXPECT(mvfit_glb_write_model(p, fx->model, NULL, 0, poses, trans, 1, &o), MVFIT_EVERSION);
  NO_FILE(p);
  EXPECT(mvfit_glb_write_model(sweep_path(fx, "no/dir/x.glb"), fx->model, NULL, 0, poses, trans, 1, NULL),
         MVFIT_EIO);
}

/* ---- the streaming .glb writer ---- */

static void glb_writer_new(const sweep_fixture *fx) {
  const char *p = sweep_path(fx, "bad_writer.glb");
  mvfit_glb_writer *w = (mvfit_glb_writer *)1;
  mvfit_glb_options o = MVFIT_GLB_OPTIONS_INIT;
  EXPECT(mvfit_glb_writer_new(NULL, p, fx->model, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_glb_writer_new(&w, NULL, fx->model, NULL), MVFIT_EINVAL);
  assert_null(w); /* *out is NULL on an error */
  EXPECT(mvfit_glb_writer_new(&w, p, NULL, NULL), MVFIT_EINVAL);
  o.version = 7;
  EXPECT(mvfit_glb_writer_new(&w, p, fx->model, &o), MVFIT_EVERSION);
  o = (mvfit_glb_options)MVFIT_GLB_OPTIONS_INIT;
  o.fps = NAN;
  EXPECT(mvfit_glb_writer_new(&w, p, fx->model, &o), MVFIT_EINVAL);
  o.fps = -30;
  EXPECT(mvfit_glb_writer_new(&w, p, fx->model, &o), MVFIT_EINVAL);
  EXPECT(mvfit_glb_writer_new(&w, sweep_path(fx, "no/dir/x.glb"), fx->model, NULL), MVFIT_EIO);
  assert_null(w);
  NO_FILE(p);
}

static void glb_writer_add(const sweep_fixture *fx) {
  const char *p = sweep_path(fx, "add.glb");
  double poses[2 * 72] = {0}, trans[6] = {0};
  mvfit_glb_writer *w = NULL;
  assert_int_equal(mvfit_glb_writer_new(&w, p, fx->model, NULL), MVFIT_OK);
  EXPECT(mvfit_glb_writer_add(NULL, poses, trans, 1), MVFIT_EINVAL);
  EXPECT(mvfit_glb_writer_add(w, NULL, trans, 1), MVFIT_EINVAL);
  EXPECT(mvfit_glb_writer_add(w, poses, NULL, 1), MVFIT_EINVAL);
  poses[72 + 40] = NAN; /* in the second frame: the first must not be added either */
  EXPECT(mvfit_glb_writer_add(w, poses, trans, 2), MVFIT_ENONFINITE);
  poses[72 + 40] = 0;
  trans[4] = INFINITY;
  EXPECT(mvfit_glb_writer_add(w, poses, trans, 2), MVFIT_ENONFINITE);
  sweep_current = "mvfit_glb_writer_finish";
  EXPECT(mvfit_glb_writer_finish(w, NULL, 0), MVFIT_EINVAL); /* nothing was added */
  sweep_current = "mvfit_glb_writer_add";
  NO_FILE(p);
  trans[4] = 0;
  EXPECT_OK(mvfit_glb_writer_add(w, poses, trans, 2));
  assert_int_equal(mvfit_glb_writer_finish(w, NULL, 0), MVFIT_OK);
  EXPECT(mvfit_glb_writer_add(w, poses, trans, 1), MVFIT_EINVAL); /* finished */
  mvfit_glb_writer_free(w);
}

/* The default body has no expression directions: E > 0 is refused at creation;
 * with E = 0 the expression values are ignored (NULL or not). */
static void glb_writer_add_frames(const sweep_fixture *fx) {
  const char *p = sweep_path(fx, "add_frames.glb");
  double poses[2 * 72] = {0}, trans[6] = {0}, expr[4] = {NAN, NAN, NAN, NAN};
  mvfit_glb_writer *w = NULL;
  mvfit_glb_options o = MVFIT_GLB_OPTIONS_INIT;
  o.num_expression = 2;
  sweep_current = "mvfit_glb_writer_new";
  EXPECT(mvfit_glb_writer_new(&w, p, fx->model, &o), MVFIT_EINVAL);
  sweep_current = "mvfit_glb_writer_add_frames";
  assert_int_equal(mvfit_glb_writer_new(&w, p, fx->model, NULL), MVFIT_OK);
  EXPECT(mvfit_glb_writer_add_frames(NULL, poses, trans, NULL, 1), MVFIT_EINVAL);
  EXPECT(mvfit_glb_writer_add_frames(w, NULL, trans, NULL, 1), MVFIT_EINVAL);
  EXPECT(mvfit_glb_writer_add_frames(w, poses, NULL, NULL, 1), MVFIT_EINVAL);
  poses[72 + 7] = NAN;
  EXPECT(mvfit_glb_writer_add_frames(w, poses, trans, NULL, 2), MVFIT_ENONFINITE);
  poses[72 + 7] = 0;
  EXPECT_OK(mvfit_glb_writer_add_frames(w, poses, trans, expr, 2)); /* E = 0: not read */
  EXPECT_OK(mvfit_glb_writer_add_frames(w, poses, trans, NULL, 0));
  assert_int_equal(mvfit_glb_writer_finish(w, NULL, 0), MVFIT_OK);
  EXPECT(mvfit_glb_writer_add_frames(w, poses, trans, NULL, 1), MVFIT_EINVAL); /* finished */
  mvfit_glb_writer_free(w);
}

static void glb_writer_finish(const sweep_fixture *fx) {
  const char *p = sweep_path(fx, "finish.glb");
  double poses[72] = {0}, trans[3] = {0}, betas[11] = {0};
  mvfit_glb_writer *w = NULL;
  EXPECT(mvfit_glb_writer_finish(NULL, NULL, 0), MVFIT_EINVAL);
  assert_int_equal(mvfit_glb_writer_new(&w, p, fx->model, NULL), MVFIT_OK);
  EXPECT(mvfit_glb_writer_finish(w, NULL, 0), MVFIT_EINVAL); /* no frame */
  NO_FILE(p);
  assert_int_equal(mvfit_glb_writer_add(w, poses, trans, 1), MVFIT_OK);
  EXPECT(mvfit_glb_writer_finish(w, NULL, 2), MVFIT_EINVAL);
  EXPECT(mvfit_glb_writer_finish(w, betas, 11), MVFIT_EINVAL); /* more than the model's */
  betas[1] = NAN;
  EXPECT(mvfit_glb_writer_finish(w, betas, 2), MVFIT_ENONFINITE);
  NO_FILE(p);
  betas[1] = 0; /* the writer is still usable after a rejected shape */
  EXPECT_OK(mvfit_glb_writer_finish(w, betas, 2));
  EXPECT(mvfit_glb_writer_finish(w, NULL, 0), MVFIT_EINVAL); /* already finished */
  mvfit_glb_writer_free(w);
}

static void glb_writer_free(const sweep_fixture *fx) {
  const char *p = sweep_path(fx, "unfinished.glb");
  double poses[72] = {0}, trans[3] = {0};
  mvfit_glb_writer *w = NULL;
  mvfit_glb_writer_free(NULL);
  assert_int_equal(mvfit_glb_writer_new(&w, p, fx->model, NULL), MVFIT_OK);
  assert_int_equal(mvfit_glb_writer_add(w, poses, trans, 1), MVFIT_OK);
  mvfit_glb_writer_free(w); /* unfinished: nothing left behind */
  NO_FILE(p);
}

static void overlay_options_init(const sweep_fixture *fx) {
  (void)fx;
  mvfit_overlay_options o;
  EXPECT(mvfit_overlay_options_init(NULL, MVFIT_OVERLAY_OPTIONS_VERSION), MVFIT_EINVAL);
  EXPECT(mvfit_overlay_options_init(&o, 0), MVFIT_EVERSION);
  EXPECT(mvfit_overlay_options_init(&o, MVFIT_OVERLAY_OPTIONS_VERSION + 1), MVFIT_EVERSION);
  /* Version 1 (no mesh_color) is still accepted, and writes only its own fields. */
  sweep_fill(o.mesh_color, 3);
  EXPECT_OK(mvfit_overlay_options_init(&o, 1));
  UNTOUCHED(o.mesh_color, 3);
}

static void overlay_write(const sweep_fixture *fx) {
  const char *p = sweep_path(fx, "bad.png");
  double px[6] = {10, 10, 100, 10, 10, 100}, cam[9] = {0, 0, 2, 1, 0, 2, 0, 1, 2};
  double kp[6] = {50, 50, 0.9, 60, 60, 0.2};
  int32_t edges[2] = {0, 1}, bad_face[3] = {0, 1, 3}, bad_edge[2] = {0, 2};
  mvfit_overlay_options o = MVFIT_OVERLAY_OPTIONS_INIT;
  EXPECT(mvfit_overlay_write(NULL, &o, px, cam, 3, kFace, 1, kp, 2, edges, 1, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_overlay_write(p, &o, NULL, cam, 3, kFace, 1, kp, 2, edges, 1, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_overlay_write(p, &o, px, NULL, 3, kFace, 1, kp, 2, edges, 1, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_overlay_write(p, &o, px, cam, 3, NULL, 1, kp, 2, edges, 1, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_overlay_write(p, &o, px, cam, 3, kFace, 1, NULL, 2, edges, 1, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_overlay_write(p, &o, px, cam, 3, kFace, 1, kp, 2, NULL, 1, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_overlay_write(p, &o, px, cam, 3, bad_face, 1, kp, 2, edges, 1, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_overlay_write(p, &o, px, cam, 3, kFace, 1, kp, 2, bad_edge, 1, NULL), MVFIT_EINVAL);
  o.version = 0;
  EXPECT(mvfit_overlay_write(p, &o, px, cam, 3, kFace, 1, kp, 2, edges, 1, NULL), MVFIT_EVERSION);
  o = (mvfit_overlay_options)MVFIT_OVERLAY_OPTIONS_INIT;
  o.width = 0;
  EXPECT(mvfit_overlay_write(p, &o, px, cam, 3, kFace, 1, kp, 2, edges, 1, NULL), MVFIT_EINVAL);
  o = (mvfit_overlay_options)MVFIT_OVERLAY_OPTIONS_INIT;
  o.mesh_opacity = NAN;
  EXPECT(mvfit_overlay_write(p, &o, px, cam, 3, kFace, 1, kp, 2, edges, 1, NULL), MVFIT_EINVAL);
  o.mesh_opacity = 1.5;
  EXPECT(mvfit_overlay_write(p, &o, px, cam, 3, kFace, 1, kp, 2, edges, 1, NULL), MVFIT_EINVAL);
  o = (mvfit_overlay_options)MVFIT_OVERLAY_OPTIONS_INIT;
  o.min_confidence = NAN;
  EXPECT(mvfit_overlay_write(p, &o, px, cam, 3, kFace, 1, kp, 2, edges, 1, NULL), MVFIT_EINVAL);
  /* Version 2's mesh colour: each component in 0..1. */
  for (int c = 0; c < 3; ++c) {
    const double bad[3] = {NAN, -0.01, 1.01};
    for (int b = 0; b < 3; ++b) {
      o = (mvfit_overlay_options)MVFIT_OVERLAY_OPTIONS_INIT;
      o.mesh_color[c] = bad[b];
      EXPECT(mvfit_overlay_write(p, &o, px, cam, 3, kFace, 1, kp, 2, edges, 1, NULL), MVFIT_EINVAL);
    }
  }
  /* A version-1 struct's bytes past min_confidence are not read: garbage there is no error. */
  memset(&o, 0xff, sizeof o);
  EXPECT_OK(mvfit_overlay_options_init(&o, 1));
  o.width = 0;
  EXPECT(mvfit_overlay_write(p, &o, px, cam, 3, kFace, 1, kp, 2, edges, 1, NULL), MVFIT_EINVAL);
  o = (mvfit_overlay_options)MVFIT_OVERLAY_OPTIONS_INIT;
  o.background = sweep_path(fx, "none.png");
  EXPECT(mvfit_overlay_write(p, &o, px, cam, 3, kFace, 1, kp, 2, edges, 1, NULL), MVFIT_EIO);
  o.background = sweep_path(fx, "truth.json");
  EXPECT(mvfit_overlay_write(p, &o, px, cam, 3, kFace, 1, kp, 2, edges, 1, NULL), MVFIT_EFORMAT);
  NO_FILE(p);
  o = (mvfit_overlay_options)MVFIT_OVERLAY_OPTIONS_INIT;
  EXPECT(mvfit_overlay_write(sweep_path(fx, "no/dir/o.png"), &o, px, cam, 3, kFace, 1, kp, 2, edges, 1, NULL),
         MVFIT_EIO);
  /* NaN pixels are what mvfit_rig_project gives a vertex behind the camera, NaN
   * detections are absent: drawn around, not an error. */
  px[2] = NAN;
  kp[3] = NAN;
  EXPECT_OK(mvfit_overlay_write(p, &o, px, cam, 3, kFace, 1, kp, 2, edges, 1, NULL));
}

const sweep_entry sweep_export[] = {
    {"mvfit_mesh_write", mesh_write},
    {"mvfit_glb_options_init", glb_options_init},
    {"mvfit_glb_write", glb_write},
    {"mvfit_glb_write_model", glb_write_model},
    {"mvfit_glb_writer_new", glb_writer_new},
    {"mvfit_glb_writer_add", glb_writer_add},
    {"mvfit_glb_writer_add_frames", glb_writer_add_frames},
    {"mvfit_glb_writer_finish", glb_writer_finish},
    {"mvfit_glb_writer_free", glb_writer_free},
    {"mvfit_overlay_options_init", overlay_options_init},
    {"mvfit_overlay_write", overlay_write},
    {NULL, NULL},
};
