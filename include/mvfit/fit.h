/*
 * mvfit/fit.h - fitting the body model to multi-view keypoints.
 *
 * A fitter triangulates 2D keypoints (or takes 3D ones), initializes the body
 * from the torso, runs stage 1 (bone orientations, pose only; the paper's BOC)
 * and stage 2 (shape, pose and translation against the keypoints) with Ipopt,
 * and keeps the state of a sequence (warm start, temporal term, shape held after
 * N frames). See docs/fitting.md for the energies, units, priors, joint limits
 * and every parameter.
 *
 * Units and conventions: metres; pose is 3J axis-angle values in the model's
 * joint order (J = mvfit_model_num_joints: 72 values for SMPL's 24 joints;
 * pose[0..2] = global orientation about the root joint); the model is
 * v = R(pose[0..2]) (v0 - J0) + J0 + trans, J0 the rest root joint.
 *
 * Thread-safety: a model may be shared by any number of fitters in any threads;
 * a fitter (and the results it owns) is used by one thread at a time; result
 * handles returned to the caller are independent and may move between threads.
 */
#ifndef MVFIT_FIT_H
#define MVFIT_FIT_H

#include "common.h"
#include "model.h"
#include "camera.h"
#include "layout.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct mvfit_fitter mvfit_fitter;
typedef struct mvfit_fit_result mvfit_fit_result;

/* ---- options (creation time) ---- */

typedef struct mvfit_fitter_options {
  unsigned int version;          /* MVFIT_FITTER_OPTIONS_VERSION */
  int32_t num_betas;             /* shape coefficients fitted (default 10; clipped to the
                                    model's count; 0 = mean shape only) */
  int32_t use_boc;               /* 1 (default): run stage 1; 0: stage 2 from the init */
  int32_t use_confidence;        /* 1 (default): weight triangulation and terms by confidence */
  int32_t robust_triangulation;  /* 1 (default): drop views beyond the reprojection threshold */
  int32_t warm_start;            /* 1 (default): start each frame from the previous result */
  int32_t shape_frames;          /* > 0: average beta over the first N frames, then hold it */
  int32_t limited_memory;        /* 1: Ipopt L-BFGS instead of Gauss-Newton Hessians (default 0) */
  int32_t print_level;           /* Ipopt print level (default 0: silent) */
} mvfit_fitter_options;

#define MVFIT_FITTER_OPTIONS_VERSION 1
#define MVFIT_FITTER_OPTIONS_INIT {MVFIT_FITTER_OPTIONS_VERSION, 10, 1, 1, 1, 1, 0, 0, 0}

/* Initialises *opts to the defaults of `version`. MVFIT_EVERSION if unknown,
 * MVFIT_EINVAL if opts is NULL. */
MVFIT_EXTERN int mvfit_fitter_options_init(mvfit_fitter_options *opts, unsigned int version);

/* ---- parameters (any time, by pinned number) ---- */

typedef enum mvfit_fit_param {
  MVFIT_PARAM_STAGE1_POSE_PRIOR = 0,   /* lambda_theta, stage 1 (default 1) */
  MVFIT_PARAM_STAGE1_BONE = 1,         /* lambda_bone (default 100) */
  MVFIT_PARAM_STAGE2_POSE_PRIOR = 2,   /* lambda_theta, stage 2 (default 5) */
  MVFIT_PARAM_STAGE2_SHAPE = 3,        /* lambda_beta (default 300) */
  MVFIT_PARAM_STAGE2_KEYPOINTS = 4,    /* lambda_J, per mm^2 (default 1; > 0) */
  MVFIT_PARAM_TEMPORAL_POSE = 5,       /* per rad^2 of pose change (default 0 = off) */
  MVFIT_PARAM_TEMPORAL_TRANS = 6,      /* per mm^2 of translation change (default 0) */
  MVFIT_PARAM_SHAPE_BOUND = 7,         /* |beta_i| <= bound (default 3) */
  MVFIT_PARAM_TOL = 8,                 /* Ipopt tol (default 1e-6) */
  MVFIT_PARAM_ACCEPTABLE_TOL = 9,      /* Ipopt acceptable_tol (default 1, scaled objective) */
  MVFIT_PARAM_ACCEPTABLE_ITER = 10,    /* Ipopt acceptable_iter (default 1) */
  MVFIT_PARAM_MAX_ITER_STAGE1 = 11,    /* default 60 */
  MVFIT_PARAM_MAX_ITER_STAGE2 = 12,    /* default 60 */
  MVFIT_PARAM_MAX_CPU_TIME = 13,       /* seconds per stage (default 10; wall-clock: docs/fitting.md) */
  MVFIT_PARAM_MIN_CONFIDENCE = 14,     /* 2D detections below are ignored (default 0.05) */
  MVFIT_PARAM_ROBUST_THRESHOLD_PX = 15,/* robust triangulation threshold (default 15) */
  MVFIT_PARAM_USE_BOC = 16,            /* 0/1, as in the options */
  MVFIT_PARAM_USE_CONFIDENCE = 17,     /* 0/1 */
  MVFIT_PARAM_ROBUST_TRIANGULATION = 18, /* 0/1 */
  MVFIT_PARAM_WARM_START = 19,         /* 0/1 */
  MVFIT_PARAM_BOC_WHEN_WARM = 20,      /* 0/1: run stage 1 on warm frames too (default 0) */
  MVFIT_PARAM_SHAPE_FRAMES = 21,       /* integer >= 0 */
  MVFIT_PARAM_LIMITED_MEMORY = 22,     /* 0/1 */
  MVFIT_PARAM_PRINT_LEVEL = 23,        /* integer 0..12 */
  MVFIT_PARAM_ACCEPTABLE_OBJ_CHANGE = 24, /* Ipopt acceptable_obj_change_tol (default 1e-4) */
  MVFIT_PARAM_WARM_MULTIPLIERS = 25,   /* 0/1: warm frames reuse the last bound multipliers (default 1) */
  MVFIT_PARAM_WARM_MU_INIT = 26,       /* Ipopt mu_init of such warm starts (default 1e-6) */
  MVFIT_PARAM_PRESOLVE_ITER = 27,      /* LM pre-solve iterations before Ipopt (default 15; 0 = off) */
  MVFIT_PARAM_PRESOLVE_TOL = 28,       /* LM pre-solve stops below this relative decrease (default 1e-4) */
  MVFIT_PARAM_STAGE2_REPROJECTION = 29, /* stage 2 weight per px^2 of 2D reprojection error and view,
                                          2D fits only (default 0: off; docs/fitting.md) */
  MVFIT_PARAM_REPROJECTION_SIGMA_PX = 30, /* scale of its Cauchy loss, pixels (default 8; 0: squares) */
  /* The face stage (docs/fitting.md, "Face"): jaw and expression from the face keypoints, after the
   * body, on models with a jaw joint or expression directions (SMPL-X). */
  MVFIT_PARAM_FACE = 31,               /* 0/1: run it (default 1); 0: face keypoints join the body stages */
  MVFIT_PARAM_FACE_EXPRESSIONS = 32,   /* expression coefficients fitted, integer 0..100 (default 10;
                                          at most the model's: mvfit_model_num_expression) */
  MVFIT_PARAM_FACE_EXPRESSION_PRIOR = 33, /* lambda_psi per unit psi^2 (unit-variance PCA scores),
                                             against lambda_J's mm^2 (default 3) */
  MVFIT_PARAM_FACE_EYES = 34,          /* 0/1: also fit the eye joints (default 0) */
  /* Experimental range: may change between minor versions. */
  MVFIT_PARAM_EXPERIMENTAL_BEGIN = 1000,
  MVFIT_PARAM_EXP_REUSE_SOLVER = 1000, /* 0/1: ReOptimizeTNLP on a kept Ipopt application (default 0) */
  MVFIT_PARAM_EXP_DENSE_SOLVER = 1001, /* 0/1: dense linear solver (default 1); 0 = MUMPS, serialized */
  MVFIT_PARAM_EXP_PRESOLVE_CERTIFY = 1002, /* 0/1: a converged pre-solve that passes Ipopt's acceptable
                                              test is the stage's answer, Ipopt not run (default 1) */
  MVFIT_FIT_PARAM_FORCE32 = 0x7FFFFFFF
} mvfit_fit_param;

/* Sets a parameter. Integer and 0/1 parameters need integral values.
 * MVFIT_EINVAL: NULL fitter, unknown param, value outside its bounds or NaN.
 * Changing a parameter keeps the sequence state (reset explicitly if wanted). */
MVFIT_EXTERN int mvfit_fitter_set_param(mvfit_fitter *fitter, int param, double value);
/* Reads a parameter into *out. */
MVFIT_EXTERN int mvfit_fitter_get_param(double *out, const mvfit_fitter *fitter, int param);
/* The accepted range of a parameter, inclusive (either pointer may be NULL). */
MVFIT_EXTERN int mvfit_fitter_param_bounds(double *out_lower, double *out_upper, int param);

/* ---- the fitter ---- */

/* Creates a fitter for `model` (which it keeps alive: the model handle may be
 * freed first). options NULL = defaults. The layout is the model's J joints
 * until mvfit_fitter_set_layout. MVFIT_EVERSION, MVFIT_EINVAL. */
MVFIT_EXTERN int mvfit_fitter_new(mvfit_fitter **out, const mvfit_model *model,
                                  const mvfit_fitter_options *options);

/* Frees a fitter and the result it owns. NULL: nothing happens. */
MVFIT_EXTERN void mvfit_fitter_free(mvfit_fitter *fitter);

/* Binds a keypoint layout (copied) to the fitter's model; keypoints needing a
 * landmark the model lacks are ignored (a warning is logged). Resets the
 * sequence. MVFIT_EINVAL if the layout names a joint index the model does not
 * have. */
MVFIT_EXTERN int mvfit_fitter_set_layout(mvfit_fitter *fitter, const mvfit_layout *layout);

/* Number of keypoints the fitter expects (the layout's size). */
MVFIT_EXTERN int mvfit_fitter_num_keypoints(size_t *out, const mvfit_fitter *fitter);

/* Loads a Gaussian-mixture pose prior in SMPLify's form from a .npz with
 * `means` (K x 69), `covars` (K x 69 x 69) and `weights` (K), on SMPL's 23
 * non-root joints: a model of another skeleton uses it for the joints named as
 * SMPL's (its marginal) and the built-in priors for fingers, jaw and eyes
 * (docs/fitting.md). path NULL restores the default prior (learned from CMU
 * motion capture; docs/fitting.md, "Priors"). MVFIT_EIO, MVFIT_EFORMAT, MVFIT_EMISSING, MVFIT_ESHAPE,
 * MVFIT_ENONFINITE, MVFIT_EINVAL (covariance not SPD, weight <= 0). On failure the
 * previous prior stays. */
MVFIT_EXTERN int mvfit_fitter_load_pose_prior(mvfit_fitter *fitter, const char *path);

/* Forgets the sequence: the next frame is a cold fit and the shape is free. */
MVFIT_EXTERN int mvfit_fitter_reset(mvfit_fitter *fitter);

/* Fits one frame of 2D keypoints: [num_views][num_keypoints][x, y, confidence]
 * (pixels), num_views = the rig's camera count, num_keypoints = the layout's
 * size. Triangulates (confidence-weighted, robust mode as set), then fits.
 * out: NULL, or receives a new result handle (free with mvfit_fit_result_free);
 * either way the fitter keeps the result (mvfit_fitter_last_result).
 * Returns MVFIT_OK when the fit is usable (each stage converged, reached an
 * acceptable level or stopped at an iteration/time limit: see the stage
 * status); MVFIT_ESOLVER when a stage failed (a result with the diagnostics is
 * still produced); with no result: MVFIT_EINVAL (NULL, rig size mismatch),
 * MVFIT_ESHAPE (keypoint count), MVFIT_ENODATA (fewer than three keypoints
 * triangulated, e.g. one view or all keypoints missing). An observation whose
 * confidence is <= 0 or not finite, or whose x/y is not finite, is absent, as
 * in triangulate.h (a 3D fit instead rejects a NaN target with a positive
 * confidence: MVFIT_ENONFINITE). */
MVFIT_EXTERN int mvfit_fitter_fit_2d(mvfit_fit_result **out, mvfit_fitter *fitter,
                                     const mvfit_rig *rig, const double *keypoints,
                                     size_t num_views, size_t num_keypoints);

/* Fits one frame of 3D keypoints: keypoints [num_keypoints][x, y, z] (metres),
 * confidences [num_keypoints] (<= 0: missing; NULL: all 1). Returns and out as
 * for mvfit_fitter_fit_2d. */
MVFIT_EXTERN int mvfit_fitter_fit_3d(mvfit_fit_result **out, mvfit_fitter *fitter,
                                     const double *keypoints, const double *confidences,
                                     size_t num_keypoints);

/* The fitter's last result (borrowed: valid until the next fit, reset, set_layout
 * or free of this fitter). MVFIT_ENODATA if there is none. */
MVFIT_EXTERN int mvfit_fitter_last_result(const mvfit_fit_result **out, const mvfit_fitter *fitter);

/* ---- a layout on the model ---- */

/* A layout's keypoints on the model for given parameters, evaluated as the fit
 * evaluates them (joints and the layout's landmark vertices only, never the
 * whole mesh; joint offsets included): out [K][3] metres, a NaN row where the
 * model cannot attach the keypoint (a missing landmark; no warning is logged
 * here, mvfit_fitter_set_layout logs it once). capacity and
 * *out_count in keypoints; out NULL with capacity 0 asks for the count (then
 * only layout is needed); out_count may be NULL otherwise. betas: num_betas values
 * (<= the model's; the rest are 0; NULL when num_betas is 0); pose (3J) and
 * trans (3) may be NULL for zeros. Returns 0, MVFIT_EINVAL (NULL layout/model,
 * num_betas too large), MVFIT_ENONFINITE, MVFIT_EBUFSIZE (nothing written). */
MVFIT_EXTERN int mvfit_layout_keypoints(double *out, size_t capacity, size_t *out_count,
                                        const mvfit_layout *layout, const mvfit_model *model,
                                        const double *betas, size_t num_betas, const double *pose,
                                        const double *trans);

/* ---- results ---- */

/* Ipopt's ApplicationReturnStatus, pinned. */
typedef enum mvfit_solver_status {
  MVFIT_SOLVER_SUCCEEDED = 0,
  MVFIT_SOLVER_ACCEPTABLE = 1,
  MVFIT_SOLVER_INFEASIBLE = 2,
  MVFIT_SOLVER_STEP_TOO_SMALL = 3,
  MVFIT_SOLVER_DIVERGING = 4,
  MVFIT_SOLVER_USER_STOP = 5,
  MVFIT_SOLVER_FEASIBLE_POINT = 6,
  MVFIT_SOLVER_MAX_ITER = -1,
  MVFIT_SOLVER_RESTORATION_FAILED = -2,
  MVFIT_SOLVER_STEP_ERROR = -3,
  MVFIT_SOLVER_MAX_CPU_TIME = -4,
  MVFIT_SOLVER_INVALID_NUMBER = -13,
  MVFIT_SOLVER_EXCEPTION = -100,
  MVFIT_SOLVER_INTERNAL_ERROR = -199,
  MVFIT_SOLVER_STATUS_FORCE32 = 0x7FFFFFFF
} mvfit_solver_status;

/* Each term's final value, weighted as in the stage's objective. */
typedef struct mvfit_fit_terms {
  double pose_prior;
  double bone;        /* stage 1 */
  double shape;       /* stage 2 */
  double keypoints;   /* stage 2 (mm^2 x lambda_J) */
  double temporal;
} mvfit_fit_terms;

typedef struct mvfit_fit_stage_info {
  int32_t ran;            /* 0: the stage was skipped (BOC off, warm frame, no bones) */
  int32_t status;         /* an mvfit_solver_status (Ipopt's number) */
  int32_t iterations;     /* Ipopt's; 0 when Ipopt did not run: the pre-solve's point already passed its
                             acceptable test (status MVFIT_SOLVER_ACCEPTABLE; EXP_PRESOLVE_CERTIFY) */
  int32_t presolve_iterations; /* of the LM pre-solve before Ipopt (PRESOLVE_ITER; 0: none) */
  double seconds;         /* Ipopt's solve (the pre-solve not included; 0 if Ipopt did not run) */
  double objective;
  mvfit_fit_terms terms;
  const char *status_name; /* "Solve_Succeeded", ...; owned by the result */
} mvfit_fit_stage_info;

typedef struct mvfit_fit_summary {
  double mpjpe;              /* metres: mean |fitted - target| over the keypoints used */
  int32_t keypoints_used;    /* keypoints present (triangulated) and attached */
  int32_t num_betas;
  int32_t warm;              /* 1: started from the previous frame */
  int32_t shape_held;        /* 1: beta was held fixed (sequence mode) */
  double triangulation_seconds;
  double total_seconds;
  mvfit_fit_stage_info stage[2];
} mvfit_fit_summary;

/* Frees a result handle. NULL: nothing happens. */
MVFIT_EXTERN void mvfit_fit_result_free(mvfit_fit_result *result);

/* Parameters: betas (num_betas values; betas_capacity >= num_betas, or betas
 * NULL), pose (72: SMPL's 24 joints), trans (3); any output may be NULL.
 * *out_num_betas (may be NULL) receives num_betas. MVFIT_EBUFSIZE if
 * betas_capacity is too small, or if pose is not NULL and the model has other
 * than 24 joints (nothing is written): read the pose with mvfit_fit_result_pose. */
MVFIT_EXTERN int mvfit_fit_result_params(const mvfit_fit_result *result, double *betas,
                                         size_t betas_capacity, size_t *out_num_betas,
                                         double pose[72], double trans[3]);

/* The fitted pose: out [J][3] axis-angle per joint (the model's joint order,
 * joint 0 the global orientation). capacity and *out_count count joints; out
 * NULL with capacity 0 asks for the count (J). Returns 0, MVFIT_EINVAL (result
 * NULL, out NULL with capacity > 0), MVFIT_EBUFSIZE (capacity < J: *out_count is
 * set, nothing is written). */
MVFIT_EXTERN int mvfit_fit_result_pose(double *out, size_t capacity, size_t *out_count,
                                       const mvfit_fit_result *result);

/* The fitted expression coefficients (SMPL-X's psi, unit-variance PCA scores):
 * out [E], E = the fitter's MVFIT_PARAM_FACE_EXPRESSIONS capped at the model's
 * expression directions (0 on models without them); zeros when the face stage
 * did not run. The mesh, joints and Th of this result include them. Buffer
 * protocol as mvfit_fit_result_pose (capacity and *out_count in values). */
MVFIT_EXTERN int mvfit_fit_result_expression(double *out, size_t capacity, size_t *out_count,
                                             const mvfit_fit_result *result);

/* EasyMocap's convention: Rh = pose[0..2], poses = pose with [0..2] = 0, and Th
 * such that R(Rh) * model(poses, shapes) + Th equals the fit (EasyMocap rotates
 * about the model origin, mvfit about the rest root J0):
 * Th = trans + J0 - R(Rh) J0. Any output may be NULL. poses holds SMPL's 72
 * values: MVFIT_EBUFSIZE for a model of other than 24 joints (take the pose from
 * mvfit_fit_result_pose and zero its first three values). */
MVFIT_EXTERN int mvfit_fit_result_easymocap(const mvfit_fit_result *result, double rh[3],
                                            double th[3], double poses[72]);

/* The same conversion for any parameters (betas: num_betas values; pose: the
 * model's 3J values, of which only the global orientation pose[0..2] is read).
 * MVFIT_EINVAL (NULL, num_betas too large), MVFIT_ENONFINITE (a NaN or Inf input). */
MVFIT_EXTERN int mvfit_params_to_easymocap(double rh[3], double th[3], const mvfit_model *model,
                                           const double *betas, size_t num_betas,
                                           const double *pose, const double trans[3]);

/* Diagnostics. */
MVFIT_EXTERN int mvfit_fit_result_summary(mvfit_fit_summary *out, const mvfit_fit_result *result);

/* Fitted layout keypoints [num_keypoints][3] (rows of unattached keypoints are
 * NaN). capacity in doubles (>= 3 * num_keypoints). *out_count (may be NULL)
 * receives num_keypoints. */
MVFIT_EXTERN int mvfit_fit_result_keypoints(const mvfit_fit_result *result, double *out,
                                            size_t capacity, size_t *out_count);

/* The 3D keypoints fitted against [num_keypoints][3] (NaN where missing) and
 * their confidences (0 = missing); either buffer may be NULL. */
MVFIT_EXTERN int mvfit_fit_result_targets(const mvfit_fit_result *result, double *points,
                                          double *confidences, size_t num_keypoints_capacity,
                                          size_t *out_count);

/* The J posed joints [J][3] (capacity in doubles >= 3J). */
MVFIT_EXTERN int mvfit_fit_result_joints(const mvfit_fit_result *result, double *out,
                                         size_t capacity);

/* The posed mesh [num_vertices][3] (computed on request; capacity in doubles >=
 * 3 * num_vertices). *out_count (may be NULL) receives num_vertices; with out
 * NULL only the count is returned. */
MVFIT_EXTERN int mvfit_fit_result_vertices(const mvfit_fit_result *result, double *out,
                                           size_t capacity, size_t *out_count);

#ifdef __cplusplus
}
#endif

#endif /* MVFIT_FIT_H */
