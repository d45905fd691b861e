/*
 * mvfit/offsets.h - shift vectors (the paper's per-joint offsets, section 3):
 * ground truth, joint maps, and per-point offsets learned from them.
 *
 * A fit reports points: the model's J joints (24 for SMPL) and the layout's K
 * keypoints, here always one array of J + K rows [x, y, z] (metres), the joints
 * first, keypoint k at row J + k; a NaN row is a point the fit does not have.
 * Offsets ride on SMPL's body joints (named and numbered as SMPL's; SMPL-H and
 * SMPL-X share joints 0..21): a finger's point rides on the nearest of them.
 * Ground truth annotates other spots (a dataset's "hip" is rarely SMPL's hip
 * joint). An offset per reported point, expressed in the frame of the joint
 * that point rides on (it moves and rotates with the bone), learned from
 * frames with ground truth as the mean of R_c^T (truth - fitted), and added
 * back as fitted + R_c offset, moves the reported points to where the dataset
 * puts them. Offsets change reported points only, never the fit.
 * docs/offsets.md gives the file formats, the frame rules and the protocol
 * (learn on the first frames, report on the rest and on other people).
 *
 * Points are named "joint:<SMPL joint name>" (pelvis, left_hip, ...) or
 * "keypoint:<layout keypoint name>" (LHip, ...).
 *
 * Thread-safety: truth, joint-map and offsets handles are immutable once
 * created; they may be shared by any number of threads. Strings they return
 * live as long as the handle.
 */
#ifndef MVFIT_OFFSETS_H
#define MVFIT_OFFSETS_H

#include "common.h"
#include "model.h"
#include "layout.h"
#include "fit.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- ground truth ---- */

typedef struct mvfit_truth mvfit_truth;

typedef enum mvfit_truth_format {
  MVFIT_TRUTH_AUTO = 0,   /* by the file name: .json or .csv */
  MVFIT_TRUTH_JSON = 1,   /* {"joints": [...], "units": "m", "up": "z", "frames": [{"<id>": [[x, y, z], ...]}]} */
  MVFIT_TRUTH_CSV = 2,    /* "frame,joint,x,y,z" or "frame,person,joint,x,y,z" rows */
  MVFIT_TRUTH_FORMAT_FORCE32 = 0x7FFFFFFF
} mvfit_truth_format;

#define MVFIT_TRUTH_LOAD_OPTIONS_VERSION 1

typedef struct mvfit_truth_load_options {
  unsigned int version;   /* MVFIT_TRUTH_LOAD_OPTIONS_VERSION */
  int32_t format;         /* an mvfit_truth_format; default AUTO */
} mvfit_truth_load_options;

#define MVFIT_TRUTH_LOAD_OPTIONS_INIT {MVFIT_TRUTH_LOAD_OPTIONS_VERSION, MVFIT_TRUTH_AUTO}

/* Initializes *opts to the defaults of `version`.
 * Returns 0, MVFIT_EINVAL (NULL), MVFIT_EVERSION. */
MVFIT_EXTERN int mvfit_truth_load_options_init(mvfit_truth_load_options *opts, unsigned int version);

/* Reads a ground-truth file (docs/offsets.md); positions are converted to
 * metres. *out receives a new handle (free with mvfit_truth_free). opts NULL =
 * defaults. Returns 0 or, with a message naming the file and the spot:
 * MVFIT_EINVAL (NULL), MVFIT_EVERSION, MVFIT_EIO (cannot read), MVFIT_EFORMAT
 * (syntax, structure, unknown extension, a duplicate joint or row),
 * MVFIT_ETRUNCATED, MVFIT_EMISSING ("joints", "units" or "frames" absent),
 * MVFIT_ESHAPE (a person without one [x, y, z] row per joint, a CSV row with
 * the wrong column count), MVFIT_ENONFINITE (NaN, Inf), MVFIT_EUNITS (units
 * other than m, cm, mm), MVFIT_ENODATA (no frame, or nobody annotated). */
MVFIT_EXTERN int mvfit_truth_load(mvfit_truth **out, const char *path,
                                  const mvfit_truth_load_options *opts);

/* Frees a truth handle. If truth is NULL nothing occurs. */
MVFIT_EXTERN void mvfit_truth_free(mvfit_truth *truth);

/* Sizes: annotated joints J, people. Return 0 or MVFIT_EINVAL. */
MVFIT_EXTERN int mvfit_truth_num_joints(size_t *out, const mvfit_truth *truth);
MVFIT_EXTERN int mvfit_truth_num_people(size_t *out, const mvfit_truth *truth);

/* *out = name of joint `index` / id of person `index` (owned by the handle).
 * Returns 0 or MVFIT_EINVAL (NULL, index out of range). */
MVFIT_EXTERN int mvfit_truth_joint_name(const char **out, const mvfit_truth *truth, size_t index);
MVFIT_EXTERN int mvfit_truth_person_id(const char **out, const mvfit_truth *truth, size_t index);

/* The frame numbers covered: first .. end - 1 (JSON: first_frame, default 0,
 * plus the list index; CSV: the smallest to the largest number). *out_up
 * (may be NULL) receives the file's up axis ("z", "-y", ...; "" if not given).
 * Any output may be NULL. Returns 0 or MVFIT_EINVAL. */
MVFIT_EXTERN int mvfit_truth_frames(int64_t *out_first, int64_t *out_end, const char **out_up,
                                    const mvfit_truth *truth);

/* Person `person`'s joints in frame number `frame`: [J][x, y, z] metres;
 * capacity and *out_count in rows (J). A joint not annotated, a frame outside
 * the take or a person absent from it give NaN rows (not an error).
 * out NULL and capacity 0 ask for the count. Returns 0, MVFIT_EINVAL (NULL),
 * MVFIT_ENOTFOUND (no such person id), MVFIT_EBUFSIZE. */
MVFIT_EXTERN int mvfit_truth_points(double *out, size_t capacity, size_t *out_count,
                                    const mvfit_truth *truth, int64_t frame, const char *person);

/* ---- joint maps ---- */

/* Which fitted point stands for each ground-truth joint: one point (its offset
 * can be learned) or the midpoint of two (scored from its two ends). */
typedef struct mvfit_joint_map mvfit_joint_map;

/* Built-in maps, case-insensitive: "shelf" (Shelf's 15 joints on SMPL joints,
 * pelvis = midpoint of the hip joints as Shelf annotates it),
 * "shelf_pelvis_joint" (the same with the pelvis joint), "shelf_body25"
 * (BODY_25 keypoints where the layout has one). docs/offsets.md lists them.
 * Returns 0, MVFIT_EINVAL (NULL), MVFIT_ENOTFOUND (unknown name; the message
 * lists the names). */
MVFIT_EXTERN int mvfit_joint_map_builtin(mvfit_joint_map **out, const char *name);

/* Name of built-in map i (0-based), or NULL past the last. Static storage. */
MVFIT_EXTERN const char *mvfit_joint_map_builtin_name(size_t i);

/* Reads a joint-map file ({"format": "mvfit-joint-map-1", "joints": [{"truth":
 * "pelvis", "point": "joint:pelvis"} or {"truth": ..., "midpoint": [a, b]}]}).
 * Returns 0, MVFIT_EINVAL (NULL; an empty map, a joint or point mapped twice),
 * MVFIT_EIO, MVFIT_EFORMAT, MVFIT_ETRUNCATED, MVFIT_EMISSING, MVFIT_ESHAPE,
 * MVFIT_ENOTFOUND (a joint name that is not SMPL's). Keypoint names are checked
 * against a layout when the map is used. */
MVFIT_EXTERN int mvfit_joint_map_load(mvfit_joint_map **out, const char *path);

/* Creates a map from arrays of `count` entries: entry i maps the ground-truth
 * joint truth_names[i] to the point points_a[i] ("joint:..." / "keypoint:..."),
 * or to the midpoint of points_a[i] and points_b[i] when points_b is not NULL
 * and points_b[i] is not NULL. name NULL means "custom". Returns 0 or the codes
 * of mvfit_joint_map_load (MVFIT_EINVAL, MVFIT_ENOTFOUND). */
MVFIT_EXTERN int mvfit_joint_map_new(mvfit_joint_map **out, const char *name,
                                     const char *const *truth_names, const char *const *points_a,
                                     const char *const *points_b, size_t count);

/* Frees a map. If map is NULL nothing occurs. */
MVFIT_EXTERN void mvfit_joint_map_free(mvfit_joint_map *map);

/* Entries and the ground-truth joint entry `index` stands for (owned by the
 * map). Return 0 or MVFIT_EINVAL. */
MVFIT_EXTERN int mvfit_joint_map_num_entries(size_t *out, const mvfit_joint_map *map);
MVFIT_EXTERN int mvfit_joint_map_truth_name(const char **out, const mvfit_joint_map *map, size_t index);

/* The mapped points, one row per entry in map order [x, y, z] (a midpoint is
 * the mean of its ends; NaN where an end is NaN), from reported points
 * [num_points][3] = SMPL's 24 joints + the layout's keypoints (layout NULL when
 * the map names no keypoint; then num_points = 24). capacity and *out_count in rows.
 * Returns 0, MVFIT_EINVAL (NULL, num_points != 24 + K, a keypoint without a
 * layout), MVFIT_ENOTFOUND (a keypoint the layout lacks), MVFIT_EBUFSIZE. */
MVFIT_EXTERN int mvfit_joint_map_points(double *out, size_t capacity, size_t *out_count,
                                        const mvfit_joint_map *map, const mvfit_layout *layout,
                                        const double *points, size_t num_points);

/* ---- offsets ---- */

typedef struct mvfit_offsets mvfit_offsets;

#define MVFIT_OFFSET_SAMPLES_VERSION 1

/* Fitted frames paired with their ground truth, as a struct of arrays (the
 * library copies nothing it keeps). NaN marks a missing fitted point or a joint
 * not annotated; a frame without a usable pair is skipped. */
typedef struct mvfit_offset_samples {
  unsigned int version;                 /* MVFIT_OFFSET_SAMPLES_VERSION */
  uint32_t reserved_;                   /* padding; set to 0 */
  size_t num_frames;                    /* F */
  size_t num_points;                    /* J + K (the model's joints, the layout's keypoints) */
  const double *poses;                  /* [F][3J] the fits' pose parameters */
  const double *points;                 /* [F][num_points][3] reported points */
  size_t num_truth_joints;              /* J */
  const char *const *truth_joint_names; /* J names (the map's "truth" names) */
  const double *truth;                  /* [F][J][3] ground truth, metres */
} mvfit_offset_samples;

#define MVFIT_OFFSET_SAMPLES_INIT {MVFIT_OFFSET_SAMPLES_VERSION, 0u, 0, 0, NULL, NULL, 0, NULL, NULL}

#define MVFIT_OFFSETS_LEARN_OPTIONS_VERSION 1

typedef struct mvfit_offsets_learn_options {
  unsigned int version;   /* MVFIT_OFFSETS_LEARN_OPTIONS_VERSION */
  int32_t median;         /* 1: component-wise median instead of the mean (default 0, the paper's) */
  size_t min_samples;     /* fewer paired frames: the point's offset stays zero (default 1) */
  const char *note;       /* provenance kept in the offsets file (copied); NULL = none */
} mvfit_offsets_learn_options;

#define MVFIT_OFFSETS_LEARN_OPTIONS_INIT {MVFIT_OFFSETS_LEARN_OPTIONS_VERSION, 0, 1, NULL}

/* Initializes *opts / *samples to the defaults of `version`.
 * Return 0, MVFIT_EINVAL (NULL), MVFIT_EVERSION. */
MVFIT_EXTERN int mvfit_offsets_learn_options_init(mvfit_offsets_learn_options *opts,
                                                  unsigned int version);
MVFIT_EXTERN int mvfit_offset_samples_init(mvfit_offset_samples *samples, unsigned int version);

/* Learns one offset per single-point entry of `map` (midpoint entries learn
 * nothing: they are scored from their ends) from fits of `model` with `layout`
 * (NULL when the map names no keypoint). *out receives a new handle.
 * opts NULL = defaults. Returns 0 or, with no handle:
 * MVFIT_EINVAL (NULL, num_points != J + K, a keypoint without a layout, a map
 * without a single-point entry), MVFIT_EVERSION, MVFIT_ENOTFOUND (a map entry
 * naming a truth joint or point that does not exist), MVFIT_ENONFINITE (a
 * non-finite pose in a frame used, an infinite coordinate), MVFIT_ENODATA (no
 * frame pairs a fitted point with its ground truth). */
MVFIT_EXTERN int mvfit_offsets_learn(mvfit_offsets **out, const mvfit_model *model,
                                     const mvfit_layout *layout, const mvfit_joint_map *map,
                                     const mvfit_offset_samples *samples,
                                     const mvfit_offsets_learn_options *opts);

/* Reads / writes an offsets file ({"format": "mvfit-offsets-1", ...}).
 * Load returns 0, MVFIT_EINVAL (NULL; a point with two offsets), MVFIT_EIO,
 * MVFIT_EFORMAT, MVFIT_ETRUNCATED, MVFIT_EMISSING, MVFIT_ESHAPE,
 * MVFIT_ENONFINITE, MVFIT_EUNITS (not metres), MVFIT_ENOTFOUND (an unknown SMPL
 * joint name). Save returns 0, MVFIT_EINVAL, MVFIT_EIO. */
MVFIT_EXTERN int mvfit_offsets_load(mvfit_offsets **out, const char *path);
MVFIT_EXTERN int mvfit_offsets_save(const mvfit_offsets *offsets, const char *path);

/* Frees an offsets handle. If offsets is NULL nothing occurs. */
MVFIT_EXTERN void mvfit_offsets_free(mvfit_offsets *offsets);

#define MVFIT_OFFSET_INFO_VERSION 1

/* One offset, as the library reports it (the caller sets version). */
typedef struct mvfit_offset_info {
  unsigned int version;     /* MVFIT_OFFSET_INFO_VERSION, set by the caller */
  int32_t frame_joint;      /* SMPL joint (0..23) whose frame `offset` is expressed in */
  const char *point;        /* "joint:left_hip" / "keypoint:LHip" (owned by the handle) */
  double offset[3];         /* metres, along that joint's local axes (at rest: x = the
                               person's left, y = up, z = forward) */
  size_t samples;           /* frames it was learned from */
  double rms_before;        /* metres: RMS |truth - fitted| over those frames */
  double rms_after;         /* metres: the same after the offset */
} mvfit_offset_info;

/* Number of offsets, the layout they were learned with ("" if none is
 * needed), and offset `index`. Return 0, MVFIT_EINVAL (NULL, index out of
 * range), MVFIT_EVERSION (info->version unknown). */
MVFIT_EXTERN int mvfit_offsets_count(size_t *out, const mvfit_offsets *offsets);
MVFIT_EXTERN int mvfit_offsets_layout_name(const char **out, const mvfit_offsets *offsets);
MVFIT_EXTERN int mvfit_offsets_get(mvfit_offset_info *out, const mvfit_offsets *offsets, size_t index);

/* Applies the offsets to reported points [num_points][3] = the model's J joints
 * + the layout's keypoints (layout NULL if the offsets name no keypoint; then
 * num_points = J) of a fit with pose `pose` (3J values) of `model`. Rows
 * without an offset are copied, NaN rows stay NaN. out and points may be the
 * same buffer. capacity and *out_count in rows.
 * Returns 0, MVFIT_EINVAL (NULL, num_points != J + K, offsets learned for
 * another layout, a frame joint the model lacks), MVFIT_ENOTFOUND (a keypoint the layout lacks),
 * MVFIT_ENONFINITE (a non-finite pose), MVFIT_EBUFSIZE. */
MVFIT_EXTERN int mvfit_offsets_apply(double *out, size_t capacity, size_t *out_count,
                                     const mvfit_offsets *offsets, const mvfit_model *model,
                                     const mvfit_layout *layout, const double *pose,
                                     const double *points, size_t num_points);

/* The reported points of a fit result with the offsets applied: rows as above,
 * the result's joints and keypoints; `layout` is the fitter's (NULL if the
 * offsets name no keypoint, then only the J joints are written). Returns as
 * mvfit_offsets_apply; MVFIT_ESHAPE if the layout's size is not the result's. */
MVFIT_EXTERN int mvfit_offsets_apply_result(double *out, size_t capacity, size_t *out_count,
                                            const mvfit_offsets *offsets,
                                            const mvfit_fit_result *result,
                                            const mvfit_layout *layout);

#ifdef __cplusplus
}
#endif

#endif /* MVFIT_OFFSETS_H */
