/* Sweep entries of mvfit/export.h's multi-person scene (mvfit_glb_scene_writer_*).
 * A rejected call leaves no file; a writer keeps what it had. */
#include <unistd.h>

#include "sweep/sweep.h"

static void no_file(const char *path, int line) {
  if (access(path, F_OK) == 0) fail_msg("line %d: %s left %s behind", line, sweep_current, path);
}
#define NO_FILE(p) no_file((p), __LINE__)

static void scene_new(const sweep_fixture *fx) {
  const char *p = sweep_path(fx, "bad_scene.glb");
  mvfit_glb_scene_writer *w = (mvfit_glb_scene_writer *)1;
  mvfit_glb_options o = MVFIT_GLB_OPTIONS_INIT;
  EXPECT(mvfit_glb_scene_writer_new(NULL, p, fx->model, NULL), MVFIT_EINVAL);
  EXPECT(mvfit_glb_scene_writer_new(&w, NULL, fx->model, NULL), MVFIT_EINVAL);
  assert_null(w); /* *out is NULL on an error */
  EXPECT(mvfit_glb_scene_writer_new(&w, p, NULL, NULL), MVFIT_EINVAL);
  o.version = 7;
  EXPECT(mvfit_glb_scene_writer_new(&w, p, fx->model, &o), MVFIT_EVERSION);
  o.version = 0;
  EXPECT(mvfit_glb_scene_writer_new(&w, p, fx->model, &o), MVFIT_EVERSION);
  o = (mvfit_glb_options)MVFIT_GLB_OPTIONS_INIT;
  o.fps = NAN;
  EXPECT(mvfit_glb_scene_writer_new(&w, p, fx->model, &o), MVFIT_EINVAL);
  o.fps = 0;
  EXPECT(mvfit_glb_scene_writer_new(&w, p, fx->model, &o), MVFIT_EINVAL);
  EXPECT(mvfit_glb_scene_writer_new(&w, sweep_path(fx, "no/dir/x.glb"), fx->model, NULL), MVFIT_EIO);
  assert_null(w);
  NO_FILE(p);
}

static void scene_add(const sweep_fixture *fx) {
  const char *p = sweep_path(fx, "scene_add.glb");
  double poses[2 * 72] = {0}, trans[6] = {0};
  mvfit_glb_scene_writer *w = NULL;
  assert_int_equal(mvfit_glb_scene_writer_new(&w, p, fx->model, NULL), MVFIT_OK);
  EXPECT(mvfit_glb_scene_writer_add(NULL, 0, 0, poses, trans, 1), MVFIT_EINVAL);
  EXPECT(mvfit_glb_scene_writer_add(w, 0, 0, NULL, trans, 1), MVFIT_EINVAL);
  EXPECT(mvfit_glb_scene_writer_add(w, 0, 0, poses, NULL, 1), MVFIT_EINVAL);
  EXPECT(mvfit_glb_scene_writer_add(w, -1, 0, poses, trans, 1), MVFIT_EINVAL);
  EXPECT(mvfit_glb_scene_writer_add(w, 0, (size_t)1 << 40, poses, trans, 1), MVFIT_EINVAL);
  poses[72 + 40] = NAN; /* in the second frame: the first must not be added either */
  EXPECT(mvfit_glb_scene_writer_add(w, 0, 0, poses, trans, 2), MVFIT_ENONFINITE);
  poses[72 + 40] = 0;
  trans[4] = INFINITY;
  EXPECT(mvfit_glb_scene_writer_add(w, 0, 0, poses, trans, 2), MVFIT_ENONFINITE);
  trans[4] = 0;
  EXPECT_OK(mvfit_glb_scene_writer_add(w, 0, 5, poses, trans, 2)); /* nothing was added before: 5 is fine */
  EXPECT(mvfit_glb_scene_writer_add(w, 0, 6, poses, trans, 1), MVFIT_EINVAL); /* not after frame 6 */
  EXPECT(mvfit_glb_scene_writer_add(w, 0, 0, poses, trans, 1), MVFIT_EINVAL);
  EXPECT_OK(mvfit_glb_scene_writer_add(w, 1, 0, poses, trans, 1)); /* another person: its own frames */
  EXPECT_OK(mvfit_glb_scene_writer_add(w, 0, 7, poses, trans, 0)); /* nothing */
  NO_FILE(p);
  assert_int_equal(mvfit_glb_scene_writer_set_shape(w, 0, NULL, 0), MVFIT_OK);
  assert_int_equal(mvfit_glb_scene_writer_set_shape(w, 1, NULL, 0), MVFIT_OK);
  assert_int_equal(mvfit_glb_scene_writer_finish(w), MVFIT_OK);
  EXPECT(mvfit_glb_scene_writer_add(w, 0, 7, poses, trans, 1), MVFIT_EINVAL); /* finished */
  mvfit_glb_scene_writer_free(w);
}

static void scene_set_shape(const sweep_fixture *fx) {
  const char *p = sweep_path(fx, "scene_shape.glb");
  double betas[11] = {0};
  mvfit_glb_scene_writer *w = NULL;
  EXPECT(mvfit_glb_scene_writer_set_shape(NULL, 0, betas, 2), MVFIT_EINVAL);
  assert_int_equal(mvfit_glb_scene_writer_new(&w, p, fx->model, NULL), MVFIT_OK);
  EXPECT(mvfit_glb_scene_writer_set_shape(w, -2, betas, 2), MVFIT_EINVAL);
  EXPECT(mvfit_glb_scene_writer_set_shape(w, 0, NULL, 2), MVFIT_EINVAL);
  EXPECT(mvfit_glb_scene_writer_set_shape(w, 0, betas, 11), MVFIT_EINVAL); /* more than the model's */
  betas[1] = NAN;
  EXPECT(mvfit_glb_scene_writer_set_shape(w, 0, betas, 2), MVFIT_ENONFINITE);
  betas[1] = 0;
  EXPECT_OK(mvfit_glb_scene_writer_set_shape(w, 0, betas, 2));
  mvfit_glb_scene_writer_free(w);
  NO_FILE(p);
}

static void scene_finish(const sweep_fixture *fx) {
  const char *p = sweep_path(fx, "scene_finish.glb");
  double poses[72] = {0}, trans[3] = {0};
  mvfit_glb_scene_writer *w = NULL;
  EXPECT(mvfit_glb_scene_writer_finish(NULL), MVFIT_EINVAL);
  assert_int_equal(mvfit_glb_scene_writer_new(&w, p, fx->model, NULL), MVFIT_OK);
  EXPECT(mvfit_glb_scene_writer_finish(w), MVFIT_EINVAL); /* no frame */
  assert_int_equal(mvfit_glb_scene_writer_add(w, 3, 0, poses, trans, 1), MVFIT_OK);
  EXPECT(mvfit_glb_scene_writer_finish(w), MVFIT_EINVAL); /* person 3 has no shape */
  assert_int_equal(mvfit_glb_scene_writer_set_shape(w, 3, NULL, 0), MVFIT_OK);
  assert_int_equal(mvfit_glb_scene_writer_set_shape(w, 4, NULL, 0), MVFIT_OK);
  EXPECT(mvfit_glb_scene_writer_finish(w), MVFIT_EINVAL); /* person 4 has no frame */
  NO_FILE(p);
  assert_int_equal(mvfit_glb_scene_writer_add(w, 4, 2, poses, trans, 1), MVFIT_OK);
  EXPECT_OK(mvfit_glb_scene_writer_finish(w)); /* still usable after the refusals */
  EXPECT(mvfit_glb_scene_writer_finish(w), MVFIT_EINVAL); /* already finished */
  sweep_current = "mvfit_glb_scene_writer_set_shape";
  EXPECT(mvfit_glb_scene_writer_set_shape(w, 3, NULL, 0), MVFIT_EINVAL); /* finished */
  sweep_current = "mvfit_glb_scene_writer_finish";
  mvfit_glb_scene_writer_free(w);
}

static void scene_free(const sweep_fixture *fx) {
  const char *p = sweep_path(fx, "scene_unfinished.glb");
  double poses[72] = {0}, trans[3] = {0};
  mvfit_glb_scene_writer *w = NULL;
  mvfit_glb_scene_writer_free(NULL);
  assert_int_equal(mvfit_glb_scene_writer_new(&w, p, fx->model, NULL), MVFIT_OK);
  assert_int_equal(mvfit_glb_scene_writer_add(w, 0, 0, poses, trans, 1), MVFIT_OK);
  mvfit_glb_scene_writer_free(w); /* unfinished: nothing left behind */
  NO_FILE(p);
}

const sweep_entry sweep_export_scene[] = {
    {"mvfit_glb_scene_writer_new", scene_new},
    {"mvfit_glb_scene_writer_add", scene_add},
    {"mvfit_glb_scene_writer_set_shape", scene_set_shape},
    {"mvfit_glb_scene_writer_finish", scene_finish},
    {"mvfit_glb_scene_writer_free", scene_free},
    {NULL, NULL},
};
