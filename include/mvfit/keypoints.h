/*
 * mvfit/keypoints.h - reading 2D keypoint detections and choosing the person.
 *
 * Formats (docs/layouts.md describes them):
 *  - OpenPose JSON: {"people": [{"pose_keypoints_2d": [x0, y0, c0, x1, ...]}]},
 *    one file per camera per frame;
 *  - EasyMocap annots: {"annots": [{"personID": 0, "bbox": [...],
 *    "keypoints": [[x, y, c], ...]}]} (or a top-level list of those).
 * Folders: one per camera (Pose2Sim's pose/camNN_json/camNN.0000.json, OpenPose's
 * <name>_000000000012_keypoints.json, EasyMocap's annots/01/000000.json). A file's
 * frame number is the last run of digits in its name; frames are sorted by number
 * and matched across cameras by number. A missing file or an empty people list
 * is a missing observation (confidence 0), never an error; a malformed file is an
 * error naming the file.
 *
 * Frame buffers are laid out [view][keypoint][x, y, confidence] (pixels), the
 * layout mvfit_triangulate() and the fitter take; a missing observation is
 * (0, 0, 0).
 *
 * When a view holds several people, mvfit_keypoint_sequence_select_*() choose
 * the one consistent across views: pairs of views seed candidate people by
 * triangulation, further views join when their detections reproject within
 * max_error_px, the candidate explaining the most views wins, and tracking
 * prefers the person nearest the previous frame's 3D points.
 *
 * Thread-safety: a sequence is immutable after reading; queries may run from
 * any number of threads. Selection functions allocate their own workspace and
 * are reentrant.
 */
#ifndef MVFIT_KEYPOINTS_H
#define MVFIT_KEYPOINTS_H

#include "common.h"
#include "camera.h"
#include "layout.h"
#include "triangulate.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum mvfit_keypoint_format {
  MVFIT_KEYPOINTS_AUTO = 0,      /* by content: "people" -> OpenPose, "annots" -> EasyMocap,
                                    "instance_info" or a list of instances -> MMPose */
  MVFIT_KEYPOINTS_OPENPOSE = 1,  /* with a 137-keypoint layout (BODY_25_HANDS_FACE), the
                                    hand_left/hand_right/face arrays follow the body's */
  MVFIT_KEYPOINTS_EASYMOCAP = 2,
  MVFIT_KEYPOINTS_MMPOSE = 3,    /* MMPose / RTMPose predictions, one frame per file
                                    (keypoints [[x, y], ...] + keypoint_scores) */
  MVFIT_KEYPOINT_FORMAT_FORCE32 = 0x7FFFFFFF
} mvfit_keypoint_format;

#define MVFIT_KEYPOINT_READ_OPTIONS_VERSION 1

typedef struct mvfit_keypoint_read_options {
  unsigned int version;         /* MVFIT_KEYPOINT_READ_OPTIONS_VERSION */
  int32_t format;               /* an mvfit_keypoint_format; default AUTO */
  /* Keypoints per person K every file must have (a person with another count is
   * MVFIT_ESHAPE). 0 (default): the layout's count if a layout is given, else the
   * first person's. */
  uint32_t num_keypoints;
  uint32_t reserved_;           /* padding; set to 0 */
  const mvfit_layout *layout;   /* optional (NULL): fixes K; not retained */
} mvfit_keypoint_read_options;

#define MVFIT_KEYPOINT_READ_OPTIONS_INIT {MVFIT_KEYPOINT_READ_OPTIONS_VERSION, 0, 0u, 0u, NULL}

/* Initializes *opts to the defaults of `version`.
 * Returns 0, MVFIT_EINVAL (NULL), MVFIT_EVERSION. */
MVFIT_EXTERN int mvfit_keypoint_read_options_init(mvfit_keypoint_read_options *opts,
                                                  unsigned int version);

/* Reads one keypoint file (OpenPose or EasyMocap) into out, laid out
 * [person][keypoint][x, y, c]; capacity is in doubles. *out_people and
 * *out_keypoints (either may be NULL) receive the counts, also when the buffer is
 * too small, so a call with out NULL and capacity 0 sizes the buffer (it returns
 * MVFIT_EBUFSIZE unless the file holds nobody).
 * opts NULL = defaults.
 * Returns 0, or MVFIT_EINVAL (NULL path, layout and num_keypoints disagree),
 * MVFIT_EVERSION, MVFIT_EBUFSIZE, and the reader's codes: MVFIT_EIO (cannot
 * read), MVFIT_EFORMAT (empty, JSON syntax, wrong structure, negative
 * confidence), MVFIT_ETRUNCATED, MVFIT_EMISSING (no people / annots /
 * pose_keypoints_2d / keypoints), MVFIT_ESHAPE (keypoint array of wrong type or
 * size, K mismatch), MVFIT_ENONFINITE. */
MVFIT_EXTERN int mvfit_keypoints_read_file(double *out, size_t capacity, uint32_t *out_people,
                                           uint32_t *out_keypoints, const char *path,
                                           const mvfit_keypoint_read_options *opts);

typedef struct mvfit_keypoint_sequence mvfit_keypoint_sequence;

/* Reads every frame of the given camera folders (view i = camera_dirs[i]; camera
 * names are the folder names). *out receives a new sequence the caller frees.
 * Returns 0, MVFIT_EINVAL (NULL argument, num_cameras 0), MVFIT_EIO (a folder
 * unreadable), MVFIT_ENODATA (a folder without .json files; nobody detected
 * anywhere and K not given), MVFIT_EFORMAT (a .json file without a frame number,
 * two files with the same number), or any code of mvfit_keypoints_read_file for
 * the first bad file. */
MVFIT_EXTERN int mvfit_keypoint_sequence_read(mvfit_keypoint_sequence **out,
                                              const char *const *camera_dirs, size_t num_cameras,
                                              const mvfit_keypoint_read_options *opts);

/* Like mvfit_keypoint_sequence_read on the sub-folders of root that hold .json
 * files, sorted by name (pose/cam01_json, pose/cam02_json, ...). */
MVFIT_EXTERN int mvfit_keypoint_sequence_read_root(mvfit_keypoint_sequence **out,
                                                   const char *root,
                                                   const mvfit_keypoint_read_options *opts);

/* Frees a sequence. If seq is NULL nothing occurs. */
MVFIT_EXTERN void mvfit_keypoint_sequence_free(mvfit_keypoint_sequence *seq);

/* Sizes: views (cameras), frames, keypoints per person. Return 0 or MVFIT_EINVAL. */
MVFIT_EXTERN int mvfit_keypoint_sequence_num_views(size_t *out, const mvfit_keypoint_sequence *seq);
MVFIT_EXTERN int mvfit_keypoint_sequence_num_frames(size_t *out, const mvfit_keypoint_sequence *seq);
MVFIT_EXTERN int mvfit_keypoint_sequence_num_keypoints(uint32_t *out,
                                                       const mvfit_keypoint_sequence *seq);

/* *out = name of view `view` (its folder name; owned by the sequence).
 * Returns 0 or MVFIT_EINVAL (NULL, view out of range). */
MVFIT_EXTERN int mvfit_keypoint_sequence_camera_name(const char **out,
                                                     const mvfit_keypoint_sequence *seq,
                                                     size_t view);

/* *out = the number in the file names of frame `frame` (frames are ascending).
 * Returns 0 or MVFIT_EINVAL. */
MVFIT_EXTERN int mvfit_keypoint_sequence_frame_number(int64_t *out,
                                                      const mvfit_keypoint_sequence *seq,
                                                      size_t frame);

/* *out = number of people detected in view `view` of frame `frame` (0: missing).
 * Returns 0 or MVFIT_EINVAL. */
MVFIT_EXTERN int mvfit_keypoint_sequence_num_people(uint32_t *out,
                                                    const mvfit_keypoint_sequence *seq,
                                                    size_t frame, size_t view);

/* Copies person `person` of (frame, view) into out, K x [x, y, c]; capacity in
 * doubles. Returns 0, MVFIT_EINVAL (NULL, an index out of range), MVFIT_EBUFSIZE. */
MVFIT_EXTERN int mvfit_keypoint_sequence_person(double *out, size_t capacity,
                                                const mvfit_keypoint_sequence *seq, size_t frame,
                                                size_t view, uint32_t person);

/* Fills out with frame `frame` as [view][keypoint][x, y, c] (views x K x 3
 * doubles; capacity in doubles), taking person[v] in view v; person[v] == -1, or a
 * view with nobody detected, gives zeros (missing). person NULL = person 0 in
 * every view (the naive choice; see the selection functions below).
 * Returns 0, MVFIT_EINVAL (NULL seq/out, frame out of range, person[v] < -1 or
 * >= the number of people there), MVFIT_EBUFSIZE. */
MVFIT_EXTERN int mvfit_keypoint_sequence_frame(double *out, size_t capacity,
                                               const mvfit_keypoint_sequence *seq, size_t frame,
                                               const int32_t *person);

/* A long take, a range of frames at a time: an index lists the frames of the
 * camera folders (file names and numbers, as mvfit_keypoint_sequence_read
 * matches them) without reading them, and mvfit_keypoint_index_read reads a
 * range of frames into a sequence, so memory follows the range, not the take.
 * An index is immutable: ranges may be read from several threads at once. */
typedef struct mvfit_keypoint_index mvfit_keypoint_index;

/* Lists the frames of the given camera folders (view i = camera_dirs[i]). K is
 * opts->num_keypoints or the layout's; when neither gives it, files are read
 * camera by camera until someone is found. A malformed file is reported by the
 * mvfit_keypoint_index_read that reaches it. *out receives a new index the
 * caller frees (NULL on error).
 * Returns 0, MVFIT_EINVAL, MVFIT_EVERSION, MVFIT_EIO, MVFIT_ENODATA and
 * MVFIT_EFORMAT as mvfit_keypoint_sequence_read. */
MVFIT_EXTERN int mvfit_keypoint_index_open(mvfit_keypoint_index **out,
                                           const char *const *camera_dirs, size_t num_cameras,
                                           const mvfit_keypoint_read_options *opts);

/* Frees an index. If index is NULL nothing occurs. */
MVFIT_EXTERN void mvfit_keypoint_index_free(mvfit_keypoint_index *index);

/* *out = the number of frames (the union of the cameras' frame numbers).
 * Returns 0 or MVFIT_EINVAL. */
MVFIT_EXTERN int mvfit_keypoint_index_num_frames(size_t *out, const mvfit_keypoint_index *index);

/* *out = the number in the file names of frame `frame` (frames are ascending).
 * Returns 0 or MVFIT_EINVAL (NULL, frame out of range). */
MVFIT_EXTERN int mvfit_keypoint_index_frame_number(int64_t *out, const mvfit_keypoint_index *index,
                                                   size_t frame);

/* Reads frames [first, first + count) into a new sequence *out (its frame i is
 * the index's frame first + i; count 0 gives an empty one), the caller frees.
 * Returns 0, MVFIT_EINVAL (NULL, the range beyond the index), or any code of
 * mvfit_keypoints_read_file for the first bad file, frame by frame. */
MVFIT_EXTERN int mvfit_keypoint_index_read(mvfit_keypoint_sequence **out,
                                           const mvfit_keypoint_index *index, size_t first,
                                           size_t count);

#define MVFIT_SELECT_OPTIONS_VERSION 1

typedef struct mvfit_select_options {
  unsigned int version;      /* MVFIT_SELECT_OPTIONS_VERSION */
  /* 1 (default): prefer the person nearest the previous frame's 3D points
   * (select_all only). */
  int32_t track;
  /* A view joins the person when the median reprojection error of its detections
   * is below this (default 50 px: detector noise plus calibration error, well
   * below the image distance between two people). */
  double max_error_px;
  int32_t min_keypoints;     /* keypoints a view must share to be compared (default 5) */
  int32_t max_seeds;         /* view pairs grown per frame (default 8) */
  double track_px_per_m;     /* tracking: cost in px per metre of 3D jump (default 100) */
  /* Triangulation used while selecting (its robust mode only applies to
   * mvfit_person_selector_select's out_points). */
  mvfit_triangulate_options triangulation;
} mvfit_select_options;

#define MVFIT_SELECT_OPTIONS_INIT \
  {MVFIT_SELECT_OPTIONS_VERSION, 1, 50.0, 5, 8, 100.0, MVFIT_TRIANGULATE_OPTIONS_INIT}

/* Initializes *opts to the defaults of `version`.
 * Returns 0, MVFIT_EINVAL (NULL), MVFIT_EVERSION. */
MVFIT_EXTERN int mvfit_select_options_init(mvfit_select_options *opts, unsigned int version);

/* Chooses the cross-view consistent person of one frame (no tracking) and fills
 * out as mvfit_keypoint_sequence_frame does. out_person (may be NULL) receives
 * num_views entries: the chosen index per view, -1 where no candidate matches.
 * *out_error_px (may be NULL) receives the chosen set's median reprojection
 * error, NaN if nobody is consistent across two views, in which case out is all
 * zeros (missing) and the call still succeeds. rig: the cameras, view i = rig
 * camera i. opts NULL = defaults.
 * Returns 0, MVFIT_EINVAL (NULL seq/rig/out, frame out of range, rig size !=
 * num_views, bad option values), MVFIT_EVERSION, MVFIT_EBUFSIZE. */
MVFIT_EXTERN int mvfit_keypoint_sequence_select_frame(double *out, size_t capacity,
                                                      int32_t *out_person, double *out_error_px,
                                                      const mvfit_keypoint_sequence *seq,
                                                      size_t frame, const mvfit_rig *rig,
                                                      const mvfit_select_options *opts);

/* Chooses the person in every frame, tracking it from frame to frame when
 * opts->track. out_person: [frame][view] chosen indices (-1 = none), capacity in
 * entries (>= frames x views); out_error_px (may be NULL): frames entries, NaN
 * where nobody was found. Feed a row to mvfit_keypoint_sequence_frame.
 * Returns as mvfit_keypoint_sequence_select_frame. */
MVFIT_EXTERN int mvfit_keypoint_sequence_select_all(int32_t *out_person, size_t capacity,
                                                    double *out_error_px,
                                                    const mvfit_keypoint_sequence *seq,
                                                    const mvfit_rig *rig,
                                                    const mvfit_select_options *opts);

/* A reusable selector: the choice of mvfit_keypoint_sequence_select_frame, the
 * chosen views' triangulation with it (so the caller need not triangulate the
 * frame again), and tracking across calls that the caller steers. It keeps a
 * workspace: use one selector per thread. */
typedef struct mvfit_person_selector mvfit_person_selector;

/* *out receives a new selector for rig (view i = camera i) and num_keypoints
 * keypoints per person; opts NULL = defaults.
 * Returns 0, MVFIT_EINVAL (NULL, num_keypoints 0, bad option values),
 * MVFIT_EVERSION. */
MVFIT_EXTERN int mvfit_person_selector_new(mvfit_person_selector **out, const mvfit_rig *rig,
                                           size_t num_keypoints,
                                           const mvfit_select_options *opts);

/* Frees a selector. If selector is NULL nothing occurs. */
MVFIT_EXTERN void mvfit_person_selector_free(mvfit_person_selector *selector);

/* Chooses the cross-view consistent person of frame `frame` of seq and fills out
 * (capacity in doubles), out_person (may be NULL; views entries) and
 * out_error_px (may be NULL) as mvfit_keypoint_sequence_select_frame does.
 * out_points (K x 3 metres, NaN where missing) and out_info (K entries, may be
 * NULL; points_capacity in keypoints) receive the triangulation of the chosen
 * views: exactly what mvfit_triangulator_run gives for out with the options'
 * triangulation, robust mode included (the choice itself ignores the robust
 * mode); nobody found: every keypoint
 * MVFIT_TRI_MISSING. out_track (K x 3, may be NULL): the chosen person's
 * points as the choice saw them (without the robust mode; NaN where missing),
 * what `previous` takes. previous (K x 3, NaN entries ignored, or NULL): the
 * out_track of the last frame where someone was found; with opts->track the
 * choice prefers the candidate nearest them, as
 * mvfit_keypoint_sequence_select_all does from frame to frame.
 * Returns 0, MVFIT_EINVAL (NULL selector/seq/out/out_points, frame out of
 * range, seq's views or keypoints not the selector's), MVFIT_EBUFSIZE. */
MVFIT_EXTERN int mvfit_person_selector_select(double *out, size_t capacity, int32_t *out_person,
                                              double *out_error_px, double *out_points,
                                              mvfit_triangulated_info *out_info,
                                              double *out_track, size_t points_capacity,
                                              mvfit_person_selector *selector,
                                              const mvfit_keypoint_sequence *seq, size_t frame,
                                              const double *previous);

#ifdef __cplusplus
}
#endif

#endif /* MVFIT_KEYPOINTS_H */
