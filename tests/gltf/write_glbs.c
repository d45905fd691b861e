/* Writes one .glb of every kind the C API makes, for the glTF validator test
 * (tests/gltf/CMakeLists.txt): the default body at rest with a shape (one frame,
 * Y-up), the default body through a take of extreme poses (Z-up, many frames),
 * a hand-made skin (three joints, a bent strip; one joint with no vertex), a
 * multi-person scene (three bodies of their own shapes, Z-up, one entering
 * late, one leaving and coming back) and,
 * given a SMPL-H model (tests/whole_body/make_hands.py), its 52 joints with the
 * fingers curling and opening over a take, and given a SMPL-X model with
 * expression directions (make_hands.py --smplx --face), a take whose face
 * changes through morph targets (mvfit_glb_writer_add_frames).
 *   write_glbs OUT_DIR [SMPLH.npz [SMPLX_FACE.npz]] */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mvfit/export.h"
#include "mvfit/model.h"

static int check(int rc, const char *what) {
  if (rc != MVFIT_OK) fprintf(stderr, "write_glbs: %s: %s\n", what, mvfit_error_last()->message);
  return rc;
}

static char *path(const char *dir, const char *name) {
  static char buf[4096];
  snprintf(buf, sizeof buf, "%s/%s", dir, name);
  return buf;
}

int main(int argc, char **argv) {
  if (argc < 2 || argc > 4) {
    fprintf(stderr, "usage: write_glbs OUT_DIR [SMPLH.npz [SMPLX_FACE.npz]]\n");
    return 2;
  }
  const char *dir = argv[1];
  if (argc == 4) { /* 20 frames of SMPL-X: the jaw opening, 10 expressions changing */
    mvfit_model *x = NULL;
    if (check(mvfit_model_load(&x, argv[3]), argv[3])) return 1;
    enum { XF = 20, XJ = 55, XE = 10 };
    static double xp[XF][3 * XJ], xt[XF][3], xe[XF][XE];
    for (int f = 0; f < XF; ++f) {
      xp[f][3 * 22] = 0.3 * (0.5 + 0.5 * sin(0.4 * f)); /* jaw */
      for (int e = 0; e < XE; ++e) xe[f][e] = 2.0 * sin(0.3 * f + e);
      xt[f][1] = 1.0;
    }
    mvfit_glb_options xo = MVFIT_GLB_OPTIONS_INIT;
    xo.num_expression = XE;
    mvfit_glb_writer *xw = NULL;
    if (check(mvfit_glb_writer_new(&xw, path(dir, "capi_smplx_expressions.glb"), x, &xo), "capi_smplx_expressions.glb") ||
        check(mvfit_glb_writer_add_frames(xw, &xp[0][0], &xt[0][0], &xe[0][0], XF), "expression frames") ||
        check(mvfit_glb_writer_finish(xw, NULL, 0), "capi_smplx_expressions.glb"))
      return 1;
    mvfit_glb_writer_free(xw);
    mvfit_model_free(x);
  }
  if (argc >= 3) { /* 30 frames of finger motion on SMPL-H's 52 joints */
    mvfit_model *h = NULL;
    if (check(mvfit_model_load(&h, argv[2]), argv[2])) return 1;
    enum { HF = 30, HJ = 52 };
    static double hp[HF][3 * HJ], ht[HF][3];
    for (int f = 0; f < HF; ++f) {
      hp[f][3 * 16 + 2] = -1.0, hp[f][3 * 17 + 2] = 1.0;
      for (int j = 22; j < HJ; ++j) hp[f][3 * j + 2] = (j < 37 ? -1.0 : 1.0) * 0.8 * (0.5 + 0.5 * sin(0.3 * f + j));
      ht[f][1] = 1.0;
    }
    if (check(mvfit_glb_write_model(path(dir, "capi_smplh_fingers.glb"), h, NULL, 0, &hp[0][0], &ht[0][0], HF, NULL),
              "capi_smplh_fingers.glb"))
      return 1;
    mvfit_model_free(h);
  }
  mvfit_model *m = NULL;
  if (check(mvfit_model_new_default(&m), "default model")) return 1;
  const double betas[3] = {1.5, -1.0, 0.5};
  double pose[72] = {0}, trans[3] = {0, 0, 0};
  if (check(mvfit_glb_write_model(path(dir, "capi_rest.glb"), m, betas, 3, pose, trans, 1, NULL),
            "capi_rest.glb"))
    return 1;

  /* 40 frames: every joint swinging through +-0.6 rad on two axes, walking forward. */
  enum { F = 40 };
  static double poses[F][72], tr[F][3];
  for (int f = 0; f < F; ++f) {
    for (int k = 0; k < 72; ++k) poses[f][k] = 0.6 * sin(0.3 * f + 0.7 * k) * (k % 3 != 1);
    tr[f][0] = 0.02 * f;
    tr[f][1] = 0.0;
    tr[f][2] = 1.0;
  }
  mvfit_glb_options o = MVFIT_GLB_OPTIONS_INIT;
  o.z_up = 1;
  o.fps = 25.0;
  if (check(mvfit_glb_write_model(path(dir, "capi_take_zup.glb"), m, NULL, 0, &poses[0][0],
                                  &tr[0][0], F, &o),
            "capi_take_zup.glb"))
    return 1;
  /* A scene of three people over the 40 frames: person 0 throughout, person 5
   * in frames 10-29, person 2 in 0-9 and 25-39 (hidden in between). */
  mvfit_glb_scene_writer *sw = NULL;
  if (check(mvfit_glb_scene_writer_new(&sw, path(dir, "capi_scene_zup.glb"), m, &o), "capi_scene_zup.glb")) return 1;
  const double shapes[3][3] = {{1.0, 0.5, 0}, {-1.5, 0, 0.5}, {0, 2.0, -1.0}};
  const int ids[3] = {0, 5, 2};
  for (int f = 0; f < F; ++f)
    for (int p = 0; p < 3; ++p) {
      const int in = p == 0 || (p == 1 && f >= 10 && f < 30) || (p == 2 && (f < 10 || f >= 25));
      double t[3] = {tr[f][0] + p, tr[f][1] - 0.5 * p, tr[f][2]};
      if (in && check(mvfit_glb_scene_writer_add(sw, ids[p], (size_t)f, poses[(f + 7 * p) % F], t, 1), "scene frame"))
        return 1;
    }
  for (int p = 0; p < 3; ++p)
    if (check(mvfit_glb_scene_writer_set_shape(sw, ids[p], shapes[p], 3), "scene shape")) return 1;
  if (check(mvfit_glb_scene_writer_finish(sw), "capi_scene_zup.glb")) return 1;
  mvfit_glb_scene_writer_free(sw);
  mvfit_model_free(m);

  /* A strip of 8 quads along x over joints 0 -> 1 -> 2 (joint 2 carries no vertex). */
  enum { NV = 18, NF = 16, NJ = 3 };
  double v[NV][3], w[NV][NJ], rest[NJ][3] = {{0, 0, 0}, {0.4, 0, 0}, {0.8, 0, 0}};
  int32_t faces[NF][3], parents[NJ] = {-1, 0, 1};
  const char *names[NJ] = {"root", "mid", "tip"};
  for (int i = 0; i < 9; ++i)
    for (int s = 0; s < 2; ++s) {
      double *p = v[2 * i + s];
      p[0] = 0.1 * i;
      p[1] = s ? 0.05 : -0.05;
      p[2] = 0;
      const double t = fmin(1.0, fmax(0.0, (p[0] - 0.3) / 0.2)); /* blend around joint 1 */
      w[2 * i + s][0] = 1 - t;
      w[2 * i + s][1] = t;
      w[2 * i + s][2] = 0;
    }
  for (int i = 0; i < 8; ++i) {
    int a = 2 * i, b = a + 1, c = a + 2, d = a + 3;
    faces[2 * i][0] = a, faces[2 * i][1] = c, faces[2 * i][2] = b;
    faces[2 * i + 1][0] = b, faces[2 * i + 1][1] = c, faces[2 * i + 1][2] = d;
  }
  mvfit_skin skin = {&v[0][0], &faces[0][0], &w[0][0], &rest[0][0], parents, names, NV, NF, NJ, 0};
  double sp[2][3 * NJ] = {{0}, {0, 0, 0.3, 0, 0, 0.9, 0, 0, 0}}, st[2][3] = {{0}, {0, 0.1, 0}};
  if (check(mvfit_glb_write(path(dir, "capi_custom_skin.glb"), &skin, &sp[0][0], &st[0][0], 2, NULL),
            "capi_custom_skin.glb"))
    return 1;
  printf("write_glbs: 4 files in %s\n", dir);
  return 0;
}
