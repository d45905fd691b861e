// C API of triangulation (include/mvfit/triangulate.h).
#include <cstddef>
#include <memory>

#include "capi/guard.hpp"
#include "capi/rig_handle.hpp"
#include "mvfit/triangulate.h"

static_assert(sizeof(mvfit_triangulated_info) == 32, "mvfit_triangulated_info layout");
static_assert(offsetof(mvfit_triangulated_info, view_mask) == 16, "mvfit_triangulated_info layout");
static_assert(sizeof(mvfit_triangulate_options) == 40, "mvfit_triangulate_options layout");
static_assert(offsetof(mvfit_triangulate_options, min_confidence) == 8, "options layout");
static_assert(offsetof(mvfit_triangulate_options, robust_threshold_px) == 24, "options layout");
static_assert(MVFIT_TRIANGULATE_MAX_VIEWS == mvfit::Triangulator::kMaxViews, "max views");
static_assert(static_cast<int>(mvfit::TriStatus::inconsistent) == MVFIT_TRI_INCONSISTENT, "status enum");
static_assert(static_cast<int>(mvfit::TriStatus::behind_camera) == MVFIT_TRI_BEHIND_CAMERA, "status enum");
static_assert(static_cast<int>(mvfit::TriStatus::degenerate) == MVFIT_TRI_DEGENERATE, "status enum");
static_assert(static_cast<int>(mvfit::TriStatus::missing) == MVFIT_TRI_MISSING, "status enum");

namespace mvfit::capi {

mvfit::TriangulateOptions to_core(const mvfit_triangulate_options* o) {
  mvfit::TriangulateOptions out;
  if (!o) return out;
  if (o->version != MVFIT_TRIANGULATE_OPTIONS_VERSION)
    fail(Errc::version, "unsupported mvfit_triangulate_options version " + std::to_string(o->version));
  MVFIT_CHECK_ARG(o->weighted == 0 || o->weighted == 1, "options.weighted must be 0 or 1");
  MVFIT_CHECK_ARG(o->robust == 0 || o->robust == 1, "options.robust must be 0 or 1");
  out.min_views = o->min_views;
  out.min_confidence = o->min_confidence;
  out.weighted = o->weighted != 0;
  out.robust = o->robust != 0;
  out.robust_threshold_px = o->robust_threshold_px;
  out.min_ray_angle_deg = o->min_ray_angle_deg;
  out.validate();
  return out;
}

}  // namespace mvfit::capi

namespace {

void run(double* out_points, mvfit_triangulated_info* out_info, size_t capacity, mvfit::Triangulator& tri,
         const double* keypoints, size_t num_views, size_t num_keypoints) {
  MVFIT_CHECK_NOT_NULL(out_points);
  MVFIT_CHECK_ARG(keypoints != nullptr || num_keypoints == 0, "keypoints must not be NULL");
  if (num_views != static_cast<size_t>(tri.num_views()))
    mvfit::fail(mvfit::Errc::shape, "num_views is " + std::to_string(num_views) + " but the rig has " +
                                        std::to_string(tri.num_views()) + " cameras");
  if (capacity < num_keypoints)
    mvfit::fail(mvfit::Errc::bufsize, "capacity " + std::to_string(capacity) + " < num_keypoints " +
                                          std::to_string(num_keypoints));
  MVFIT_CHECK_ARG(num_keypoints <= static_cast<size_t>(PTRDIFF_MAX / 3 / (num_views ? num_views : 1)),
                  "num_keypoints is too large");
  const std::ptrdiff_t stride = static_cast<std::ptrdiff_t>(num_keypoints) * 3;
  for (size_t k = 0; k < num_keypoints; ++k) {
    const mvfit::TriPoint p = tri.triangulate_keypoint(keypoints + 3 * k, stride);
    for (int i = 0; i < 3; ++i) out_points[3 * k + static_cast<size_t>(i)] = p.X(i);
    if (out_info) {
      mvfit_triangulated_info& info = out_info[k];
      info.confidence = p.confidence;
      info.reproj_error_px = p.reproj_error_px;
      info.view_mask = p.view_mask;
      info.views_used = static_cast<uint32_t>(p.views_used);
      info.status = static_cast<int32_t>(p.status);
    }
  }
}

}  // namespace

extern "C" {

int mvfit_triangulate_options_init(mvfit_triangulate_options* opts, unsigned int version) {
  return mvfit::capi::guard(__func__, [&] {
    MVFIT_CHECK_NOT_NULL(opts);
    if (version != MVFIT_TRIANGULATE_OPTIONS_VERSION)
      mvfit::fail(mvfit::Errc::version, "unsupported mvfit_triangulate_options version " + std::to_string(version));
    const mvfit_triangulate_options d = MVFIT_TRIANGULATE_OPTIONS_INIT;
    *opts = d;
  });
}

int mvfit_triangulate(double* out_points, mvfit_triangulated_info* out_info, size_t capacity, const mvfit_rig* rig,
                      const double* keypoints, size_t num_views, size_t num_keypoints,
                      const mvfit_triangulate_options* options) {
  return mvfit::capi::guard(__func__, [&] {
    MVFIT_CHECK_NOT_NULL(out_points);
    mvfit::Triangulator tri(mvfit::capi::rig_of(rig), mvfit::capi::to_core(options));
    run(out_points, out_info, capacity, tri, keypoints, num_views, num_keypoints);
  });
}

int mvfit_triangulator_new(mvfit_triangulator** out, const mvfit_rig* rig, const mvfit_triangulate_options* options) {
  return mvfit::capi::guard(__func__, [&] {
    MVFIT_CHECK_NOT_NULL(out);
    const mvfit::Rig& r = mvfit::capi::rig_of(rig);
    *out = new mvfit_triangulator(r, mvfit::capi::to_core(options));
  });
}

int mvfit_triangulator_set_options(mvfit_triangulator* tri, const mvfit_triangulate_options* options) {
  return mvfit::capi::guard(__func__, [&] {
    MVFIT_CHECK_NOT_NULL(tri);
    tri->tri.set_options(mvfit::capi::to_core(options));
  });
}

int mvfit_triangulator_run(double* out_points, mvfit_triangulated_info* out_info, size_t capacity,
                           mvfit_triangulator* tri, const double* keypoints, size_t num_views,
                           size_t num_keypoints) {
  return mvfit::capi::guard(__func__, [&] {
    MVFIT_CHECK_NOT_NULL(tri);
    run(out_points, out_info, capacity, tri->tri, keypoints, num_views, num_keypoints);
  });
}

void mvfit_triangulator_free(mvfit_triangulator* tri) { delete tri; }

}  // extern "C"
