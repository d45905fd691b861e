// C API of cameras and rigs (include/mvfit/camera.h).
#include <cmath>
#include <cstddef>
#include <cstring>
#include <limits>
#include <memory>

#include "capi/guard.hpp"
#include "capi/rig_handle.hpp"
#include "core/camera/rotation.hpp"
#include "io/calib/calib.hpp"
#include "mvfit/camera.h"

static_assert(sizeof(mvfit_camera_desc) == 280, "mvfit_camera_desc layout");
static_assert(offsetof(mvfit_camera_desc, width) == 64, "mvfit_camera_desc layout");
static_assert(offsetof(mvfit_camera_desc, fx) == 72, "mvfit_camera_desc layout");
static_assert(offsetof(mvfit_camera_desc, distortion_model) == 112, "mvfit_camera_desc layout");
static_assert(offsetof(mvfit_camera_desc, distortion) == 120, "mvfit_camera_desc layout");
static_assert(offsetof(mvfit_camera_desc, rotation) == 184, "mvfit_camera_desc layout");
static_assert(offsetof(mvfit_camera_desc, translation) == 256, "mvfit_camera_desc layout");
static_assert(sizeof(mvfit_rig_load_options) == 16, "mvfit_rig_load_options layout");
static_assert(static_cast<int>(mvfit::calib::Format::toml) == MVFIT_CALIB_TOML, "format enum");
static_assert(static_cast<int>(mvfit::calib::Format::yaml) == MVFIT_CALIB_YAML, "format enum");
static_assert(static_cast<int>(mvfit::calib::Format::qualisys) == MVFIT_CALIB_QUALISYS, "format enum");
static_assert(static_cast<int>(mvfit::calib::Format::json) == MVFIT_CALIB_JSON, "format enum");

namespace {
using mvfit::Camera;
using mvfit::Errc;
using mvfit::fail;

Camera from_desc(const mvfit_camera_desc& d, size_t index) {
  const std::string who = "cameras[" + std::to_string(index) + "]";
  if (!std::memchr(d.name, '\0', sizeof d.name))
    fail(Errc::inval, who + ": name is not NUL-terminated within MVFIT_CAMERA_NAME_MAX bytes");
  Camera c;
  c.name = d.name;
  c.width = d.width;
  c.height = d.height;
  c.fx = d.fx; c.fy = d.fy; c.cx = d.cx; c.cy = d.cy; c.skew = d.skew;
  if (d.distortion_model < MVFIT_DISTORTION_NONE || d.distortion_model > MVFIT_DISTORTION_FISHEYE)
    fail(Errc::inval, who + ": unknown distortion_model " + std::to_string(d.distortion_model));
  c.model = static_cast<mvfit::Distortion>(d.distortion_model);
  for (int i = 0; i < 8; ++i) c.dist[static_cast<size_t>(i)] = d.distortion[i];
  for (int i = 0; i < 9; ++i) c.R(i / 3, i % 3) = d.rotation[i];
  c.t = Eigen::Vector3d(d.translation[0], d.translation[1], d.translation[2]);
  try {
    mvfit::validate(c);
  } catch (const mvfit::Error& e) {
    fail(e.code(), who + ": " + e.what());
  }
  return c;
}

void to_desc(const Camera& c, mvfit_camera_desc* d) {
  std::memset(d, 0, sizeof *d);
  std::strncpy(d->name, c.name.c_str(), MVFIT_CAMERA_NAME_MAX - 1);
  d->width = c.width;
  d->height = c.height;
  d->fx = c.fx; d->fy = c.fy; d->cx = c.cx; d->cy = c.cy; d->skew = c.skew;
  d->distortion_model = static_cast<int32_t>(c.model);
  for (int i = 0; i < 8; ++i) d->distortion[i] = c.dist[static_cast<size_t>(i)];
  for (int i = 0; i < 9; ++i) d->rotation[i] = c.R(i / 3, i % 3);
  for (int i = 0; i < 3; ++i) d->translation[i] = c.t(i);
}

mvfit::calib::LoadOptions load_options(const mvfit_rig_load_options* o) {
  mvfit::calib::LoadOptions out;
  if (!o) return out;
  if (o->version != MVFIT_RIG_LOAD_OPTIONS_VERSION)
    fail(Errc::version, "unsupported mvfit_rig_load_options version " + std::to_string(o->version));
  if (o->format < MVFIT_CALIB_AUTO || o->format > MVFIT_CALIB_JSON)
    fail(Errc::inval, "options.format is not an mvfit_calib_format");
  if (!std::isfinite(o->units_to_metres) || o->units_to_metres < 0)
    fail(Errc::inval, "options.units_to_metres must be finite and >= 0");
  out.format = static_cast<mvfit::calib::Format>(o->format);
  out.units_to_metres = o->units_to_metres;
  return out;
}

const Camera& camera_of(const mvfit_rig* rig, size_t index) {
  const mvfit::Rig& r = mvfit::capi::rig_of(rig);
  if (index >= static_cast<size_t>(r.size()))
    fail(Errc::inval, "camera index " + std::to_string(index) + " out of range (rig has " +
                          std::to_string(r.size()) + " cameras)");
  return r[static_cast<int>(index)];
}

mvfit_rig* wrap(mvfit::Rig rig) { return new mvfit_rig{std::move(rig)}; }

// Both entry points report errors under their own name.
int rig_load(const char* function, mvfit_rig** out, const char* path, const mvfit_rig_load_options* options) {
  return mvfit::capi::guard(function, [&] {
    MVFIT_CHECK_NOT_NULL(out);
    MVFIT_CHECK_NOT_NULL(path);
    *out = wrap(mvfit::calib::load(path, load_options(options)));
  });
}

}  // namespace

extern "C" {

int mvfit_camera_desc_init(mvfit_camera_desc* out) {
  return mvfit::capi::guard(__func__, [&] {
    MVFIT_CHECK_NOT_NULL(out);
    std::memset(out, 0, sizeof *out);
    out->rotation[0] = out->rotation[4] = out->rotation[8] = 1.0;
  });
}

int mvfit_rotation_to_matrix(double out_matrix[9], const double r[3]) {
  return mvfit::capi::guard(__func__, [&] {
    MVFIT_CHECK_NOT_NULL(out_matrix);
    MVFIT_CHECK_NOT_NULL(r);
    const Eigen::Vector3d v(r[0], r[1], r[2]);
    if (!v.allFinite()) fail(Errc::nonfinite, "rodrigues vector is not finite");
    const Eigen::Matrix3d R = mvfit::rodrigues_to_matrix(v);
    for (int i = 0; i < 9; ++i) out_matrix[i] = R(i / 3, i % 3);
  });
}

int mvfit_rotation_from_matrix(double out_r[3], const double m[9]) {
  return mvfit::capi::guard(__func__, [&] {
    MVFIT_CHECK_NOT_NULL(out_r);
    MVFIT_CHECK_NOT_NULL(m);
    Eigen::Matrix3d R;
    for (int i = 0; i < 9; ++i) R(i / 3, i % 3) = m[i];
    if (!R.allFinite()) fail(Errc::nonfinite, "matrix is not finite");
    if (!mvfit::is_rotation(R)) fail(Errc::inval, "matrix is not a rotation (orthonormal, det +1)");
    const Eigen::Vector3d v = mvfit::matrix_to_rodrigues(R);
    for (int i = 0; i < 3; ++i) out_r[i] = v(i);
  });
}

int mvfit_rig_load_options_init(mvfit_rig_load_options* opts, unsigned int version) {
  return mvfit::capi::guard(__func__, [&] {
    MVFIT_CHECK_NOT_NULL(opts);
    if (version != MVFIT_RIG_LOAD_OPTIONS_VERSION)
      fail(Errc::version, "unsupported mvfit_rig_load_options version " + std::to_string(version));
    const mvfit_rig_load_options d = MVFIT_RIG_LOAD_OPTIONS_INIT;
    *opts = d;
  });
}

int mvfit_rig_new(mvfit_rig** out, const mvfit_camera_desc* cameras, size_t count) {
  return mvfit::capi::guard(__func__, [&] {
    MVFIT_CHECK_NOT_NULL(out);
    MVFIT_CHECK_NOT_NULL(cameras);
    MVFIT_CHECK_ARG(count >= 1, "count must be >= 1");
    mvfit::Rig rig;
    for (size_t i = 0; i < count; ++i) {
      Camera c = from_desc(cameras[i], i);
      if (rig.find(c.name) >= 0) fail(Errc::inval, "cameras[" + std::to_string(i) + "]: duplicate name '" + c.name + "'");
      rig.add(std::move(c));
    }
    *out = wrap(std::move(rig));
  });
}

int mvfit_rig_load(mvfit_rig** out, const char* path) { return rig_load(__func__, out, path, nullptr); }

int mvfit_rig_load_opts(mvfit_rig** out, const char* path, const mvfit_rig_load_options* options) {
  return rig_load(__func__, out, path, options);
}

int mvfit_rig_load_pair(mvfit_rig** out, const char* intri_path, const char* extri_path,
                        const mvfit_rig_load_options* options) {
  return mvfit::capi::guard(__func__, [&] {
    MVFIT_CHECK_NOT_NULL(out);
    MVFIT_CHECK_NOT_NULL(intri_path);
    MVFIT_CHECK_NOT_NULL(extri_path);
    *out = wrap(mvfit::calib::load_yaml_pair(intri_path, extri_path, load_options(options)));
  });
}

int mvfit_rig_save(const mvfit_rig* rig, const char* path, int format) {
  return mvfit::capi::guard(__func__, [&] {
    MVFIT_CHECK_NOT_NULL(path);
    const mvfit::Rig& r = mvfit::capi::rig_of(rig);
    MVFIT_CHECK_ARG(format >= MVFIT_CALIB_AUTO && format <= MVFIT_CALIB_JSON, "format is not an mvfit_calib_format");
    mvfit::calib::save(r, path, static_cast<mvfit::calib::Format>(format));
  });
}

int mvfit_rig_save_pair(const mvfit_rig* rig, const char* intri_path, const char* extri_path) {
  return mvfit::capi::guard(__func__, [&] {
    MVFIT_CHECK_NOT_NULL(intri_path);
    MVFIT_CHECK_NOT_NULL(extri_path);
    mvfit::calib::save_yaml_pair(mvfit::capi::rig_of(rig), intri_path, extri_path);
  });
}

void mvfit_rig_free(mvfit_rig* rig) { delete rig; }

int mvfit_rig_camera_count(size_t* out, const mvfit_rig* rig) {
  return mvfit::capi::guard(__func__, [&] {
    MVFIT_CHECK_NOT_NULL(out);
    *out = static_cast<size_t>(mvfit::capi::rig_of(rig).size());
  });
}

int mvfit_rig_camera(mvfit_camera_desc* out, const mvfit_rig* rig, size_t index) {
  return mvfit::capi::guard(__func__, [&] {
    MVFIT_CHECK_NOT_NULL(out);
    const Camera& c = camera_of(rig, index);
    if (c.name.size() >= MVFIT_CAMERA_NAME_MAX)
      fail(Errc::bufsize, "camera name '" + c.name + "' is longer than MVFIT_CAMERA_NAME_MAX - 1 bytes");
    to_desc(c, out);
  });
}

int mvfit_rig_find_camera(size_t* out_index, const mvfit_rig* rig, const char* name) {
  return mvfit::capi::guard(__func__, [&] {
    MVFIT_CHECK_NOT_NULL(out_index);
    MVFIT_CHECK_NOT_NULL(name);
    const int i = mvfit::capi::rig_of(rig).find(name);
    if (i < 0) fail(Errc::notfound, std::string("no camera named '") + name + "'");
    *out_index = static_cast<size_t>(i);
  });
}

int mvfit_rig_camera_centre(double out[3], const mvfit_rig* rig, size_t index) {
  return mvfit::capi::guard(__func__, [&] {
    MVFIT_CHECK_NOT_NULL(out);
    const Eigen::Vector3d c = camera_of(rig, index).centre();
    for (int i = 0; i < 3; ++i) out[i] = c(i);
  });
}

int mvfit_rig_project(double* out_pixels, double* out_jacobians, const mvfit_rig* rig, size_t index,
                      const double* points, size_t count) {
  return mvfit::capi::guard(__func__, [&] {
    MVFIT_CHECK_NOT_NULL(out_pixels);
    const Camera& c = camera_of(rig, index);
    MVFIT_CHECK_ARG(points != nullptr || count == 0, "points must not be NULL");
    for (size_t i = 0; i < 3 * count; ++i)
      if (!std::isfinite(points[i])) fail(Errc::nonfinite, "points[" + std::to_string(i / 3) + "] is not finite");
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (size_t i = 0; i < count; ++i) {
      Eigen::Vector2d px;
      mvfit::Mat23 J;
      const bool ok = c.project(Eigen::Vector3d(points[3 * i], points[3 * i + 1], points[3 * i + 2]), &px,
                                out_jacobians ? &J : nullptr);
      out_pixels[2 * i] = ok ? px.x() : nan;
      out_pixels[2 * i + 1] = ok ? px.y() : nan;
      if (out_jacobians)
        for (int k = 0; k < 6; ++k) out_jacobians[6 * i + static_cast<size_t>(k)] = ok ? J(k / 3, k % 3) : nan;
    }
  });
}

int mvfit_rig_undistort(double* out, const mvfit_rig* rig, size_t index, const double* pixels, size_t count,
                        int output) {
  return mvfit::capi::guard(__func__, [&] {
    MVFIT_CHECK_NOT_NULL(out);
    const Camera& c = camera_of(rig, index);
    MVFIT_CHECK_ARG(pixels != nullptr || count == 0, "pixels must not be NULL");
    MVFIT_CHECK_ARG(output == MVFIT_UNDISTORT_NORMALIZED || output == MVFIT_UNDISTORT_PIXELS,
                    "output must be MVFIT_UNDISTORT_NORMALIZED or MVFIT_UNDISTORT_PIXELS");
    for (size_t i = 0; i < 2 * count; ++i)
      if (!std::isfinite(pixels[i])) fail(Errc::nonfinite, "pixels[" + std::to_string(i / 2) + "] is not finite");
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (size_t i = 0; i < count; ++i) {
      Eigen::Vector2d xn;
      const bool ok = c.undistort(Eigen::Vector2d(pixels[2 * i], pixels[2 * i + 1]), &xn);
      if (ok && output == MVFIT_UNDISTORT_PIXELS) xn = c.to_pixel(xn);
      out[2 * i] = ok ? xn.x() : nan;
      out[2 * i + 1] = ok ? xn.y() : nan;
    }
  });
}

}  // extern "C"
