/*
 * mvfit/layout.h - 2D keypoint layouts (design.md section 3).
 *
 * A layout names the keypoints a detector outputs, the skeleton edges whose unit
 * directions the pose stage compares (parent -> child pairs forming a forest),
 * a fitting weight per keypoint, and where each keypoint sits on the body model:
 * a model joint (SMPL's numbering, 0..23; joints 0..21 are the same in SMPL-H and
 * SMPL-X; a joint index the fitter's model lacks is an error when the layout is
 * bound to it), a named landmark vertex (e.g. "nose", "left_big_toe"),
 * a joint plus an offset carried by a joint's frame (it moves and turns with the
 * bone), or a blend: an affine combination (coefficients summing to 1) of those. Built in: "BODY_25", "BODY_25B", "COCO_17", "HALPE_26"
 * (docs/layouts.md tabulates them). Users can define their own at runtime with
 * mvfit_layout_new_custom().
 *
 * Landmarks are looked up on the model at fitting time: in the model's own
 * landmark table when it names them (a landmark inside a triangle, SMPL-X's
 * face, is the blend of its three vertices), else (SMPL topology, 6890
 * vertices; SMPL-X, 10475) in the smplx vertex ids. A keypoint whose landmark the model lacks is left
 * unattached: ignored in the fit, with a warning through the log callback.
 *
 * Thread-safety: a layout is immutable after creation; it may be shared by any
 * number of threads. Strings it returns live as long as the layout.
 */
#ifndef MVFIT_LAYOUT_H
#define MVFIT_LAYOUT_H

#include "common.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct mvfit_layout mvfit_layout;

/* One term of a keypoint's attachment: coef * (model joint `joint`) when joint
 * is >= 0, or coef * (landmark vertex `landmark`) when joint is -1. */
typedef struct mvfit_attach_term {
  int32_t joint;          /* model joint index (0..J-1 of the model the layout is
                             used with), or -1 for a landmark term */
  int32_t reserved_;      /* padding; set to 0 */
  const char *landmark;   /* landmark name (UTF-8) when joint == -1, else NULL */
  double coef;            /* blend coefficient; a keypoint's terms sum to 1 */
} mvfit_attach_term;

/* The offset of one attachment term (mvfit_layout_desc version 2). A joint
 * term's point is then joint + Q * offset, where Q is the posed world rotation
 * of joint `frame_joint` (-1: the term's own joint), so the point moves and turns
 * with that bone: e.g. a detector's hip, which sits on the side of the thigh,
 * not at the hip joint's centre. The offset is in metres along the frame's rest
 * axes (the model's: x = the person's left, y = up, z = forward in the T-pose).
 * Landmark terms take a zero offset and frame_joint -1. */
typedef struct mvfit_attach_offset {
  int32_t frame_joint;    /* -1 (the term's own joint) or a model joint 0..J-1 */
  int32_t reserved_;      /* padding; set to 0 */
  double offset[3];
} mvfit_attach_offset;

#define MVFIT_LAYOUT_DESC_VERSION 2

/* A custom layout as a struct of arrays. Every array has num_keypoints entries
 * unless stated otherwise; the library copies everything it needs. */
typedef struct mvfit_layout_desc {
  unsigned int version;          /* MVFIT_LAYOUT_DESC_VERSION */
  uint32_t num_keypoints;        /* K > 0 */
  const char *name;              /* layout name; NULL means "custom" */
  const char *const *keypoint_names; /* K distinct non-empty names */
  const double *weights;         /* K fitting weights >= 0; NULL means all 1 */
  /* Attachments: keypoint k uses term_counts[k] consecutive entries of `terms`
   * (keypoint 0 first). A joint or a landmark is one term with coef 1; a blend
   * is several. `terms` holds the sum of term_counts entries. */
  const uint32_t *term_counts;   /* K counts, each >= 1 */
  const mvfit_attach_term *terms;
  uint32_t num_edges;            /* skeleton edges; may be 0 */
  uint32_t reserved_;            /* padding; set to 0 */
  const int32_t *edges;          /* num_edges x [parent, child] keypoint indices;
                                    NULL allowed when num_edges == 0 */
  /* Version >= 2: one offset per term (the sum of term_counts entries, in the
   * order of `terms`), or NULL for none. */
  const mvfit_attach_offset *term_offsets;
} mvfit_layout_desc;

#define MVFIT_LAYOUT_DESC_INIT {MVFIT_LAYOUT_DESC_VERSION, 0u, NULL, NULL, NULL, NULL, NULL, 0u, 0u, NULL, NULL}

/* Initializes *desc to the defaults of `version` (1 or 2), writing only the
 * fields that version has. A version-1 description is read as one without
 * offsets. Returns 0, MVFIT_EINVAL (desc NULL), MVFIT_EVERSION (unknown version). */
MVFIT_EXTERN int mvfit_layout_desc_init(mvfit_layout_desc *desc, unsigned int version);

/* Creates a built-in layout by name, case-insensitive: "BODY_25", "BODY_25B",
 * "COCO_17", "HALPE_26". *out receives a new layout the caller frees with
 * mvfit_layout_free().
 * Returns 0, MVFIT_EINVAL (NULL argument), MVFIT_ENOTFOUND (unknown name; the
 * message lists the valid names). */
MVFIT_EXTERN int mvfit_layout_builtin(mvfit_layout **out, const char *name);

/* Name of built-in layout i (0-based), or NULL when i is past the last one.
 * Static storage. */
MVFIT_EXTERN const char *mvfit_layout_builtin_name(uint32_t i);

/* Creates a layout from a description (copied). The edges must form a forest.
 * Returns 0 or, with a message naming the keypoint/edge/term at fault:
 *   MVFIT_EINVAL   NULL argument or array, K == 0, an empty or duplicate name, a
 *                  negative/NaN weight, a term count of 0, an edge index out of
 *                  range or an edge joining a keypoint to itself, a joint index
 *                  outside 0..1023 (other than -1 with a landmark; the model's
 *                  own count is checked when the layout is bound to it), a term with both
 *                  or neither of joint/landmark, coefficients not summing to 1, an
 *                  offset that is not finite or on a landmark term, a frame joint
 *                  outside -1..1023;
 *   MVFIT_ETREE    a keypoint with two parents (including a duplicate edge) or a
 *                  cycle;
 *   MVFIT_EVERSION desc->version unknown. */
MVFIT_EXTERN int mvfit_layout_new_custom(mvfit_layout **out, const mvfit_layout_desc *desc);

/* Frees a layout. If layout is NULL nothing occurs. */
MVFIT_EXTERN void mvfit_layout_free(mvfit_layout *layout);

/* The layout's name (owned by the layout), or NULL if layout is NULL. */
MVFIT_EXTERN const char *mvfit_layout_name(const mvfit_layout *layout);

/* *out = number of keypoints K. Returns 0 or MVFIT_EINVAL. */
MVFIT_EXTERN int mvfit_layout_num_keypoints(uint32_t *out, const mvfit_layout *layout);

/* *out = name of keypoint `index` (owned by the layout).
 * Returns 0 or MVFIT_EINVAL (NULL argument, index >= K). */
MVFIT_EXTERN int mvfit_layout_keypoint_name(const char **out, const mvfit_layout *layout,
                                            uint32_t index);

/* *out = index of the keypoint named `name` (exact match).
 * Returns 0, MVFIT_EINVAL, MVFIT_ENOTFOUND. */
MVFIT_EXTERN int mvfit_layout_find_keypoint(uint32_t *out, const mvfit_layout *layout,
                                            const char *name);

/* *out = fitting weight of keypoint `index`. Returns 0 or MVFIT_EINVAL. */
MVFIT_EXTERN int mvfit_layout_weight(double *out, const mvfit_layout *layout, uint32_t index);

/* *out = number of skeleton edges. Returns 0 or MVFIT_EINVAL. */
MVFIT_EXTERN int mvfit_layout_num_edges(uint32_t *out, const mvfit_layout *layout);

/* Copies the edges into out, laid out [edge][parent, child]; capacity is in
 * edges. *out_count (may be NULL) receives the number of edges, also when the
 * buffer is too small. out may be NULL when capacity is 0.
 * Returns 0, MVFIT_EINVAL, MVFIT_EBUFSIZE (capacity < number of edges). */
MVFIT_EXTERN int mvfit_layout_edges(int32_t *out, uint32_t capacity, uint32_t *out_count,
                                    const mvfit_layout *layout);

/* Copies the attachment terms of keypoint `index` into out (capacity in terms);
 * landmark strings are owned by the layout. *out_count (may be NULL) receives the
 * number of terms, also when the buffer is too small.
 * Returns 0, MVFIT_EINVAL (NULL layout, index >= K), MVFIT_EBUFSIZE. */
MVFIT_EXTERN int mvfit_layout_attachment(mvfit_attach_term *out, uint32_t capacity,
                                         uint32_t *out_count, const mvfit_layout *layout,
                                         uint32_t index);

/* Copies the offsets of keypoint `index`'s attachment terms (one per term, in
 * the order of mvfit_layout_attachment; zero with frame_joint -1 where a term
 * has none) into out. capacity and *out_count count terms; out NULL with
 * capacity 0 asks for the count; out_count may be NULL otherwise. Returns 0,
 * MVFIT_EINVAL (NULL layout, index >= K, count query without out_count),
 * MVFIT_EBUFSIZE (capacity too small: *out_count is set, nothing is written). */
MVFIT_EXTERN int mvfit_layout_attachment_offsets(mvfit_attach_offset *out, size_t capacity,
                                                 size_t *out_count, const mvfit_layout *layout,
                                                 size_t index);

/* Which part of the body a keypoint belongs to: the fit uses hand keypoints in a
 * hand stage of their own, after the body (docs/fitting.md, "Hands"). */
typedef enum mvfit_keypoint_part {
  MVFIT_PART_BODY = 0,
  MVFIT_PART_LEFT_HAND = 1,
  MVFIT_PART_RIGHT_HAND = 2,
  MVFIT_PART_FACE = 3,
  MVFIT_PART_FORCE32 = 0x7FFFFFFF
} mvfit_keypoint_part;

/* The part (an mvfit_keypoint_part) of every keypoint, out [K]: the whole-body
 * built-ins mark hands and face; every other layout (custom ones too) is all
 * MVFIT_PART_BODY. capacity and *out_count in keypoints; out NULL with
 * capacity 0 asks for the count. Returns 0, MVFIT_EINVAL (NULL layout, a count
 * query without out_count, out NULL with capacity > 0), MVFIT_EBUFSIZE
 * (capacity < K: *out_count is set, nothing is written). */
MVFIT_EXTERN int mvfit_layout_parts(int32_t *out, size_t capacity, size_t *out_count,
                                    const mvfit_layout *layout);

#ifdef __cplusplus
}
#endif

#endif /* MVFIT_LAYOUT_H */
