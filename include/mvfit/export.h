/*
 * mvfit/export.h - writing results people open in other tools: triangle meshes
 * (OBJ, PLY), a skinned and animated glTF 2.0 binary (.glb) of a whole take, a
 * BVH animation of the take (Blender, MotionBuilder, Maya), named 3D points per
 * frame as OpenSim marker files (.trc) or CSV, virtual markers on the body's
 * surface, and overlay images (a projected mesh and 2D detections drawn over a
 * camera image). docs/formats.md describes every file.
 *
 * Every function here takes plain caller arrays (row-major, documented per
 * argument), so it does not depend on how the arrays were made. Every writer is
 * atomic: it writes a temporary file beside `path` and renames it at the end, so
 * a failed call never leaves a partial file at `path`. The take writers (BVH,
 * points) also come as writer handles that take frames in batches, so a long
 * take never has to be in memory at once: `path` appears when the writer is
 * finished, and a writer freed unfinished leaves nothing behind.
 *
 * Thread-safety: every function is reentrant; calls on different paths may run
 * in parallel. A writer handle is used by one thread at a time; a marker set is
 * immutable and may be shared by any number of threads.
 */
#ifndef MVFIT_EXPORT_H
#define MVFIT_EXPORT_H

#include "common.h"
#include "model.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---------------------------------------------------------------- meshes */

typedef enum mvfit_mesh_format {
  MVFIT_MESH_OBJ = 0, /* Wavefront OBJ, ASCII: v x y z / f a b c (1-based) */
  MVFIT_MESH_PLY = 1, /* PLY 1.0 binary little endian: float32 xyz, uint8 count + int32 ids */
  MVFIT_MESH_FORMAT_FORCE32 = 0x7FFFFFFF
} mvfit_mesh_format;

/* Writes a triangle mesh.
 *  path:         output file (created or replaced atomically)
 *  format:       an mvfit_mesh_format
 *  vertices:     [num_vertices][3] positions (metres); must be finite
 *  faces:        [num_faces][3] 0-based vertex ids, each < num_vertices
 * Returns 0, MVFIT_EINVAL (NULL, bad format, face id out of range),
 * MVFIT_ENONFINITE, or MVFIT_EIO (cannot write; the message names the file). */
MVFIT_EXTERN int mvfit_mesh_write(const char *path, int format, const double *vertices,
                                  uint32_t num_vertices, const int32_t *faces,
                                  uint32_t num_faces);

/* ---------------------------------------------------------------- glTF */

/* A skinned body in its rest pose, as glTF needs it. All arrays are borrowed for
 * the duration of the call. The rest pose must have every joint rotation at
 * identity (SMPL's T pose), so the inverse bind matrices are pure translations. */
typedef struct mvfit_skin {
  const double *rest_vertices; /* [num_vertices][3], shape already applied (metres) */
  const int32_t *faces;        /* [num_faces][3], 0-based */
  const double *weights;       /* [num_vertices][num_joints], rows sum to 1 */
  const double *rest_joints;   /* [num_joints][3] rest joint positions (metres) */
  const int32_t *parents;      /* [num_joints]; parents[0] == -1, parents[k] < k not required */
  const char *const *joint_names; /* [num_joints] node names, or NULL for "joint_<k>" */
  uint32_t num_vertices;
  uint32_t num_faces;
  uint32_t num_joints;
  uint32_t reserved_; /* padding; must be 0 */
} mvfit_skin;

typedef struct mvfit_glb_options {
  unsigned int version;  /* MVFIT_GLB_OPTIONS_VERSION */
  uint32_t z_up;         /* 1: the poses are in a Z-up world (Pose2Sim, Qualisys): the
                            root's rotation and translation tracks are rotated into
                            glTF's Y-up (x stays, z becomes y). 0: Y-up already. */
  double fps;            /* frames per second of the take (> 0); default 30 */
  /* Version 2: expression coefficients per frame, 0 (default) to the model's
   * mvfit_model_num_expression. With E > 0 the mesh carries the model's first E
   * expression directions as morph targets (POSITION displacements per unit
   * coefficient, named "expression_<e>" in the mesh's extras.targetNames) and
   * the animation a weights track of the mesh node; the values come with
   * mvfit_glb_writer_add_frames. Only the streaming writer of one body
   * (mvfit_glb_writer_new) takes E > 0. */
  size_t num_expression;
} mvfit_glb_options;

#define MVFIT_GLB_OPTIONS_VERSION 2
#define MVFIT_GLB_OPTIONS_INIT {MVFIT_GLB_OPTIONS_VERSION, 0, 30.0, 0}

/* Fills opts with the defaults of `version` (1 or 2; a version 1 struct, without
 * num_expression, is accepted everywhere as E = 0). Returns MVFIT_EVERSION for an
 * unknown version. */
MVFIT_EXTERN int mvfit_glb_options_init(mvfit_glb_options *opts, unsigned int version);

/* Writes one glTF 2.0 binary of a take: the skinned mesh (positions, normals,
 * JOINTS_0/WEIGHTS_0 with each vertex's 4 largest weights renormalized, inverse
 * bind matrices), the skeleton as a node per joint, and one animation with a
 * rotation channel per joint and a translation channel for the root.
 *  skin:        the rest-pose body (shape baked in)
 *  poses:       [num_frames][3 * num_joints] axis-angle rotation per joint, local to
 *               its parent (joint 0: the global orientation) - SMPL's layout
 *  trans:       [num_frames][3] translation added to every vertex (SMPL's transl)
 *  num_frames:  >= 1
 *  opts:        NULL for defaults; its num_expression must be 0 (MVFIT_EINVAL)
 * Pose-corrective blend shapes are not representable in glTF skinning and are
 * not exported. Returns 0, MVFIT_EINVAL, MVFIT_ENONFINITE, MVFIT_EVERSION,
 * MVFIT_ETREE (parents), MVFIT_EIO. */
MVFIT_EXTERN int mvfit_glb_write(const char *path, const mvfit_skin *skin, const double *poses,
                                 const double *trans, uint32_t num_frames,
                                 const mvfit_glb_options *opts);

/* The skin of a body model with shape `betas` baked in, written as above.
 * model: any mvfit_model (its posedirs are not exported); betas: num_betas values
 * (<= the model's count; the rest are 0; NULL if num_betas is 0). poses: [num_frames][3J],
 * trans: [num_frames][3] (the model's joint order, as mvfit's fit results give them).
 * Joint nodes are named with the model's joint names. Errors as mvfit_glb_write. */
MVFIT_EXTERN int mvfit_glb_write_model(const char *path, const mvfit_model *model,
                                       const double *betas, size_t num_betas,
                                       const double *poses, const double *trans,
                                       uint32_t num_frames, const mvfit_glb_options *opts);

typedef struct mvfit_glb_writer mvfit_glb_writer;

/* Starts the .glb of a take of `model`, frames to come in batches: memory does
 * not grow with the take (each frame's samples go to an unlinked spool file in
 * path's folder); the shape is given at the end (mvfit_glb_writer_finish). The
 * file is byte for byte the one mvfit_glb_write_model writes for the same
 * frames, shape and options. opts NULL = defaults. Returns 0, MVFIT_EINVAL
 * (NULL, bad options), MVFIT_EVERSION, MVFIT_EIO (path's folder missing or not
 * writable). */
MVFIT_EXTERN int mvfit_glb_writer_new(mvfit_glb_writer **out, const char *path, const mvfit_model *model,
                                      const mvfit_glb_options *opts);

/* Appends frames: poses [num_frames][3J] and trans [num_frames][3], as
 * mvfit_glb_write_model takes them. The whole batch is checked first: on an
 * error nothing of it is added. Returns 0, MVFIT_EINVAL (NULL, a finished
 * writer, a take too long for one .glb: 4 GiB), MVFIT_ENONFINITE, MVFIT_EIO. */
MVFIT_EXTERN int mvfit_glb_writer_add(mvfit_glb_writer *writer, const double *poses, const double *trans,
                                      size_t num_frames);

/* Appends frames with their expression coefficients: poses and trans as
 * mvfit_glb_writer_add, expressions [num_frames][E] with E the options'
 * num_expression (mvfit_fit_result_expression's values, the first E of them);
 * NULL: all 0, the neutral face. The whole batch is checked first. Returns 0,
 * MVFIT_EINVAL, MVFIT_ENONFINITE, MVFIT_EIO as mvfit_glb_writer_add. */
MVFIT_EXTERN int mvfit_glb_writer_add_frames(mvfit_glb_writer *writer, const double *poses,
                                             const double *trans, const double *expressions,
                                             size_t num_frames);

/* Writes `path` (atomically) with the body's shape `betas` baked in (num_betas
 * <= the model's; the rest 0; NULL if num_betas is 0). Returns 0, MVFIT_EINVAL
 * (NULL, num_betas too large, no frame added, already finished),
 * MVFIT_ENONFINITE (betas), MVFIT_EIO (then the writer is spent: free it). */
MVFIT_EXTERN int mvfit_glb_writer_finish(mvfit_glb_writer *writer, const double *betas, size_t num_betas);

/* Frees a writer; an unfinished one leaves nothing at its path. NULL: nothing happens. */
MVFIT_EXTERN void mvfit_glb_writer_free(mvfit_glb_writer *writer);

/* A scene of several people in one take, for a multi-person capture: one
 * skinned mesh and skeleton per person (its own shape), one animation. Joint
 * nodes are named with the model's joint names; each person's mesh node, mesh
 * and skin are named "person_<id>" (people in increasing id order). The frames
 * are the scene's (time = frame / fps, frame 0 first); a person is shown in
 * the frames given for it and hidden in every other: its root joint's scale is
 * 0 there (a STEP scale track keyed at frame 0 and where it appears or leaves;
 * glTF has no visibility, and scale 0 collapses the skinned mesh to a point),
 * and its rotation and translation tracks are keyed at its own frames only.
 * Streamed as mvfit_glb_writer: memory does not grow with the take (each
 * person's samples go to an unlinked spool file in path's folder); the shapes
 * may be given at any time before the end. */
typedef struct mvfit_glb_scene_writer mvfit_glb_scene_writer;

/* Starts the scene at path for people of `model` (kept alive by the writer).
 * opts: NULL for defaults (version <= MVFIT_GLB_OPTIONS_VERSION). Returns 0,
 * MVFIT_EINVAL (NULL, bad options), MVFIT_EVERSION, MVFIT_EIO (path's folder
 * missing or not writable); on an error *out is NULL. */
MVFIT_EXTERN int mvfit_glb_scene_writer_new(mvfit_glb_scene_writer **out, const char *path,
                                            const mvfit_model *model, const mvfit_glb_options *opts);

/* Appends num_frames frames of person `person_id` (>= 0): scene frames
 * first_frame .. first_frame + num_frames - 1, poses [num_frames][3J] and trans
 * [num_frames][3] as mvfit_glb_write_model takes them. A person's frames come
 * in increasing order: first_frame is after the last frame added for it (a
 * frame skipped in between is one it is hidden in); people may be interleaved
 * in any order. The whole batch is checked first: on MVFIT_EINVAL or
 * MVFIT_ENONFINITE nothing of it is added. Returns 0, MVFIT_EINVAL (NULL, a
 * negative id, frames not after the person's last, a finished writer, a take
 * too long for one .glb: 4 GiB), MVFIT_ENONFINITE, MVFIT_EIO (then the writer
 * is spent). */
MVFIT_EXTERN int mvfit_glb_scene_writer_add(mvfit_glb_scene_writer *writer, int32_t person_id,
                                            size_t first_frame, const double *poses,
                                            const double *trans, size_t num_frames);

/* Sets (or replaces) the shape of person `person_id`: betas num_betas values
 * (<= the model's, the rest 0; NULL if num_betas is 0), copied. Returns 0,
 * MVFIT_EINVAL (NULL, a negative id, num_betas too large, a finished writer),
 * MVFIT_ENONFINITE. */
MVFIT_EXTERN int mvfit_glb_scene_writer_set_shape(mvfit_glb_scene_writer *writer, int32_t person_id,
                                                  const double *betas, size_t num_betas);

/* Writes path (atomically). Every person with frames must have a shape, and
 * every shape a person with frames. Returns 0, MVFIT_EINVAL (NULL, no frame,
 * a person without shape or a shape without frames, already finished),
 * MVFIT_EIO (then the writer is spent: free it). */
MVFIT_EXTERN int mvfit_glb_scene_writer_finish(mvfit_glb_scene_writer *writer);

/* Frees a writer; an unfinished one leaves nothing at its path. NULL: nothing happens. */
MVFIT_EXTERN void mvfit_glb_scene_writer_free(mvfit_glb_scene_writer *writer);

/* ---------------------------------------------------------------- overlays */

typedef struct mvfit_overlay_options {
  unsigned int version;     /* MVFIT_OVERLAY_OPTIONS_VERSION */
  uint32_t width;           /* canvas size in pixels when there is no background */
  uint32_t height;
  uint32_t wireframe;       /* 1: draw triangle edges; 0: filled with simple shading */
  const char *background;   /* PNG or JPEG drawn under everything, or NULL for a blank
                               canvas; its size then replaces width/height */
  double mesh_opacity;      /* 0..1, default 0.6 */
  double min_confidence;    /* detections below it are drawn as a hollow marker;
                               confidence 0 is not drawn; default 0.3 */
  /* Version 2: the mesh's colour, red, green, blue in 0..1 (default 0.47, 0.67,
   * 1.0: light blue), e.g. one per person. */
  double mesh_color[3];
} mvfit_overlay_options;

#define MVFIT_OVERLAY_OPTIONS_VERSION 2
#define MVFIT_OVERLAY_OPTIONS_INIT \
  {MVFIT_OVERLAY_OPTIONS_VERSION, 640, 480, 0, NULL, 0.6, 0.3, {120.0 / 255, 170.0 / 255, 1.0}}

/* Fills opts with the defaults of `version` (1 or 2). Returns MVFIT_EVERSION
 * for an unknown version. A struct of version 1 (without mesh_color) is
 * accepted by mvfit_overlay_write and drawn in the default colour. */
MVFIT_EXTERN int mvfit_overlay_options_init(mvfit_overlay_options *opts, unsigned int version);

/* Draws a mesh seen by one camera, and that camera's 2D detections, into a PNG.
 *  pixels:      [num_vertices][2] projected vertex positions (u, v) in pixels
 *  cam_points:  [num_vertices][3] the vertices in the camera frame (x right, y down,
 *               z forward, metres): depth for hidden-surface removal and shading.
 *               Triangles with a vertex at z <= 0 are not drawn.
 *  faces:       [num_faces][3] 0-based
 *  keypoints:   [num_keypoints][3] detections (u, v, confidence), may be NULL if
 *               num_keypoints is 0
 *  edges:       [num_edges][2] keypoint ids joined by a line (the layout's skeleton),
 *               may be NULL if num_edges is 0
 *  fitted:      [num_keypoints][2] the fitted model's keypoints projected (u, v), drawn
 *               as small crosses; NULL to skip
 * Returns 0, MVFIT_EINVAL, MVFIT_EVERSION, MVFIT_EIO (background unreadable or output
 * unwritable), MVFIT_EFORMAT (background is not a PNG/JPEG). */
MVFIT_EXTERN int mvfit_overlay_write(const char *path, const mvfit_overlay_options *opts,
                                     const double *pixels, const double *cam_points,
                                     uint32_t num_vertices, const int32_t *faces,
                                     uint32_t num_faces, const double *keypoints,
                                     uint32_t num_keypoints, const int32_t *edges,
                                     uint32_t num_edges, const double *fitted);

/* ---------------------------------------------------------------- BVH */

typedef struct mvfit_bvh_options {
  unsigned int version; /* MVFIT_BVH_OPTIONS_VERSION */
  int32_t z_up;         /* 1: the poses are in a Z-up world (Pose2Sim, Qualisys): the root is
                           turned into BVH's Y-up, (x, y, z) -> (x, z, -y), as take.glb does;
                           0: Y-up already (the model's own frame) */
  double fps;           /* frames per second, > 0: Frame Time = 1 / fps (default 30) */
  double scale;         /* BVH units per metre, > 0: 100 = centimetres (default; MotionBuilder's
                           unit; in Blender import with Scale 0.01), 1 = metres */
} mvfit_bvh_options;

#define MVFIT_BVH_OPTIONS_VERSION 1
#define MVFIT_BVH_OPTIONS_INIT {MVFIT_BVH_OPTIONS_VERSION, 0, 30.0, 100.0}

/* Fills opts with the defaults of `version`. MVFIT_EINVAL (NULL), MVFIT_EVERSION. */
MVFIT_EXTERN int mvfit_bvh_options_init(mvfit_bvh_options *opts, unsigned int version);

typedef struct mvfit_bvh_writer mvfit_bvh_writer;

/* Starts the BVH file of a take of `model` with shape `betas` (num_betas <= the
 * model's; the rest 0; NULL if num_betas is 0): one joint per model joint, named
 * as the model names them (mvfit_model_joint_name), each OFFSET the joint's rest position minus its parent's
 * for that shape, End Sites at the mesh's extent beyond each leaf joint (top of
 * the head, finger tips, toes). The root has OFFSET 0 and six channels
 * (Xposition Yposition Zposition Zrotation Xrotation Yrotation) with the root
 * joint's absolute position; every other joint Zrotation Xrotation Yrotation
 * (degrees; the joint's local rotation is Rz Rx Ry), angles continuous from frame
 * to frame. `path` is written by mvfit_bvh_writer_finish. opts NULL = defaults.
 * Returns 0, MVFIT_EINVAL (NULL, num_betas too large, bad options), MVFIT_EVERSION,
 * MVFIT_ENONFINITE, MVFIT_EIO (path's folder missing or not writable). */
MVFIT_EXTERN int mvfit_bvh_writer_new(mvfit_bvh_writer **out, const char *path, const mvfit_model *model,
                                      const double *betas, size_t num_betas, const mvfit_bvh_options *opts);

/* Appends frames: poses [num_frames][3J] (J = the model's joints, 72 values for
 * SMPL; SMPL's layout: axis-angle per joint,
 * local to its parent, joint 0 the global orientation about the rest root joint),
 * trans [num_frames][3] (SMPL's transl, metres): the same parameters as a fit
 * result's. The whole batch is checked first: on an error nothing of it is added.
 * Returns 0, MVFIT_EINVAL (NULL, a finished writer), MVFIT_ENONFINITE, MVFIT_EIO. */
MVFIT_EXTERN int mvfit_bvh_writer_add(mvfit_bvh_writer *writer, const double *poses, const double *trans,
                                      size_t num_frames);

/* Writes `path` (atomically). Returns 0, MVFIT_EINVAL (NULL, no frame added,
 * already finished), MVFIT_EIO. */
MVFIT_EXTERN int mvfit_bvh_writer_finish(mvfit_bvh_writer *writer);

/* Frees a writer; an unfinished one leaves nothing at its path. NULL: nothing happens. */
MVFIT_EXTERN void mvfit_bvh_writer_free(mvfit_bvh_writer *writer);

/* The whole take at once: mvfit_bvh_writer_new + _add + _finish. num_frames >= 1. */
MVFIT_EXTERN int mvfit_bvh_write(const char *path, const mvfit_model *model, const double *betas,
                                 size_t num_betas, const double *poses, const double *trans,
                                 size_t num_frames, const mvfit_bvh_options *opts);

/* ---------------------------------------------------------------- points: .trc, CSV */

typedef enum mvfit_points_format {
  MVFIT_POINTS_TRC = 0, /* OpenSim marker file: the header OpenSim's TRC reader expects, tab-separated,
                           a missing point as three empty fields */
  MVFIT_POINTS_CSV = 1, /* frame,time,<name>_x,<name>_y,<name>_z,...; a missing point empty */
  MVFIT_POINTS_FORMAT_FORCE32 = 0x7FFFFFFF
} mvfit_points_format;

typedef struct mvfit_points_options {
  unsigned int version; /* MVFIT_POINTS_OPTIONS_VERSION */
  int32_t z_up;         /* 1: the points are in a Z-up world and are written Y-up as OpenSim wants,
                           (x, y, z) -> (y, z, x) (Pose2Sim's TRC axes); 0: as given */
  double fps;           /* time = frame / fps; a TRC's DataRate and CameraRate (default 30) */
  int32_t millimetres;  /* 1: millimetres; 0: metres (default) */
  int32_t reserved_;    /* padding; must be 0 */
} mvfit_points_options;

#define MVFIT_POINTS_OPTIONS_VERSION 1
#define MVFIT_POINTS_OPTIONS_INIT {MVFIT_POINTS_OPTIONS_VERSION, 0, 30.0, 0, 0}

/* Fills opts with the defaults of `version`. MVFIT_EINVAL (NULL), MVFIT_EVERSION. */
MVFIT_EXTERN int mvfit_points_options_init(mvfit_points_options *opts, unsigned int version);

typedef struct mvfit_points_writer mvfit_points_writer;

/* Starts a table of num_points named points per frame. names: num_points unique,
 * non-empty names without whitespace, commas or quotes (copied). `path` is
 * written by mvfit_points_writer_finish. opts NULL = defaults.
 * Returns 0, MVFIT_EINVAL (NULL, bad format, a bad or repeated name, bad
 * options), MVFIT_EVERSION, MVFIT_EIO (path's folder missing or not writable). */
MVFIT_EXTERN int mvfit_points_writer_new(mvfit_points_writer **out, const char *path, int format,
                                         const char *const *names, size_t num_points,
                                         const mvfit_points_options *opts);

/* Appends num_frames rows: frames [num_frames] their frame numbers, increasing
 * across calls (NULL: the numbers after the last row's, starting at 0); points
 * [num_frames][num_points][3] metres, a point with a NaN coordinate missing.
 * The whole batch is checked first: on an error nothing of it is added.
 * Returns 0, MVFIT_EINVAL (NULL, a finished writer, frames not increasing),
 * MVFIT_ENONFINITE (an infinite coordinate), MVFIT_EIO. */
MVFIT_EXTERN int mvfit_points_writer_add(mvfit_points_writer *writer, const int64_t *frames,
                                         const double *points, size_t num_frames);

/* Writes `path` (atomically). Returns 0, MVFIT_EINVAL (NULL, no row added,
 * already finished), MVFIT_EIO. */
MVFIT_EXTERN int mvfit_points_writer_finish(mvfit_points_writer *writer);

/* Frees a writer; an unfinished one leaves nothing at its path. NULL: nothing happens. */
MVFIT_EXTERN void mvfit_points_writer_free(mvfit_points_writer *writer);

/* The whole table at once: mvfit_points_writer_new + _add + _finish. */
MVFIT_EXTERN int mvfit_points_write(const char *path, int format, const char *const *names,
                                    size_t num_points, const int64_t *frames, const double *points,
                                    size_t num_frames, const mvfit_points_options *opts);

/* ---------------------------------------------------------------- virtual markers */

typedef struct mvfit_marker_set mvfit_marker_set;

/* One virtual marker on the body's surface: a vertex, or a point on a triangle. */
typedef struct mvfit_marker_desc {
  const char *name;     /* unique, non-empty, no whitespace, commas or quotes */
  int32_t vertices[3];  /* 1 to 3 mesh vertices, in the first slots; unused slots -1 */
  int32_t reserved_;    /* padding; must be 0 */
  double weights[3];    /* their weights, >= 0, summing to 1; unused slots 0 */
  double offset;        /* metres along the outward surface normal (a marker's radius and
                           base); |offset| <= 0.2; 0: on the skin */
} mvfit_marker_desc;

/* Reads a marker-set file (docs/formats.md, "Marker sets": JSON
 * {"format": "mvfit-markers-1", "markers": [{"name": "RASI", "vertex": 4321}, ...]})
 * for `model` (kept alive by the set). Errors name the file, the marker and the
 * field. Returns 0, MVFIT_EINVAL (NULL; a vertex the model does not have, a
 * repeated name, weights not summing to 1, a file made for another vertex count),
 * MVFIT_EIO, MVFIT_EFORMAT (not JSON, a wrong structure, an unknown key),
 * MVFIT_EMISSING, MVFIT_ENONFINITE. */
MVFIT_EXTERN int mvfit_marker_set_load(mvfit_marker_set **out, const char *path, const mvfit_model *model);

/* A marker set from num_markers descriptions (copied), checked as a file is. */
MVFIT_EXTERN int mvfit_marker_set_new(mvfit_marker_set **out, const mvfit_model *model,
                                      const mvfit_marker_desc *markers, size_t num_markers);

/* Frees a set. NULL: nothing happens. */
MVFIT_EXTERN void mvfit_marker_set_free(mvfit_marker_set *set);

/* *out = the number of markers. Returns 0 or MVFIT_EINVAL. */
MVFIT_EXTERN int mvfit_marker_set_count(size_t *out, const mvfit_marker_set *set);

/* *out = the name of marker `index` (owned by the set). MVFIT_EINVAL: NULL, index
 * out of range. */
MVFIT_EXTERN int mvfit_marker_set_name(const char **out, const mvfit_marker_set *set, size_t index);

/* The markers on the body with these parameters: out [count][3] metres. Only the
 * vertices involved are evaluated, never the whole mesh. capacity and *out_count
 * in markers; out NULL with capacity 0 asks for the count (returns 0); a smaller
 * capacity is MVFIT_EBUFSIZE (*out_count set, nothing written). betas: num_betas
 * values (<= the model's, the rest 0; NULL if 0); pose 3J (72 for SMPL) and trans 3 (NULL:
 * zeros). Returns 0, MVFIT_EINVAL, MVFIT_EBUFSIZE, MVFIT_ENONFINITE. */
MVFIT_EXTERN int mvfit_marker_set_positions(double *out, size_t capacity, size_t *out_count,
                                            const mvfit_marker_set *set, const double *betas,
                                            size_t num_betas, const double *pose, const double *trans);

#ifdef __cplusplus
}
#endif

#endif /* MVFIT_EXPORT_H */
