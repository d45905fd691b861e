/* A whole-body scene for the hand tests and bench/hands: a pose generator
 * (a step with bent elbows, curled fingers moving over time), noisy
 * projection into a rig and per-part keypoint errors. C API only. Include
 * after <mvfit/mvfit.h>; `fail_scene` (a printf-like abort) must be defined. */
#ifndef MVFIT_TESTS_HANDS_SCENE_H
#define MVFIT_TESTS_HANDS_SCENE_H

#include <math.h>
#include <stdio.h>
#include <stdint.h>
#include <string.h>

static inline double scene_uniform(uint64_t *s) {
  *s = *s * 6364136223846793005ULL + 1442695040888963407ULL;
  return ((double)(*s >> 11) + 0.5) / 9007199254740992.0;
}
static inline double scene_gauss(uint64_t *s) {
  const double u = scene_uniform(s);
  return sqrt(-2.0 * log(u)) * cos(6.283185307179586 * scene_uniform(s));
}

/* The pose at time t (s) for a model of nj joints (24: body only; 52: SMPL-H's
 * order). curl: the fingers' mean bend per joint (rad, towards the palm: -z on
 * the left hand, +z on the right), each finger moving about it with its own
 * phase; turn: the global yaw. */
static inline void scene_pose(double *pose, int nj, double curl, double turn, double t) {
  memset(pose, 0, sizeof(double) * 3 * (size_t)nj);
  pose[1] = turn;
  pose[3 * 1] = -0.3 + 0.3 * sin(t), pose[3 * 2] = 0.2 - 0.3 * sin(t);     /* hips */
  pose[3 * 4] = 0.4 + 0.2 * sin(t + 1.0), pose[3 * 5] = 0.2 + 0.2 * sin(t); /* knees */
  pose[3 * 16 + 2] = -0.9 + 0.2 * sin(0.7 * t), pose[3 * 17 + 2] = 0.9;    /* arms down from the T */
  pose[3 * 18 + 1] = -0.7 + 0.3 * sin(1.3 * t), pose[3 * 19 + 1] = 0.5;    /* elbows */
  pose[3 * 20] = 0.3 * cos(t), pose[3 * 21] = -0.2;                         /* wrists */
  if (nj < 52) return;
  for (int j = 22; j < 52; ++j) {
    const int left = j < 37, finger = (j - 22) % 15 / 3, seg = (j - 22) % 3;
    const double s = left ? -1.0 : 1.0, c = curl * (1.0 + 0.5 * sin(2.0 * t + finger));
    if (finger == 4) { /* thumb: across the palm */
      pose[3 * j + 1] = s * 0.3 * c;
      pose[3 * j + 2] = s * 0.4 * c;
    } else {
      pose[3 * j + 2] = s * c * (1.0 + 0.3 * finger - 0.2 * seg);
    }
  }
}

/* obs [views][k][x, y, c]: the truth's k keypoints projected with Gaussian
 * noise of sigma px, confidence 0.9; a NaN (unattached) row is absent. */
static inline void scene_observe(double *obs, const mvfit_rig *rig, size_t views, const double *truth, size_t k,
                                 double sigma, uint64_t *rng) {
  for (size_t v = 0; v < views; ++v)
    for (size_t i = 0; i < k; ++i) {
      double *o = obs + (v * k + i) * 3;
      if (isnan(truth[3 * i])) {
        o[0] = o[1] = o[2] = 0.0;
        continue;
      }
      if (mvfit_rig_project(o, NULL, rig, v, truth + 3 * i, 1) != MVFIT_OK) fail_scene("project: %s", mvfit_error_last()->message);
      o[0] += sigma * scene_gauss(rng);
      o[1] += sigma * scene_gauss(rng);
      o[2] = 0.9;
    }
}

/* Mean distance (m) of keypoints from..to-1 where both are present (NaN: none). */
static inline double scene_error(const double *a, const double *b, int from, int to) {
  double s = 0;
  int n = 0;
  for (int k = from; k < to; ++k) {
    if (isnan(b[3 * k]) || isnan(a[3 * k])) continue;
    s += sqrt(pow(a[3 * k] - b[3 * k], 2) + pow(a[3 * k + 1] - b[3 * k + 1], 2) + pow(a[3 * k + 2] - b[3 * k + 2], 2));
    ++n;
  }
  return n ? s / n : NAN;
}

/* BODY_25_HANDS_FACE's fingers: the hand points past the roots (25 and 46). */
static inline double scene_finger_error(const double *a, const double *b) {
  return 0.5 * (scene_error(a, b, 26, 46) + scene_error(a, b, 47, 67));
}

/* SMPL-H's scene pose on SMPL-X's 55 joints (the hands from 25 instead of 22;
 * jaw and eyes at rest). pose has 3 * 55 values. */
static inline void scene_pose_smplx(double *pose, double curl, double turn, double t) {
  double h[3 * 52];
  scene_pose(h, 52, curl, turn, t);
  memset(pose, 0, sizeof(double) * 3 * 55);
  memcpy(pose, h, sizeof(double) * 3 * 22);
  memcpy(pose + 3 * 25, h + 3 * 22, sizeof(double) * 3 * 30);
}

/* The face rows (first..first+69) of a truth: the 70 landmarks face_0..face_69
 * of the mesh shaped with expression (ne values) and posed, each the weighted
 * sum of its triangle's vertices (a vertex landmark: that vertex); NaN for a
 * landmark the model lacks (the official SMPL-X has no pupils). verts: room
 * for the model's vertices. Returns 0, or -1 (a call failed: mvfit_error_last). */
static inline int scene_face_truth(double *truth, int first, double *verts, size_t verts_capacity,
                                   const mvfit_model *m, const double *betas, size_t nb, const double *expr,
                                   size_t ne, const double *pose, const double *trans) {
  if (mvfit_model_forward_expression(verts, verts_capacity, NULL, 0, m, betas, nb, expr, ne, pose, trans) != MVFIT_OK)
    return -1;
  for (int i = 0; i < 70; ++i) {
    char name[32];
    int32_t idx = -1, tri[3];
    double w[3];
    double *t = truth + 3 * (first + i);
    snprintf(name, sizeof name, "face_%d", i);
    if (mvfit_model_landmark_find(m, name, &idx) != MVFIT_OK) {
      t[0] = t[1] = t[2] = NAN;
      continue;
    }
    if (mvfit_model_landmark_triangle(tri, w, m, (size_t)idx) != MVFIT_OK) return -1;
    for (int c = 0; c < 3; ++c)
      t[c] = w[0] * verts[3 * tri[0] + c] + w[1] * verts[3 * tri[1] + c] + w[2] * verts[3 * tri[2] + c];
  }
  return 0;
}

#endif
