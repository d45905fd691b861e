// C shim for the take writers of mvfit/export.h: BVH and point tables (.trc,
// CSV), as writer handles and as one-shot calls.
#include <array>
#include <cmath>
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "capi/conventions.hpp"
#include "capi/guard.hpp"
#include "capi/handles.hpp"
#include "core/model/kinematics.hpp"
#include "io/results/bvh_writer.hpp"
#include "io/results/points_writer.hpp"
#include "mvfit/export.h"

static_assert(sizeof(mvfit_bvh_options) == 24, "mvfit_bvh_options layout");
static_assert(offsetof(mvfit_bvh_options, fps) == 8, "mvfit_bvh_options layout");
static_assert(offsetof(mvfit_bvh_options, scale) == 16, "mvfit_bvh_options layout");
static_assert(sizeof(mvfit_points_options) == 24, "mvfit_points_options layout");
static_assert(offsetof(mvfit_points_options, millimetres) == 16, "mvfit_points_options layout");

struct mvfit_bvh_writer {
  std::unique_ptr<mvfit::io::BvhWriter> writer;
  std::shared_ptr<const mvfit::Model> model;
  std::vector<double> betas;  // the model's count
  std::array<double, 3> root_rest{};  // rest root joint J0 for the shape
  bool finished = false;
};

struct mvfit_points_writer {
  std::unique_ptr<mvfit::io::PointsWriter> writer;
  size_t num_points = 0;
  bool finished = false;
};

namespace {

using mvfit::Errc;
using mvfit::fail;

mvfit_bvh_options bvh_opts(const mvfit_bvh_options* opts) {
  mvfit_bvh_options o = MVFIT_BVH_OPTIONS_INIT;
  if (opts) {
    mvfit::capi::check_version(opts->version, MVFIT_BVH_OPTIONS_VERSION, "mvfit_bvh_options");
    o = *opts;
  }
  return o;
}

mvfit_points_options points_opts(const mvfit_points_options* opts) {
  mvfit_points_options o = MVFIT_POINTS_OPTIONS_INIT;
  if (opts) {
    mvfit::capi::check_version(opts->version, MVFIT_POINTS_OPTIONS_VERSION, "mvfit_points_options");
    o = *opts;
    MVFIT_CHECK_ARG(o.reserved_ == 0, "mvfit_points_options.reserved_ must be 0");
  }
  return o;
}

// The skeleton of a model with a shape: rest offsets, and End Sites where the
// mesh ends beyond each leaf joint (the farthest vertex that joint carries most,
// along its bone), so a leaf bone in Blender or MotionBuilder is as long as the
// body part.
mvfit::io::BvhSkeleton skeleton(const mvfit::Model& m, const std::vector<double>& betas, std::array<double, 3>& root) {
  const int nj = static_cast<int>(m.parents.size()), nv = m.num_vertices();
  std::vector<double> v(3 * static_cast<size_t>(nv)), j(3 * static_cast<size_t>(nj));
  mvfit::forward(m, betas.data(), m.num_betas(), nullptr, nullptr, v.data(), j.data());
  mvfit::io::BvhSkeleton s;
  std::vector<int> children(static_cast<size_t>(nj), 0);
  for (int k = 1; k < nj; ++k) children[static_cast<size_t>(m.parents[k])]++;
  for (int k = 0; k < nj; ++k) {
    s.names.push_back(m.joint_names[static_cast<size_t>(k)]);
    s.parents.push_back(m.parents[k]);
    const int p = m.parents[k];
    std::array<double, 3> off{0, 0, 0};
    if (p >= 0)
      for (int c = 0; c < 3; ++c) off[c] = j[3 * k + c] - j[3 * p + c];
    s.offsets.push_back(off);
    s.end_sites.push_back({0, 0, 0});
  }
  root = {j[0], j[1], j[2]};
  for (int k = 1; k < nj; ++k) {
    if (children[static_cast<size_t>(k)] != 0) continue;
    const std::array<double, 3>& bone = s.offsets[static_cast<size_t>(k)];
    const double len = std::sqrt(bone[0] * bone[0] + bone[1] * bone[1] + bone[2] * bone[2]);
    if (!(len > 0)) continue;
    double reach = 0;
    for (int i = 0; i < nv; ++i) {
      int best = 0;
      for (int q = 1; q < nj; ++q)
        if (m.weights(i, q) > m.weights(i, best)) best = q;
      if (best != k) continue;
      double d = 0;
      for (int c = 0; c < 3; ++c) d += (v[3 * i + c] - j[3 * k + c]) * bone[c] / len;
      reach = std::max(reach, d);
    }
    if (!(reach > 0.01)) reach = 0.5 * len;  // no vertex beyond the joint: half the parent bone
    for (int c = 0; c < 3; ++c) s.end_sites[static_cast<size_t>(k)][c] = bone[c] / len * reach;
  }
  return s;
}

void bvh_new(mvfit_bvh_writer** out, const char* path, const mvfit_model* model, const double* betas,
             size_t num_betas, const mvfit_bvh_options* opts) {
  MVFIT_CHECK_NOT_NULL(out);
  *out = nullptr;
  MVFIT_CHECK_NOT_NULL(path);
  const mvfit::Model& m = mvfit::capi::model_of(model);
  MVFIT_CHECK_ARG(num_betas <= static_cast<size_t>(m.num_betas()), "num_betas exceeds the model's shape directions");
  MVFIT_CHECK_ARG(num_betas == 0 || betas, "betas must not be NULL");
  const mvfit_bvh_options o = bvh_opts(opts);
  auto w = std::make_unique<mvfit_bvh_writer>();
  w->model = model->model;
  w->betas.assign(static_cast<size_t>(m.num_betas()), 0.0);
  for (size_t i = 0; i < num_betas; ++i) {
    if (!std::isfinite(betas[i])) fail(Errc::nonfinite, "betas[" + std::to_string(i) + "] is not finite");
    w->betas[i] = betas[i];
  }
  mvfit::io::BvhOptions bo;
  bo.z_up = o.z_up != 0;
  bo.fps = o.fps;
  bo.scale = o.scale;
  w->writer = std::make_unique<mvfit::io::BvhWriter>(path, skeleton(m, w->betas, w->root_rest), bo);
  *out = w.release();
}

void bvh_add(mvfit_bvh_writer* w, const double* poses, const double* trans, size_t num_frames) {
  MVFIT_CHECK_NOT_NULL(w);
  MVFIT_CHECK_ARG(!w->finished, "the writer is finished");
  MVFIT_CHECK_ARG(num_frames == 0 || (poses && trans), "poses and trans must not be NULL");
  const size_t np = 3 * w->model->parents.size();  // 3J values per frame
  for (size_t i = 0; i < np * num_frames; ++i)
    if (!std::isfinite(poses[i])) fail(Errc::nonfinite, "poses value " + std::to_string(i % np) + " of frame " + std::to_string(i / np) + " is not finite");
  for (size_t i = 0; i < 3 * num_frames; ++i)
    if (!std::isfinite(trans[i])) fail(Errc::nonfinite, "trans of frame " + std::to_string(i / 3) + " is not finite");
  for (size_t f = 0; f < num_frames; ++f) {
    const double root[3] = {w->root_rest[0] + trans[3 * f], w->root_rest[1] + trans[3 * f + 1],
                            w->root_rest[2] + trans[3 * f + 2]};
    w->writer->add(poses + np * f, root);
  }
}

void bvh_finish(mvfit_bvh_writer* w) {
  MVFIT_CHECK_NOT_NULL(w);
  MVFIT_CHECK_ARG(!w->finished, "the writer is already finished");
  w->writer->finish();
  w->finished = true;
}

void points_new(mvfit_points_writer** out, const char* path, int format, const char* const* names, size_t num_points,
                const mvfit_points_options* opts) {
  MVFIT_CHECK_NOT_NULL(out);
  *out = nullptr;
  MVFIT_CHECK_NOT_NULL(path);
  MVFIT_CHECK_ARG(format == MVFIT_POINTS_TRC || format == MVFIT_POINTS_CSV,
                  "format must be MVFIT_POINTS_TRC or MVFIT_POINTS_CSV");
  MVFIT_CHECK_ARG(num_points > 0 && names, "names must list at least one point");
  std::vector<std::string> n;
  for (size_t i = 0; i < num_points; ++i) {
    MVFIT_CHECK_ARG(names[i] != nullptr, "names[" + std::to_string(i) + "] must not be NULL");
    n.emplace_back(names[i]);
  }
  const mvfit_points_options o = points_opts(opts);
  mvfit::io::PointsOptions po;
  po.z_up = o.z_up != 0;
  po.fps = o.fps;
  po.millimetres = o.millimetres != 0;
  auto w = std::make_unique<mvfit_points_writer>();
  w->num_points = num_points;
  w->writer = std::make_unique<mvfit::io::PointsWriter>(
      path, format == MVFIT_POINTS_TRC ? mvfit::io::PointsFormat::trc : mvfit::io::PointsFormat::csv, std::move(n), po);
  *out = w.release();
}

void points_add(mvfit_points_writer* w, const int64_t* frames, const double* points, size_t num_frames) {
  MVFIT_CHECK_NOT_NULL(w);
  MVFIT_CHECK_ARG(!w->finished, "the writer is finished");
  MVFIT_CHECK_ARG(num_frames == 0 || points, "points must not be NULL");
  const size_t n = w->num_points;
  int64_t prev = w->writer->rows() > 0 ? w->writer->last() : INT64_MIN;
  for (size_t f = 0; f < num_frames; ++f) {
    const int64_t fr = frames ? frames[f] : (prev == INT64_MIN ? 0 : prev + 1);
    if (prev != INT64_MIN && fr <= prev)
      fail(Errc::inval, "frame " + std::to_string(fr) + " after frame " + std::to_string(prev) + " (frames must increase)");
    prev = fr;
    for (size_t i = 0; i < 3 * n; ++i)
      if (std::isinf(points[3 * n * f + i]))
        fail(Errc::nonfinite, "point " + std::to_string(i / 3) + " of frame " + std::to_string(fr) + " is infinite");
  }
  for (size_t f = 0; f < num_frames; ++f) {
    const int64_t fr = frames ? frames[f] : (w->writer->rows() > 0 ? w->writer->last() + 1 : 0);
    w->writer->add(fr, points + 3 * n * f);
  }
}

void points_finish(mvfit_points_writer* w) {
  MVFIT_CHECK_NOT_NULL(w);
  MVFIT_CHECK_ARG(!w->finished, "the writer is already finished");
  w->writer->finish();
  w->finished = true;
}

}  // namespace

extern "C" {

int mvfit_bvh_options_init(mvfit_bvh_options* opts, unsigned int version) {
  return mvfit::capi::guard(__func__, [&] {
    MVFIT_CHECK_NOT_NULL(opts);
    mvfit::capi::check_version(version, MVFIT_BVH_OPTIONS_VERSION, "mvfit_bvh_options");
    *opts = mvfit_bvh_options MVFIT_BVH_OPTIONS_INIT;
    opts->version = version;
  });
}

int mvfit_bvh_writer_new(mvfit_bvh_writer** out, const char* path, const mvfit_model* model, const double* betas,
                         size_t num_betas, const mvfit_bvh_options* opts) {
  return mvfit::capi::guard(__func__, [&] { bvh_new(out, path, model, betas, num_betas, opts); });
}

int mvfit_bvh_writer_add(mvfit_bvh_writer* writer, const double* poses, const double* trans, size_t num_frames) {
  return mvfit::capi::guard(__func__, [&] { bvh_add(writer, poses, trans, num_frames); });
}

int mvfit_bvh_writer_finish(mvfit_bvh_writer* writer) {
  return mvfit::capi::guard(__func__, [&] { bvh_finish(writer); });
}

void mvfit_bvh_writer_free(mvfit_bvh_writer* writer) { delete writer; }

int mvfit_bvh_write(const char* path, const mvfit_model* model, const double* betas, size_t num_betas,
                    const double* poses, const double* trans, size_t num_frames, const mvfit_bvh_options* opts) {
  return mvfit::capi::guard(__func__, [&] {
    MVFIT_CHECK_ARG(num_frames >= 1, "num_frames must be >= 1");
    mvfit_bvh_writer* w = nullptr;
    bvh_new(&w, path, model, betas, num_betas, opts);
    std::unique_ptr<mvfit_bvh_writer> hold(w);
    bvh_add(w, poses, trans, num_frames);
    bvh_finish(w);
  });
}

int mvfit_points_options_init(mvfit_points_options* opts, unsigned int version) {
  return mvfit::capi::guard(__func__, [&] {
    MVFIT_CHECK_NOT_NULL(opts);
    mvfit::capi::check_version(version, MVFIT_POINTS_OPTIONS_VERSION, "mvfit_points_options");
    *opts = mvfit_points_options MVFIT_POINTS_OPTIONS_INIT;
    opts->version = version;
  });
}

int mvfit_points_writer_new(mvfit_points_writer** out, const char* path, int format, const char* const* names,
                            size_t num_points, const mvfit_points_options* opts) {
  return mvfit::capi::guard(__func__, [&] { points_new(out, path, format, names, num_points, opts); });
}

int mvfit_points_writer_add(mvfit_points_writer* writer, const int64_t* frames, const double* points,
                            size_t num_frames) {
  return mvfit::capi::guard(__func__, [&] { points_add(writer, frames, points, num_frames); });
}

int mvfit_points_writer_finish(mvfit_points_writer* writer) {
  return mvfit::capi::guard(__func__, [&] { points_finish(writer); });
}

void mvfit_points_writer_free(mvfit_points_writer* writer) { delete writer; }

int mvfit_points_write(const char* path, int format, const char* const* names, size_t num_points,
                       const int64_t* frames, const double* points, size_t num_frames,
                       const mvfit_points_options* opts) {
  return mvfit::capi::guard(__func__, [&] {
    mvfit_points_writer* w = nullptr;
    points_new(&w, path, format, names, num_points, opts);
    std::unique_ptr<mvfit_points_writer> hold(w);
    points_add(w, frames, points, num_frames);
    points_finish(w);
  });
}

}  // extern "C"
