/*
 * mvfit/export.h - writing results people open in other tools: triangle meshes
 * (OBJ, PLY), a skinned and animated glTF 2.0 binary (.glb) of a whole take, and
 * overlay images (a projected mesh and 2D detections drawn over a camera image).
 *
 * Every function here takes plain caller arrays (row-major, documented per
 * argument), so it does not depend on how the arrays were made. Every writer is
 * atomic: it writes a temporary file beside `path` and renames it at the end, so
 * a failed call never leaves a partial file at `path`.
 *
 * Thread-safety: every function is reentrant; calls on different paths may run
 * in parallel.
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
} mvfit_glb_options;

#define MVFIT_GLB_OPTIONS_VERSION 1
#define MVFIT_GLB_OPTIONS_INIT {MVFIT_GLB_OPTIONS_VERSION, 0, 30.0}

/* Fills opts with defaults. Returns MVFIT_EVERSION for an unknown version. */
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
 *  opts:        NULL for defaults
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
} mvfit_overlay_options;

#define MVFIT_OVERLAY_OPTIONS_VERSION 1
#define MVFIT_OVERLAY_OPTIONS_INIT {MVFIT_OVERLAY_OPTIONS_VERSION, 640, 480, 0, NULL, 0.6, 0.3}

/* Fills opts with defaults. Returns MVFIT_EVERSION for an unknown version. */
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

#ifdef __cplusplus
}
#endif

#endif /* MVFIT_EXPORT_H */
