/*
 * mvfit/model.h - SMPL-family body models: loading, queries, LBS forward, saving.
 *
 * A model is SMPL's linear blend skinning model (design.md section 2): N mesh
 * vertices, F triangles, J joints on a tree rooted at joint 0 (SMPL's 24, SMPL-H's
 * 52, SMPL-X's 55, MANO's 16 or any other: query mvfit_model_num_joints and the
 * joint names, never assume them), B shape directions, 9 (J - 1) pose-corrective
 * directions (207 for SMPL) and named landmark vertices (nose, eyes, ears, toes,
 * heels...). It is loaded from an SMPL-format .npz file (keys v_template
 * (N,3), shapedirs (N,3,B), J_regressor (J,N), weights (N,J), kintree_table
 * (2,J), f (F,3); optional posedirs (N,3,9(J-1)) - absent or all zero means no
 * pose correctives -, landmark_names (L,), landmark_vertices (L,) and
 * joint_names (J,)) or created from the embedded default body ("makehuman":
 * MakeHuman's CC0 body on SMPL's 24 joints, docs/model.md).
 *
 * Thread-safety: an mvfit_model is immutable after creation. Any number of
 * threads may use the same model at the same time (every function below takes
 * it as const), and fitters created from it share it; free it once, after its
 * last use. Errors are reported per thread (mvfit_error_last()).
 *
 * Coordinates are metres, y up, +z the model's front (SMPL's convention).
 * Pose vectors are 3J doubles: J joints x axis-angle (x, y, z) in the model's
 * joint order, joint 0 being the global orientation (72 for SMPL's 24 joints).
 * Joint names: the file's joint_names when it has them, else by the joint count
 * as smplx names them (24 SMPL, 52 SMPL-H, 55 SMPL-X, 16 MANO), else "joint_<k>".
 */
#ifndef MVFIT_MODEL_H
#define MVFIT_MODEL_H

#include "common.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Opaque, immutable body model. */
typedef struct mvfit_model mvfit_model;

/* SMPL's counts (the default body's); other models have their own: query them. */
#define MVFIT_MODEL_NUM_JOINTS 24
#define MVFIT_MODEL_NUM_POSE_PARAMS 72

/* Summary of a model, filled by mvfit_model_get_info(). */
#define MVFIT_MODEL_INFO_VERSION 1
typedef struct mvfit_model_info {
  unsigned int version;   /* set to MVFIT_MODEL_INFO_VERSION before the call */
  int32_t num_vertices;   /* N */
  int32_t num_faces;      /* F */
  int32_t num_joints;     /* J (24 for SMPL and the default body) */
  int32_t num_betas;      /* B, shape directions the model has */
  int32_t num_landmarks;  /* L, named landmark vertices */
  int32_t num_pose_params; /* 3J */
  int32_t has_pose_correctives; /* 1 if the model has non-zero posedirs, else 0
                                   (the default body has none) */
  double rest_height;     /* metres: extent along y of the template mesh
                             (beta = 0, zero pose) */
  double rest_min[3];     /* axis-aligned bounds of the template mesh, metres */
  double rest_max[3];
} mvfit_model_info;
#define MVFIT_MODEL_INFO_INIT {MVFIT_MODEL_INFO_VERSION, 0, 0, 0, 0, 0, 0, 0, 0.0, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}}

/*
 * Loads an SMPL-format .npz model (float32 or float64 arrays; integer arrays of
 * any numpy integer dtype) or an official SMPL / SMPL-H / SMPL-X .pkl file (a
 * Python pickle, read natively by a strict reader that runs nothing; told from
 * an .npz by its first byte), validates it and returns a new handle in *out.
 * When the file has no landmark keys and the model has SMPL's 6890 vertices,
 * smplx's landmark vertex ids are used (nose, right_eye, left_eye, right_ear,
 * left_ear, left_big_toe, left_small_toe, left_heel, right_big_toe,
 * right_small_toe, right_heel); otherwise the model has no landmarks. An
 * SMPL-X file's face embedding (lmk_faces_idx, lmk_bary_coords and, when
 * present, dynamic_lmk_faces_idx / dynamic_lmk_bary_coords, as smplx reads
 * them) adds the iBUG-68 face points as landmarks face_17..face_67 (static) and
 * face_0..face_16 (the jaw contour, the dynamic table's frontal row 0), each a
 * point inside a triangle (mvfit_model_landmark_triangle).
 *
 * out:  receives the model (set to NULL on failure); free with mvfit_model_free.
 * path: file name (UTF-8, NUL-terminated).
 * Returns 0, or MVFIT_EINVAL (NULL argument), MVFIT_EIO (cannot open/read),
 * MVFIT_EFORMAT (not a zip / not an .npz / bad .npy header; a .pkl that names
 * anything but numpy arrays, chumpy Ch and scipy csc_matrix objects, or holds
 * an opcode mvfit does not read: the message names offset and opcode or
 * global - docs/model.md), MVFIT_ETRUNCATED
 * (file cut short), MVFIT_EMISSING (a required key is absent; the message names
 * it), MVFIT_ESHAPE (wrong shape or non-numeric dtype; the message names the key
 * with expected and actual shapes), MVFIT_ENONFINITE (NaN/Inf), MVFIT_ETREE
 * (kintree_table parents are not a tree rooted at joint 0), MVFIT_EWEIGHTS
 * (a skinning-weight row does not sum to 1 +- 1e-3), MVFIT_ENOMEM.
 */
MVFIT_EXTERN int mvfit_model_load(mvfit_model **out, const char *path);

/*
 * The embedded default model ("makehuman": MakeHuman's CC0 body converted to
 * SMPL's 24-joint tree, T-pose and axes, with 10 shape directions, the artist's
 * skinning weights and named landmarks; compiled into the library, nothing is
 * read from disk). Loaded once per process on first use (30-40 ms and 14 MB on
 * a shared 2-core VM, docs/model.md);
 * each call returns a new handle to it.
 * out: receives the model; free with mvfit_model_free.
 * Returns 0, MVFIT_EINVAL (out is NULL) or MVFIT_ENOMEM.
 */
MVFIT_EXTERN int mvfit_model_new_default(mvfit_model **out);

/* Releases a model handle. If model is NULL nothing occurs. */
MVFIT_EXTERN void mvfit_model_free(mvfit_model *model);

/*
 * Counts. Each returns the count (>= 0), or MVFIT_EINVAL if model is NULL.
 */
MVFIT_EXTERN int mvfit_model_num_vertices(const mvfit_model *model);
MVFIT_EXTERN int mvfit_model_num_faces(const mvfit_model *model);
MVFIT_EXTERN int mvfit_model_num_joints(const mvfit_model *model);   /* J */
MVFIT_EXTERN int mvfit_model_num_betas(const mvfit_model *model);
MVFIT_EXTERN int mvfit_model_num_landmarks(const mvfit_model *model);
/* *out = E, the model's expression directions (SMPL-X: 10 or 100; 0 for models
 * without). Returns 0 or MVFIT_EINVAL (NULL). */
MVFIT_EXTERN int mvfit_model_num_expression(size_t *out, const mvfit_model *model);

/*
 * Fills *out with the model's counts and rest-pose extent.
 * out->version must be MVFIT_MODEL_INFO_VERSION (use MVFIT_MODEL_INFO_INIT).
 * Returns 0, MVFIT_EINVAL (NULL argument) or MVFIT_EVERSION.
 */
MVFIT_EXTERN int mvfit_model_get_info(const mvfit_model *model, mvfit_model_info *out);

/*
 * The model's name: "makehuman" for the default, the file name without ".npz" or ".pkl"
 * for a loaded file. *out points into the model (valid while it lives).
 * Returns 0 or MVFIT_EINVAL.
 */
MVFIT_EXTERN int mvfit_model_name(const mvfit_model *model, const char **out);

/*
 * Copies the triangles into faces_out: row-major [face][3] vertex indices
 * (0-based, counter-clockwise seen from outside). capacity is the number of
 * int32_t values faces_out holds; it must be >= 3 * num_faces. *count_out
 * (optional, may be NULL) receives the number of faces; it is set even when
 * the buffer is too small, and faces_out may be NULL with capacity 0 to query
 * the count only.
 * Returns 0, MVFIT_EINVAL (model NULL, or faces_out NULL with capacity > 0) or
 * MVFIT_EBUFSIZE (capacity too small; nothing is written).
 */
MVFIT_EXTERN int mvfit_model_faces(const mvfit_model *model, int32_t *faces_out,
                                   size_t capacity, size_t *count_out);

/*
 * Copies the J parent indices into parents_out (parents_out[0] == -1, the
 * root; every other entry is another joint). capacity must be >= J.
 * Returns 0, MVFIT_EINVAL or MVFIT_EBUFSIZE.
 */
MVFIT_EXTERN int mvfit_model_parents(const mvfit_model *model, int32_t *parents_out,
                                     size_t capacity);

/*
 * The parent of every joint, out[j] (out[0] == -1, the root); a parent may
 * come after its child in the order (the tree is validated: one root, no
 * cycle). capacity and *out_count count joints; out NULL with capacity 0 asks
 * for the count (J). Returns 0, MVFIT_EINVAL (model NULL, out NULL with
 * capacity > 0), MVFIT_EBUFSIZE (capacity < J: *out_count is set, nothing is
 * written).
 */
MVFIT_EXTERN int mvfit_model_joint_parents(int32_t *out, size_t capacity, size_t *out_count,
                                           const mvfit_model *model);

/*
 * The name of joint `joint` (0..J-1): SMPL's "pelvis", "left_hip", ...,
 * SMPL-H's "left_index1", ..., SMPL-X's "jaw", ... *out lives as long as the
 * model. Returns 0, MVFIT_EINVAL (NULL argument or joint out of range).
 */
MVFIT_EXTERN int mvfit_model_joint_name(const mvfit_model *model, int32_t joint,
                                        const char **out);

/*
 * Index of the joint named `name` (exact, case-sensitive) in *index_out.
 * Returns 0, MVFIT_EINVAL or MVFIT_ENOTFOUND.
 */
MVFIT_EXTERN int mvfit_model_joint_find(const mvfit_model *model, const char *name,
                                        int32_t *index_out);

/*
 * Index (0..L-1) of the landmark named `name` (exact, case-sensitive) in
 * *index_out. Returns 0, MVFIT_EINVAL or MVFIT_ENOTFOUND (no such landmark).
 */
MVFIT_EXTERN int mvfit_model_landmark_find(const mvfit_model *model, const char *name,
                                           int32_t *index_out);

/*
 * Name of landmark `index` (0..L-1). *out points into the model (valid while it
 * lives). Returns 0 or MVFIT_EINVAL (NULL argument or index out of range).
 */
MVFIT_EXTERN int mvfit_model_landmark_name(const mvfit_model *model, int32_t index,
                                           const char **out);

/*
 * Mesh vertex (0..N-1) of landmark `index` in *vertex_out.
 * Returns 0 or MVFIT_EINVAL (NULL argument or index out of range).
 */
MVFIT_EXTERN int mvfit_model_landmark_vertex(const mvfit_model *model, int32_t index,
                                             int32_t *vertex_out);

/*
 * The triangle landmark `index` lies in: out_vertices[3] mesh vertices and
 * out_weights[3] their barycentric weights (sum 1); the landmark is
 * sum_k out_weights[k] * vertex out_vertices[k] of the posed mesh. A landmark
 * that is one vertex gives {v, v, v} and {1, 0, 0};
 * mvfit_model_landmark_vertex gives the heaviest of the three.
 * Returns 0 or MVFIT_EINVAL (NULL argument or index >= L).
 */
MVFIT_EXTERN int mvfit_model_landmark_triangle(int32_t out_vertices[3], double out_weights[3],
                                               const mvfit_model *model, size_t index);

/*
 * Linear blend skinning forward, exactly as smplx's lbs():
 * vertices = LBS(v_template + shapedirs * betas, pose) + trans, and the J
 * posed joints + trans.
 *
 * betas:     num_betas shape coefficients (num_betas <= num_betas of the model;
 *            the rest are 0). May be NULL if num_betas is 0.
 * pose:      3J axis-angle values (the model's joint order), or NULL for the
 *            zero pose.
 * trans:     3 values (metres), or NULL for no translation.
 * vertices_out: row-major [vertex][x, y, z], or NULL to skip the mesh;
 *            vertices_capacity (doubles) must then be >= 3 * num_vertices.
 * joints_out: row-major [joint][x, y, z], or NULL to skip the joints;
 *            joints_capacity (doubles) must then be >= 3J.
 * Returns 0, MVFIT_EINVAL (model NULL, num_betas too large, betas NULL with
 * num_betas > 0), MVFIT_ENONFINITE (NaN/Inf in betas, pose or trans) or
 * MVFIT_EBUFSIZE (a buffer too small; nothing is written).
 * Thread-safe: concurrent calls on one model are allowed.
 */
MVFIT_EXTERN int mvfit_model_forward(const mvfit_model *model, const double *betas,
                                     size_t num_betas, const double *pose,
                                     const double *trans, double *vertices_out,
                                     size_t vertices_capacity, double *joints_out,
                                     size_t joints_capacity);

/*
 * The same forward with SMPL-X's expression coefficients (added with the
 * model's expression directions before the rest joints are regressed, as smplx
 * concatenates [betas, expression]): out_vertices [N][3] (vertices_capacity in
 * vertices) and out_joints [J][3] (joints_capacity in joints), either NULL to
 * skip it. expression: num_expression values (<= mvfit_model_num_expression;
 * NULL with 0 for the neutral face); betas, pose and trans as above.
 * Returns 0, MVFIT_EINVAL (model NULL, a count too large, a NULL array with a
 * count > 0), MVFIT_ENONFINITE or MVFIT_EBUFSIZE (nothing written).
 */
MVFIT_EXTERN int mvfit_model_forward_expression(double *out_vertices, size_t vertices_capacity,
                                                double *out_joints, size_t joints_capacity,
                                                const mvfit_model *model, const double *betas,
                                                size_t num_betas, const double *expression,
                                                size_t num_expression, const double *pose,
                                                const double *trans);

/*
 * Writes the model as an SMPL-format .npz (float64 arrays, int32 f and
 * kintree_table, plus landmark_names / landmark_vertices, and for triangle
 * landmarks landmark_triangles (L,3) / landmark_bary (L,3)), readable by
 * mvfit_model_load, numpy and smplx. The file is written to a temporary name
 * and renamed, so `path` is never left partially written.
 * Returns 0, MVFIT_EINVAL or MVFIT_EIO.
 */
MVFIT_EXTERN int mvfit_model_save_npz(const mvfit_model *model, const char *path);

#ifdef __cplusplus
}
#endif

#endif /* MVFIT_MODEL_H */
