/*
 * mvfit/multi.h - several people: association across views, tracking with
 * stable ids, one body per person (docs/multi.md).
 *
 * A tracker takes one frame at a time: for each view, every person the 2D
 * detector found there, in no particular order (fragments of people,
 * duplicates and false detections are normal input). It
 *  1. groups the detections of the views into people by geometry: epipolar
 *     affinities between every two detections of different views, MVPose's
 *     multi-way matching with cycle consistency, then views a person lacks and
 *     fragments completed by reprojection onto its 3D points;
 *  2. triangulates each person (robust mode by default);
 *  3. tracks the people in 3D from frame to frame with stable ids (people
 *     entering, leaving, crossing, unseen for up to max_missed frames); a
 *     track gets its id after min_hits frames (min_hits_two_views if no frame
 *     saw it in three views or more), so chance agreements of false detections
 *     do not become people;
 *  4. fits one body per confirmed track with its own fitter - a copy of the
 *     template fitter's configuration (model, layout, parameters, pose prior)
 *     whose shape is averaged over the track's first shape_frames fits and then
 *     held (from then on its stage 2 runs up to 4 x MVFIT_PARAM_PRESOLVE_ITER
 *     pre-solve iterations and at most 10 Ipopt iterations: docs/multi.md) -
 *     from the first frame the track was seen, and keeps each track's frames
 *     in its own take (mvfit/take.h) for the whole-take refinement.
 *
 *   mvfit_tracker_new(&t, rig, fitter, NULL);
 *   for each frame: mvfit_tracker_add_frame(&summary, t, keypoints, num_people, V, K);
 *                   mvfit_tracker_observed(ids, cap, &n, t);         (who is here)
 *                   mvfit_tracker_track_result(&r, t, ids[i], frame);  (their bodies)
 *   at the end:     mvfit_tracker_refine(&s, t, id, 0, frames);     (per track)
 *
 * Frames are numbered 0, 1, ... in the order added. Ids are >= 0, given in the
 * order tracks are confirmed and never reused.
 *
 * Thread-safety: a tracker is used by one thread at a time; the fitter and rig
 * it was made from are copied and may be freed or changed afterwards.
 */
#ifndef MVFIT_MULTI_H
#define MVFIT_MULTI_H

#include "common.h"
#include "camera.h"
#include "fit.h"
#include "take.h"
#include "triangulate.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct mvfit_tracker mvfit_tracker;

#define MVFIT_TRACKER_OPTIONS_VERSION 1

typedef struct mvfit_tracker_options {
  unsigned int version;         /* MVFIT_TRACKER_OPTIONS_VERSION */
  int32_t fit;                  /* 1 (default): fit a body per track (needs a fitter); 0: associate and track only */
  double fps;                   /* frame rate, > 0 (default 30): speeds and the takes' smoothness are per second */
  uint32_t num_keypoints;       /* keypoints per person; 0 (default): the fitter's layout (required without one) */
  uint32_t max_people;          /* at most this many confirmed tracks at a time, the first confirmed kept (0: no limit) */
  uint32_t min_hits;            /* consecutive frames before a track gets its id (default 3) */
  uint32_t min_hits_two_views;  /* ... when no frame saw it in three views or more (default 6) */
  uint32_t max_missed;          /* frames a confirmed track survives unseen (default 15) */
  uint32_t min_keypoints;       /* triangulated keypoints a person needs (default 5) */
  uint32_t min_views;           /* views a person needs (>= 2, default 2) */
  uint32_t shape_frames;        /* each track's shape: the mean of its first N fits, then held (default 10; 0: free) */
  int32_t take;                 /* 1 (default): keep each track's frames for mvfit_tracker_refine; 0: do not */
  int32_t reserved_;            /* padding; set to 0 */
  double epipolar_px;           /* mean epipolar distance (pixels) at which two detections stop matching (default 30) */
  double join_px;               /* median reprojection error (pixels) below which a detection joins a person (default 50:
                                   detector noise plus calibration error, as mvfit_select_options.max_error_px) */
  double min_confidence;        /* keypoints the association compares (default 0.1) */
  double gate_m;                /* a track's keypoints move at most this far from their prediction (median, default 0.5 m) */
  double tentative_gate_m;      /* the same before a track is confirmed (default 0.12 m) */
  double max_speed_mps;         /* the gate widens by this per second unseen (default 3 m/s) */
  /* Triangulation of each person; NULL (default): the fitter's settings
   * (minimum confidence, weighting, robust mode and threshold), or the
   * defaults without a fitter. Not retained. */
  const mvfit_triangulate_options *triangulation;
} mvfit_tracker_options;

#define MVFIT_TRACKER_OPTIONS_INIT \
  {MVFIT_TRACKER_OPTIONS_VERSION, 1, 30.0, 0u, 0u, 3u, 6u, 15u, 5u, 2u, 10u, 1, 0, 30.0, 50.0, 0.1, 0.5, 0.12, 3.0, NULL}

/* Initialises *opts to the defaults of `version`.
 * Returns 0, MVFIT_EINVAL (NULL), MVFIT_EVERSION. */
MVFIT_EXTERN int mvfit_tracker_options_init(mvfit_tracker_options *opts, unsigned int version);

/* Creates a tracker for the cameras of `rig` (copied; at most
 * MVFIT_TRIANGULATE_MAX_VIEWS). fitter: the template of every track's fitter
 * (its model, layout, parameters and pose prior are copied now), or NULL with
 * options->fit 0 and options->num_keypoints > 0. options NULL = defaults.
 * Returns 0, MVFIT_EINVAL (NULL out or rig, an empty rig, fit without a
 * fitter, num_keypoints differing from the fitter's layout, an option out of
 * range), MVFIT_EVERSION. */
MVFIT_EXTERN int mvfit_tracker_new(mvfit_tracker **out, const mvfit_rig *rig, const mvfit_fitter *fitter,
                                   const mvfit_tracker_options *options);

/* Frees a tracker and everything it holds. If tracker is NULL nothing occurs. */
MVFIT_EXTERN void mvfit_tracker_free(mvfit_tracker *tracker);

/* What one frame did. The caller sets `version`; fields of that version are written. */
typedef struct mvfit_tracker_frame_summary {
  unsigned int version;          /* MVFIT_TRACKER_FRAME_SUMMARY_VERSION */
  uint32_t reserved_;
  size_t frame;                  /* this frame's number */
  size_t detections;             /* detections given */
  size_t detections_assigned;    /* of them, part of a person (fragments and duplicates included) */
  size_t people;                 /* people the association found */
  size_t tracks_observed;        /* confirmed tracks observed in this frame */
  size_t tracks_confirmed;       /* tracks that got their id in this frame */
  size_t tracks_ended;           /* tracks that ended (and tentative ones dropped) in this frame */
  size_t fits;                   /* per-frame fits run (a newly confirmed track's earlier frames included) */
  size_t fits_failed;            /* of them, not usable (too few keypoints, a solver failure): gaps of the take */
  double association_seconds;    /* affinities, matching, triangulation of the people */
  double tracking_seconds;
  double fit_seconds;
} mvfit_tracker_frame_summary;

#define MVFIT_TRACKER_FRAME_SUMMARY_VERSION 1

/* Adds the next frame. keypoints: every view's people, view after view, each
 * num_keypoints x [x, y, confidence] (pixels; the layout of
 * mvfit_keypoints_read_file): view v's people are rows num_people[0] + ... +
 * num_people[v-1] onwards. num_people: num_views counts (0 = nobody there);
 * keypoints may be NULL when they are all 0. A keypoint whose confidence is
 * <= 0 or not finite, or whose x/y is not finite, is absent; a frame with
 * nobody, people in one view only, or hundreds of false detections is normal
 * input. out may be NULL. Returns 0, MVFIT_EINVAL (NULL tracker, NULL
 * num_people with views, num_views other than the rig's, keypoints NULL with
 * people), MVFIT_ESHAPE (num_keypoints other than the tracker's),
 * MVFIT_EVERSION (unknown summary version). */
MVFIT_EXTERN int mvfit_tracker_add_frame(mvfit_tracker_frame_summary *out, mvfit_tracker *tracker,
                                         const double *keypoints, const size_t *num_people, size_t num_views,
                                         size_t num_keypoints);

/* Frames added so far (the next frame's number). */
MVFIT_EXTERN int mvfit_tracker_num_frames(size_t *out, const mvfit_tracker *tracker);

/* Ids of the confirmed tracks observed in the last frame, ascending. The one
 * buffer protocol: capacity and *out_count in ids; out NULL with capacity 0
 * asks for the count; a too-small buffer is MVFIT_EBUFSIZE (*out_count set,
 * nothing written). */
MVFIT_EXTERN int mvfit_tracker_observed(int32_t *out, size_t capacity, size_t *out_count,
                                        const mvfit_tracker *tracker);

/* Ids of every confirmed track held - live or ended, not released - ascending.
 * Buffer protocol as mvfit_tracker_observed. */
MVFIT_EXTERN int mvfit_tracker_ids(int32_t *out, size_t capacity, size_t *out_count,
                                   const mvfit_tracker *tracker);

/* Per detection of the last frame, in the order given (view after view), the
 * id of the track it went to, or -1 (a false detection, a person seen in one
 * view only, a tentative track). Buffer protocol in detections. */
MVFIT_EXTERN int mvfit_tracker_assignment(int32_t *out, size_t capacity, size_t *out_count,
                                          const mvfit_tracker *tracker);

/* A track. The caller sets `version`; fields of that version are written. */
typedef struct mvfit_track_info {
  unsigned int version;          /* MVFIT_TRACK_INFO_VERSION */
  int32_t id;
  int32_t live;                  /* 1: may be observed again; 0: ended (unseen for more than max_missed frames) */
  int32_t reserved_;
  size_t first_frame;            /* first frame held: first seen, or the first kept by mvfit_tracker_release */
  size_t last_seen;              /* last frame observed */
  size_t frames_observed;        /* frames held in which it was observed */
  size_t frames_fitted;          /* of them, with a usable per-frame fit */
} mvfit_track_info;

#define MVFIT_TRACK_INFO_VERSION 1

/* Describes track `id`. Returns 0, MVFIT_EINVAL (NULL), MVFIT_EVERSION,
 * MVFIT_ENOTFOUND (no confirmed track with that id is held). */
MVFIT_EXTERN int mvfit_tracker_track(mvfit_track_info *out, const mvfit_tracker *tracker, int32_t id);

/* Track `id`'s triangulated keypoints in `frame`: out_points [K][x, y, z]
 * (metres; NaN where not triangulated, all NaN in a frame where it was not
 * observed), out_info [K] (may be NULL). Buffer protocol in keypoints
 * (out_points NULL with capacity 0 asks for K). Returns 0, MVFIT_EINVAL,
 * MVFIT_EBUFSIZE, MVFIT_ENOTFOUND (no such track), MVFIT_ENODATA (the frame is
 * outside the frames held for it). */
MVFIT_EXTERN int mvfit_tracker_track_points(double *out_points, mvfit_triangulated_info *out_info, size_t capacity,
                                            size_t *out_count, const mvfit_tracker *tracker, int32_t id,
                                            size_t frame);

/* The detections track `id` was made of in `frame`: per view, the index of the
 * person within that view (0 .. num_people[v] - 1 as given), -1 where none
 * (fragments that only filled gaps are not listed). Buffer protocol in views.
 * Returns as mvfit_tracker_track_points. */
MVFIT_EXTERN int mvfit_tracker_track_detections(int32_t *out, size_t capacity, size_t *out_count,
                                                const mvfit_tracker *tracker, int32_t id, size_t frame);

/* Track `id`'s body in `frame` as a new result handle (free with
 * mvfit_fit_result_free): the refined estimate if mvfit_tracker_refine covered
 * that frame (also for a frame it was unseen, filled from its neighbours), else
 * its per-frame fit. Returns 0, MVFIT_EINVAL (NULL, the tracker does not fit),
 * MVFIT_ENOTFOUND (no such track), MVFIT_ENODATA (not fitted in that frame, or
 * the frame not held). */
MVFIT_EXTERN int mvfit_tracker_track_result(mvfit_fit_result **out, mvfit_tracker *tracker, int32_t id,
                                            size_t frame);

/* Refines track `id`'s take over frames [first, first + count), clipped to the
 * frames it holds (from its first frame to its last observation), as
 * mvfit_take_refine does. out may be NULL. Returns 0, MVFIT_EINVAL (NULL, count
 * 0, no take: options.take or options.fit 0, a range holding none of its
 * frames), MVFIT_EVERSION, MVFIT_ENOTFOUND, MVFIT_ENODATA (nothing fitted in
 * the range). */
MVFIT_EXTERN int mvfit_tracker_refine(mvfit_take_summary *out, mvfit_tracker *tracker, int32_t id, size_t first,
                                      size_t count);

/* The refinement's parameters (mvfit_take_param, bounds by
 * mvfit_take_param_bounds) for every track's take, now and later.
 * MVFIT_EINVAL: NULL, an unknown parameter, a value out of bounds. */
MVFIT_EXTERN int mvfit_tracker_set_take_param(mvfit_tracker *tracker, int param, double value);
MVFIT_EXTERN int mvfit_tracker_get_take_param(double *out, const mvfit_tracker *tracker, int param);

/* Frees what the frames before `before` hold (their points and results can
 * no longer be read; two frames stay as context for later refinements) and
 * the tracks that ended before it, so a long capture runs in bounded memory. */
MVFIT_EXTERN int mvfit_tracker_release(mvfit_tracker *tracker, size_t before);

#ifdef __cplusplus
}
#endif

#endif /* MVFIT_MULTI_H */
