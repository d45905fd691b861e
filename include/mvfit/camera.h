/*
 * mvfit/camera.h - calibrated cameras and camera rigs.
 *
 * A rig is an ordered set of named cameras. Each camera has:
 *  - intrinsics K = [fx skew cx; 0 fy cy; 0 0 1] in pixels and an image size;
 *  - a lens distortion: none, OpenCV's (rational) model or OpenCV's fisheye model;
 *  - extrinsics world -> camera: x_cam = R * x_world + t, t in metres. The camera
 *    looks along +z, x to the right, y down (OpenCV's convention).
 *
 * A loaded rig is immutable: it may be shared by any number of threads. Units are
 * metres everywhere; files in other units are converted when the format says so
 * (Qualisys: millimetres) and otherwise rejected with MVFIT_EUNITS unless the
 * caller gives the scale (mvfit_rig_load_options.units_to_metres).
 */
#ifndef MVFIT_CAMERA_H
#define MVFIT_CAMERA_H

#include "common.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct mvfit_rig mvfit_rig;

/* Lens distortion models, applied to the normalized coordinates (x, y) = (X/Z, Y/Z). */
typedef enum mvfit_distortion_model {
  /* No distortion; distortion[] is ignored and must be 0. */
  MVFIT_DISTORTION_NONE = 0,
  /* OpenCV's model (cv::projectPoints): distortion = {k1, k2, p1, p2, k3, k4, k5, k6};
   * r2 = x^2 + y^2, radial = (1 + k1 r2 + k2 r2^2 + k3 r2^3) / (1 + k4 r2 + k5 r2^2 + k6 r2^3),
   * x' = x radial + 2 p1 x y + p2 (r2 + 2 x^2), y' = y radial + p1 (r2 + 2 y^2) + 2 p2 x y.
   * Coefficients a file does not give are 0 (so 4 and 5 coefficient files fit). */
  MVFIT_DISTORTION_OPENCV = 1,
  /* OpenCV's fisheye model (cv::fisheye): distortion = {k1, k2, k3, k4, 0, 0, 0, 0};
   * r = |(x, y)|, theta = atan(r), theta_d = theta (1 + k1 theta^2 + k2 theta^4 +
   * k3 theta^6 + k4 theta^8), (x', y') = (theta_d / r) (x, y). */
  MVFIT_DISTORTION_FISHEYE = 2,
  MVFIT_DISTORTION_MODEL_FORCE32 = 0x7FFFFFFF
} mvfit_distortion_model;

#define MVFIT_CAMERA_NAME_MAX 64

/* One camera as plain data (all fields fixed-size; 280 bytes, no implicit padding). */
typedef struct mvfit_camera_desc {
  char name[MVFIT_CAMERA_NAME_MAX]; /* UTF-8, NUL-terminated, unique in a rig, non-empty */
  int32_t width;                    /* image size in pixels; 0 = unknown */
  int32_t height;
  double fx, fy;                    /* focal lengths in pixels, > 0 */
  double cx, cy;                    /* principal point in pixels */
  double skew;                      /* K[0][1] in pixels (usually 0) */
  int32_t distortion_model;         /* an mvfit_distortion_model */
  int32_t reserved_;                /* padding; set to 0 */
  double distortion[8];             /* see mvfit_distortion_model */
  double rotation[9];               /* R world -> camera, row-major, orthonormal, det +1 */
  double translation[3];            /* t world -> camera, metres */
} mvfit_camera_desc;

/* Fills *out with an unnamed camera: identity rotation, zero translation, no
 * distortion, zero intrinsics (the caller must set name, fx, fy, cx, cy).
 * Returns 0, or MVFIT_EINVAL if out is NULL. */
MVFIT_EXTERN int mvfit_camera_desc_init(mvfit_camera_desc *out);

/* Rodrigues vector (axis * angle, radians) <-> row-major 3x3 rotation matrix.
 * mvfit_rotation_from_matrix checks that R is a rotation (|R^T R - I| < 1e-6,
 * det > 0): otherwise MVFIT_EINVAL. Non-finite input: MVFIT_ENONFINITE. */
MVFIT_EXTERN int mvfit_rotation_to_matrix(double out_matrix[9], const double rodrigues[3]);
MVFIT_EXTERN int mvfit_rotation_from_matrix(double out_rodrigues[3], const double matrix[9]);

/* Calibration file formats. */
typedef enum mvfit_calib_format {
  MVFIT_CALIB_AUTO = 0,   /* reading: detect by content; writing: by file extension */
  MVFIT_CALIB_TOML = 1,   /* Pose2Sim / aniposelib TOML ([cam_NN] tables) */
  MVFIT_CALIB_YAML = 2,   /* OpenCV FileStorage YAML as EasyMocap writes (intri/extri) */
  MVFIT_CALIB_QUALISYS = 3, /* Qualisys .qca.txt XML (read only) */
  MVFIT_CALIB_JSON = 4,   /* mvfit's own JSON (docs/calibration.md) */
  MVFIT_CALIB_FORMAT_FORCE32 = 0x7FFFFFFF
} mvfit_calib_format;

typedef struct mvfit_rig_load_options {
  unsigned int version;   /* MVFIT_RIG_LOAD_OPTIONS_VERSION */
  int32_t format;         /* an mvfit_calib_format; MVFIT_CALIB_AUTO (default) detects it */
  /* Scale from the file's length unit to metres, applied to translations. 0 (default)
   * means the format's own unit: millimetres for Qualisys, the "units" key for JSON,
   * metres for TOML and YAML - and then a camera more than 100 m from the origin is
   * taken as a unit mistake and rejected with MVFIT_EUNITS. > 0: multiply by it
   * (e.g. 0.001 for a TOML written in millimetres); no plausibility check. */
  double units_to_metres;
} mvfit_rig_load_options;

#define MVFIT_RIG_LOAD_OPTIONS_VERSION 1
#define MVFIT_RIG_LOAD_OPTIONS_INIT {MVFIT_RIG_LOAD_OPTIONS_VERSION, MVFIT_CALIB_AUTO, 0.0}

/* Initialises *opts to the defaults of the given version. MVFIT_EVERSION for an
 * unknown version, MVFIT_EINVAL for NULL. */
MVFIT_EXTERN int mvfit_rig_load_options_init(mvfit_rig_load_options *opts, unsigned int version);

/* Creates a rig from `count` (>= 1) camera descriptions, copied. Every field is
 * checked (finite, fx/fy > 0, R a rotation, names unique and NUL-terminated,
 * distortion model known): MVFIT_EINVAL / MVFIT_ENONFINITE with the camera named.
 * *out is set only on success; free with mvfit_rig_free. */
MVFIT_EXTERN int mvfit_rig_new(mvfit_rig **out, const mvfit_camera_desc *cameras, size_t count);

/* Loads a calibration file, its format detected by content (not by extension):
 * TOML, mvfit JSON, Qualisys XML or OpenCV YAML. For YAML, a file holding both
 * intrinsics (K_) and extrinsics (R_/Rot_, T_) is read alone; an intri.yml holding
 * only intrinsics is paired with the extri.yml beside it. Errors: MVFIT_EIO (cannot
 * read), MVFIT_EFORMAT (unknown format, syntax error, empty file), MVFIT_ETRUNCATED
 * (ends mid-way), MVFIT_EMISSING (a required key), MVFIT_ESHAPE (wrong type or size),
 * MVFIT_ENONFINITE, MVFIT_EINVAL (an invalid camera), MVFIT_EUNITS; the message names
 * the file, camera and key. options may be NULL (defaults). Cameras keep file order. */
MVFIT_EXTERN int mvfit_rig_load(mvfit_rig **out, const char *path);
MVFIT_EXTERN int mvfit_rig_load_opts(mvfit_rig **out, const char *path,
                                     const mvfit_rig_load_options *options);

/* Loads an EasyMocap intri.yml + extri.yml pair. Cameras are those listed under
 * `names` in intri.yml, in that order; each needs K_<name>, dist_<name> or D_<name>
 * (optional: zero distortion), and in extri.yml R_<name> (Rodrigues) or Rot_<name>
 * (3x3) and T_<name>. Image size from H_<name>/W_<name> when present, else 0.
 * Errors as mvfit_rig_load. */
MVFIT_EXTERN int mvfit_rig_load_pair(mvfit_rig **out, const char *intri_path,
                                     const char *extri_path,
                                     const mvfit_rig_load_options *options);

/* Writes the rig in `format` (MVFIT_CALIB_AUTO: from the extension .toml, .yml/.yaml,
 * .json). Qualisys cannot be written (MVFIT_EINVAL). YAML written to one file holds
 * intrinsics and extrinsics together and is read back by mvfit_rig_load. Numbers
 * are written with 17 significant digits, so a round trip is exact. MVFIT_EIO if
 * the file cannot be written. */
MVFIT_EXTERN int mvfit_rig_save(const mvfit_rig *rig, const char *path, int format);

/* Writes an EasyMocap-style intri.yml + extri.yml pair. */
MVFIT_EXTERN int mvfit_rig_save_pair(const mvfit_rig *rig, const char *intri_path,
                                     const char *extri_path);

/* Releases a rig. NULL: nothing happens. */
MVFIT_EXTERN void mvfit_rig_free(mvfit_rig *rig);

/* Number of cameras. */
MVFIT_EXTERN int mvfit_rig_camera_count(size_t *out, const mvfit_rig *rig);

/* Copies camera `index` into *out. MVFIT_EINVAL if index >= count; MVFIT_EBUFSIZE
 * if its name (read from a file) is longer than MVFIT_CAMERA_NAME_MAX - 1 bytes. */
MVFIT_EXTERN int mvfit_rig_camera(mvfit_camera_desc *out, const mvfit_rig *rig, size_t index);

/* Index of the camera called `name`; MVFIT_ENOTFOUND if none. */
MVFIT_EXTERN int mvfit_rig_find_camera(size_t *out_index, const mvfit_rig *rig, const char *name);

/* Camera centre in world coordinates (metres): -R^T t. */
MVFIT_EXTERN int mvfit_rig_camera_centre(double out[3], const mvfit_rig *rig, size_t index);

/* Projects `count` world points (points: [count][x, y, z], metres) through camera
 * `index` with its distortion: out_pixels [count][u, v]. out_jacobians, if not NULL,
 * receives d(u, v)/d(x, y, z) per point, [count][2][3] row-major. A point that is not
 * in front of the camera (camera-frame z <= 0) gets NaN pixels and NaN Jacobian; the
 * call still succeeds (it is a property of the point, not an error). Non-finite
 * input points: MVFIT_ENONFINITE. */
MVFIT_EXTERN int mvfit_rig_project(double *out_pixels, double *out_jacobians,
                                   const mvfit_rig *rig, size_t index,
                                   const double *points, size_t count);

typedef enum mvfit_undistort_output {
  MVFIT_UNDISTORT_NORMALIZED = 0, /* (x, y) = (X/Z, Y/Z), as cv::undistortPoints without P */
  MVFIT_UNDISTORT_PIXELS = 1,     /* K (x, y, 1): undistorted pixels, as with P = K */
  MVFIT_UNDISTORT_OUTPUT_FORCE32 = 0x7FFFFFFF
} mvfit_undistort_output;

/* Removes the lens distortion from `count` pixels (pixels: [count][u, v]):
 * out [count][2] in the chosen mvfit_undistort_output. Solved to 1e-9 px (Newton
 * on the distortion, not OpenCV's fixed 5 iterations), so re-distorting gives the
 * input back. A pixel whose inverse does not exist (beyond the fold of a strong
 * distortion) gets NaN; the call still succeeds. Non-finite input: MVFIT_ENONFINITE. */
MVFIT_EXTERN int mvfit_rig_undistort(double *out, const mvfit_rig *rig, size_t index,
                                     const double *pixels, size_t count, int output);

#ifdef __cplusplus
}
#endif

#endif /* MVFIT_CAMERA_H */
