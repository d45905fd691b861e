/*
 * mvfit/triangulate.h - confidence-weighted multi-view triangulation.
 *
 * Each keypoint is triangulated independently (paper Eq. 1): its observation in
 * view v, undistorted to normalized coordinates (x_v, y_v) with confidence w_v,
 * contributes the rows w_v (x_v P_v[2] - P_v[0]) and w_v (y_v P_v[2] - P_v[1]),
 * P_v = [R_v | t_v]; the point is the right singular vector of the smallest
 * singular value, dehomogenized. Views below min_confidence do not contribute.
 *
 * Keypoints are laid out [view][keypoint][x, y, confidence], pixels, view v being
 * camera v of the rig. An observation whose confidence is <= 0, NaN, or whose x/y
 * is not finite, is absent (OpenPose writes 0, 0, 0 for "not detected").
 *
 * A keypoint that cannot be triangulated is never a zero point: its position is
 * NaN and its status says why (mvfit_triangulate_status).
 */
#ifndef MVFIT_TRIANGULATE_H
#define MVFIT_TRIANGULATE_H

#include "common.h"
#include "camera.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Most views a triangulation accepts (view_mask is 64 bits). */
#define MVFIT_TRIANGULATE_MAX_VIEWS 64

typedef struct mvfit_triangulate_options {
  unsigned int version;       /* MVFIT_TRIANGULATE_OPTIONS_VERSION */
  /* Fewest contributing views for a point (>= 2; default 2). */
  int32_t min_views;
  /* Views with confidence < min_confidence do not contribute (default 0.05: drops
   * OpenPose's near-zero "not found" detections; the weighting handles the rest). */
  double min_confidence;
  /* 1 (default): rows weighted by confidence (paper Eq. 1). 0: every contributing
   * view weighted 1 (ablation / classic DLT). */
  int32_t weighted;
  /* 1: robust mode. While the worst reprojection error of the views used exceeds
   * robust_threshold_px and more than min_views views remain, drop one view - the one
   * whose removal leaves the smallest worst error among the others - and re-solve
   * (at most V - min_views drops). If even min_views views disagree by more than the
   * threshold the point is MVFIT_TRI_INCONSISTENT. Default 1: gross detector errors (a
   * confident point on the wrong limb or person) are common, and the mode is neutral
   * on clean data. 0: off (plain weighted DLT). */
  int32_t robust;
  /* Robust-mode threshold in pixels (default 15, see docs/calibration.md). */
  double robust_threshold_px;
  /* Rays closer than this angle (degrees) in every pair of contributing views
   * leave the depth undetermined: MVFIT_TRI_DEGENERATE (default 1). */
  double min_ray_angle_deg;
} mvfit_triangulate_options;

#define MVFIT_TRIANGULATE_OPTIONS_VERSION 1
#define MVFIT_TRIANGULATE_OPTIONS_INIT {MVFIT_TRIANGULATE_OPTIONS_VERSION, 2, 0.05, 1, 1, 15.0, 1.0}

/* Initialises *opts to the defaults of `version`. MVFIT_EVERSION if unknown. */
MVFIT_EXTERN int mvfit_triangulate_options_init(mvfit_triangulate_options *opts,
                                                unsigned int version);

typedef enum mvfit_triangulate_status {
  MVFIT_TRI_OK = 0,            /* triangulated */
  MVFIT_TRI_MISSING = 1,       /* fewer than min_views views above min_confidence */
  MVFIT_TRI_DEGENERATE = 2,    /* rays (near) parallel or coincident: depth undetermined */
  MVFIT_TRI_BEHIND_CAMERA = 3, /* the solution is not in front of every contributing camera */
  MVFIT_TRI_INCONSISTENT = 4,  /* robust mode: no min_views views agree within the threshold */
  MVFIT_TRI_STATUS_FORCE32 = 0x7FFFFFFF
} mvfit_triangulate_status;

/* Per-keypoint diagnostics (32 bytes). */
typedef struct mvfit_triangulated_info {
  double confidence;      /* mean confidence of the views used; 0 unless MVFIT_TRI_OK */
  double reproj_error_px; /* mean reprojection error (pixels, with distortion) over the
                             views used; NaN unless MVFIT_TRI_OK */
  uint64_t view_mask;     /* bit v set: view v was used (after robust rejection); for
                             a status other than OK, the views that were considered */
  uint32_t views_used;    /* number of bits set in view_mask */
  int32_t status;         /* an mvfit_triangulate_status */
} mvfit_triangulated_info;

/* Triangulates a frame. keypoints: [num_views][num_keypoints][x, y, confidence];
 * num_views must equal the rig's camera count (<= MVFIT_TRIANGULATE_MAX_VIEWS).
 * out_points: [num_keypoints][x, y, z] metres (NaN where status != MVFIT_TRI_OK);
 * out_info: [num_keypoints] or NULL. capacity: keypoints the out buffers hold;
 * < num_keypoints: MVFIT_EBUFSIZE (nothing written). options NULL: defaults.
 * Allocates a workspace per call; use an mvfit_triangulator for many frames.
 * Thread-safe (the rig is only read). */
MVFIT_EXTERN int mvfit_triangulate(double *out_points, mvfit_triangulated_info *out_info,
                                   size_t capacity, const mvfit_rig *rig,
                                   const double *keypoints, size_t num_views,
                                   size_t num_keypoints,
                                   const mvfit_triangulate_options *options);

/* A reusable triangulator: holds a copy of the rig's cameras and a workspace, so
 * mvfit_triangulator_run allocates nothing. One thread at a time per handle. */
typedef struct mvfit_triangulator mvfit_triangulator;

/* Creates a triangulator for `rig` (copied: the rig may be freed afterwards).
 * options NULL: defaults. Invalid options: MVFIT_EINVAL / MVFIT_EVERSION. */
MVFIT_EXTERN int mvfit_triangulator_new(mvfit_triangulator **out, const mvfit_rig *rig,
                                        const mvfit_triangulate_options *options);

/* Replaces the options (validated as in _new). */
MVFIT_EXTERN int mvfit_triangulator_set_options(mvfit_triangulator *tri,
                                                const mvfit_triangulate_options *options);

/* As mvfit_triangulate, with the triangulator's rig and options. */
MVFIT_EXTERN int mvfit_triangulator_run(double *out_points, mvfit_triangulated_info *out_info,
                                        size_t capacity, mvfit_triangulator *tri,
                                        const double *keypoints, size_t num_views,
                                        size_t num_keypoints);

/* Releases a triangulator. NULL: nothing happens. */
MVFIT_EXTERN void mvfit_triangulator_free(mvfit_triangulator *tri);

#ifdef __cplusplus
}
#endif

#endif /* MVFIT_TRIANGULATE_H */
