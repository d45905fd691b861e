/*
 * mvfit/take.h - refining a whole take after the per-frame fits.
 *
 * A take is one person's frames. Each frame is fitted on its own
 * (mvfit_fitter_fit_2d / _fit_3d); the take then solves one sparse nonlinear
 * least-squares problem over all of them (docs/fitting.md, "Take refinement"):
 * one shape for the take, per-frame pose and translation, the 3D keypoints and
 * the 2D detections through each camera with robust losses, the pose prior,
 * the joint limits as bounds, and smoothness of the motion. Frames that could
 * not be fitted are gaps, filled from their neighbours.
 *
 * Frames are appended as they are fitted and can be refined in windows while
 * later frames keep arriving, so a tracker can refine a window behind the live
 * frame; frames already read can be released to bound memory:
 *
 *   mvfit_take_new(&take, fitter, rig, NULL);
 *   for each frame: mvfit_fitter_fit_2d(&r, fitter, rig, kp, V, K);
 *                   mvfit_take_add_frame(take, r, kp, V, K);  (r may be NULL)
 *   mvfit_take_refine(&summary, take, 0, n);     (or windows of it)
 *   mvfit_take_result(&refined, take, i);         (an ordinary fit result)
 *
 * Thread-safety: a take is used by one thread at a time (it runs its own
 * worker threads inside mvfit_take_refine); result handles it returns are
 * independent.
 */
#ifndef MVFIT_TAKE_H
#define MVFIT_TAKE_H

#include "common.h"
#include "camera.h"
#include "fit.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct mvfit_take mvfit_take;

typedef struct mvfit_take_options {
  unsigned int version;   /* MVFIT_TAKE_OPTIONS_VERSION */
  int32_t refine_shape;   /* 1 (default): one shape estimated over the take; 0: the shape
                             stays the mean of the per-frame fits' shapes in the first
                             refined range */
  double fps;             /* frame rate of the take, > 0 (default 30): the smoothness terms
                             are in physical units (per rad/s^2), whatever the rate */
  uint32_t threads;       /* worker threads for the frames (default 0: the hardware's, at most 8) */
  uint32_t reserved_;     /* padding; set to 0 */
} mvfit_take_options;

#define MVFIT_TAKE_OPTIONS_VERSION 1
#define MVFIT_TAKE_OPTIONS_INIT {MVFIT_TAKE_OPTIONS_VERSION, 1, 30.0, 0u, 0u}

/* Initialises *opts to the defaults of `version`. MVFIT_EVERSION if unknown,
 * MVFIT_EINVAL if opts is NULL. */
MVFIT_EXTERN int mvfit_take_options_init(mvfit_take_options *opts, unsigned int version);

/* Refinement weights and limits, by pinned number (mvfit_take_set_param). The
 * weights are per frame and in the per-frame stage 2's units. */
typedef enum mvfit_take_param {
  MVFIT_TAKE_PARAM_POSE_PRIOR = 0,         /* lambda_theta (default 5) */
  MVFIT_TAKE_PARAM_SHAPE = 1,              /* lambda_beta per frame with data (default 100; not
                                              the fitter's STAGE2_SHAPE, 300) */
  MVFIT_TAKE_PARAM_KEYPOINTS = 2,          /* per mm^2 of 3D keypoint error (default 1; > 0), times
                                              KEYPOINTS_WITH_2D for a keypoint seen in the 2D term */
  MVFIT_TAKE_PARAM_KEYPOINT_SIGMA_MM = 3,  /* its Cauchy loss scale (default 40; 0: squares) */
  MVFIT_TAKE_PARAM_REPROJECTION = 4,       /* per px^2 of 2D error and view (default 3; 0: off) */
  MVFIT_TAKE_PARAM_REPROJECTION_SIGMA_PX = 5, /* its Cauchy loss scale (default 8; 0: squares) */
  MVFIT_TAKE_PARAM_POSE_VELOCITY = 6,      /* per (rad/s)^2 of every pose value (default 0) */
  MVFIT_TAKE_PARAM_POSE_ACCELERATION = 7,  /* per (rad/s^2)^2 (default 1e-2) */
  MVFIT_TAKE_PARAM_TRANS_VELOCITY = 8,     /* per (mm/s)^2 of the translation (default 0) */
  MVFIT_TAKE_PARAM_TRANS_ACCELERATION = 9, /* per (mm/s^2)^2 (default 1e-6) */
  MVFIT_TAKE_PARAM_SHAPE_BOUND = 10,       /* |beta_i| <= bound (default 3) */
  MVFIT_TAKE_PARAM_MAX_ITER = 11,          /* Levenberg-Marquardt iterations per reweighting round (default 3) */
  MVFIT_TAKE_PARAM_TOL = 12,               /* stop below this relative decrease (default 1e-4) */
  MVFIT_TAKE_PARAM_IRLS_ROUNDS = 13,       /* rounds of reweighted least squares for the Cauchy losses
                                              (default 3; 0: the losses inside the solver) */
  MVFIT_TAKE_PARAM_LEARN_OFFSETS = 14,     /* 1: learn where the detector puts each kind of offset
                                              keypoint (hips, shoulders, neck) with the take's shape;
                                              0 (default): the layout's offsets (docs/fitting.md) */
  MVFIT_TAKE_PARAM_OFFSET_SIGMA_MM = 15,   /* the learned offsets' prior, per frame (default 5) */
  MVFIT_TAKE_PARAM_OFFSET_BOUND_MM = 16,   /* |learned change| <= bound per axis (default 60) */
  MVFIT_TAKE_PARAM_CUT_SPEED = 17,         /* m/s: per-frame fits whose translation moves faster than
                                              this from the previous fitted frame start a new shot,
                                              and no smoothness term spans the cut (default 12; 0: never) */
  MVFIT_TAKE_PARAM_CUT_TURN = 18,          /* rad/s: likewise for the global orientation (default 25;
                                              0: never) */
  MVFIT_TAKE_PARAM_KEYPOINTS_WITH_2D = 19, /* the 3D term's factor, in [0, 1], for a keypoint whose
                                              detections in two or more views are in the 2D term
                                              (default 0.3: the detections carry most of its data; 1: the
                                              3D term at full weight, as before 2026-12-18) */
  MVFIT_TAKE_PARAM_FORCE32 = 0x7FFFFFFF
} mvfit_take_param;

/* Sets / reads a parameter; the accepted range, inclusive (either bound may be
 * NULL). MVFIT_EINVAL: NULL take, unknown param, value outside its bounds, NaN,
 * a non-integral MAX_ITER. Applies from the next mvfit_take_refine. */
MVFIT_EXTERN int mvfit_take_set_param(mvfit_take *take, int param, double value);
MVFIT_EXTERN int mvfit_take_get_param(double *out, const mvfit_take *take, int param);
MVFIT_EXTERN int mvfit_take_param_bounds(double *out_lower, double *out_upper, int param);

/* Creates a take for the fitter's model, layout, pose prior and shape size
 * (copied now: later changes to the fitter do not reach the take). rig: the
 * cameras of the 2D keypoints given to mvfit_take_add_frame (copied), or NULL
 * for 3D data only (no reprojection term). options NULL = defaults.
 * MVFIT_EINVAL (NULL out or fitter, bad options), MVFIT_EVERSION. */
MVFIT_EXTERN int mvfit_take_new(mvfit_take **out, const mvfit_fitter *fitter, const mvfit_rig *rig,
                                const mvfit_take_options *options);

/* Frees a take. NULL: nothing happens. */
MVFIT_EXTERN void mvfit_take_free(mvfit_take *take);

/* Appends the next frame. fit: its per-frame result (any fit of this take's
 * fitter configuration), or NULL for a frame that could not be fitted (a gap).
 * keypoints: that frame's 2D detections [num_views][num_keypoints][x, y,
 * confidence] (pixels, as given to mvfit_fitter_fit_2d), or NULL; num_views
 * must be the rig's camera count and num_keypoints the layout's size. When the
 * fit came from mvfit_fitter_fit_2d only the views its triangulation kept are
 * used. A fit result whose stages failed counts as a gap.
 * MVFIT_EINVAL (NULL take, keypoints without a rig, a wrong count), MVFIT_ESHAPE
 * (a result of another layout or shape size), MVFIT_ENONFINITE. */
MVFIT_EXTERN int mvfit_take_add_frame(mvfit_take *take, const mvfit_fit_result *fit,
                                      const double *keypoints, size_t num_views, size_t num_keypoints);

/* The frames held: [*out_first, *out_end) (frames are numbered from 0 in the
 * order added; out_first > 0 once frames were released). Either may be NULL. */
MVFIT_EXTERN int mvfit_take_frames(size_t *out_first, size_t *out_end, const mvfit_take *take);

/* What a refinement did. The caller sets `version`; fields of that version are
 * written. */
typedef struct mvfit_take_summary {
  unsigned int version;        /* MVFIT_TAKE_SUMMARY_VERSION */
  int32_t iterations;          /* accepted Levenberg-Marquardt steps */
  int32_t factorizations;      /* numeric factorizations of the sparse normal equations */
  int32_t converged;           /* 1: stopped on the tolerance (or at a minimum); 0: iteration limit */
  int32_t reserved_;
  double objective_before, objective_after;
  double seconds;              /* wall clock */
  double factor_seconds;       /* of it: factorizations (one thread) */
  double eval_seconds;         /* of it: objective and derivative evaluations (all threads) */
} mvfit_take_summary;

#define MVFIT_TAKE_SUMMARY_VERSION 1

/* Refines frames [first, first + count) together; the frames around them
 * (still held) are fixed context for the smoothness terms. The take's shape is
 * refined with them unless it is held (options.refine_shape 0, or
 * mvfit_take_hold_shape). out may be NULL. Not converging is reported in the
 * summary, not as an error. MVFIT_EINVAL (NULL take, a range outside the held
 * frames, count 0), MVFIT_EVERSION (unknown summary version), MVFIT_ENODATA (the
 * range is all gaps and the shape was never estimated). */
MVFIT_EXTERN int mvfit_take_refine(mvfit_take_summary *out, mvfit_take *take, size_t first,
                                   size_t count);

/* From now on the take's shape stays as it is (a live take: estimate it on the
 * first window, then hold it). */
MVFIT_EXTERN int mvfit_take_hold_shape(mvfit_take *take);

/* The take's shape: the one buffer protocol in betas (out NULL with capacity 0
 * asks for the count). */
MVFIT_EXTERN int mvfit_take_betas(double *out, size_t capacity, size_t *out_count,
                                  const mvfit_take *take);

/* Where the take puts each layout keypoint's offset (docs/fitting.md, "Keypoint
 * offsets"): out is K rows (x, y, z) of metres, the offset of the keypoint's
 * first joint source that carries one, in that offset's frame joint's axes —
 * the layout's value, or with MVFIT_TAKE_PARAM_LEARN_OFFSETS the learned one
 * after a refinement; a NaN row for a keypoint without an offset. Capacity
 * and *out_count are in rows (K): the one buffer protocol. */
MVFIT_EXTERN int mvfit_take_keypoint_offsets(double *out, size_t capacity, size_t *out_count,
                                             const mvfit_take *take);

/* Frame `frame`'s current estimate as a new result handle (free with
 * mvfit_fit_result_free): the take's parameters, the fitted keypoints and
 * their error against that frame's own targets, and the per-frame fit's
 * diagnostics. For a gap frame the summary shows keypoints_used 0 and the
 * keypoints/joints/vertices are those of the filled pose. MVFIT_EINVAL (NULL,
 * a frame not held). */
MVFIT_EXTERN int mvfit_take_result(mvfit_fit_result **out, mvfit_take *take, size_t frame);

/* Drops the frames before `before` but the last two (kept as smoothness
 * context), so a long take runs in bounded memory. Their results can no longer
 * be read. */
MVFIT_EXTERN int mvfit_take_release(mvfit_take *take, size_t before);

#ifdef __cplusplus
}
#endif

#endif /* MVFIT_TAKE_H */
