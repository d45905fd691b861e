// C shim of mvfit/offsets.h: learning, files, queries and applying offsets.
#include <cstddef>
#include <memory>

#include "capi/fit_handles.hpp"
#include "capi/handles.hpp"
#include "capi/layout_handle.hpp"
#include "capi/offsets_handles.hpp"
#include "core/model/kinematics.hpp"
#include "io/offsets/offsets_file.hpp"
#include "mvfit/offsets.h"

namespace {

using mvfit::Errc;
using mvfit::fail;

static_assert(offsetof(mvfit_offset_samples, num_frames) == 8, "samples layout");
static_assert(offsetof(mvfit_offset_info, point) == 8 && offsetof(mvfit_offset_info, offset) == 8 + sizeof(void*),
              "offset info layout");
static_assert(offsetof(mvfit_offsets_learn_options, min_samples) == 8, "learn options layout");

mvfit_offsets* new_offsets(mvfit::offsets::Offsets o) {
  auto h = std::make_unique<mvfit_offsets>();
  h->offsets = std::move(o);
  for (const auto& e : h->offsets.entries) h->point_names.push_back(mvfit::offsets::format_point(e.point));
  return h.release();
}

const mvfit_offsets& offsets_of(const mvfit_offsets* o) {
  if (!o) fail(Errc::inval, "offsets must not be NULL");
  return *o;
}

const mvfit::Layout* layout_ptr(const mvfit_layout* l) { return l ? &l->layout : nullptr; }

}  // namespace

extern "C" {

int mvfit_offsets_learn_options_init(mvfit_offsets_learn_options* opts, unsigned int version) {
  return mvfit::capi::guard(__func__, [&] {
    MVFIT_CHECK_NOT_NULL(opts);
    mvfit::capi::check_version(version, MVFIT_OFFSETS_LEARN_OPTIONS_VERSION, "mvfit_offsets_learn_options");
    *opts = MVFIT_OFFSETS_LEARN_OPTIONS_INIT;
    opts->version = version;
  });
}

int mvfit_offset_samples_init(mvfit_offset_samples* samples, unsigned int version) {
  return mvfit::capi::guard(__func__, [&] {
    MVFIT_CHECK_NOT_NULL(samples);
    mvfit::capi::check_version(version, MVFIT_OFFSET_SAMPLES_VERSION, "mvfit_offset_samples");
    *samples = MVFIT_OFFSET_SAMPLES_INIT;
    samples->version = version;
  });
}

int mvfit_offsets_learn(mvfit_offsets** out, const mvfit_model* model, const mvfit_layout* layout,
                        const mvfit_joint_map* map, const mvfit_offset_samples* samples,
                        const mvfit_offsets_learn_options* opts) {
  if (out) *out = nullptr;
  return mvfit::capi::guard(__func__, [&] {
    MVFIT_CHECK_NOT_NULL(out);
    MVFIT_CHECK_NOT_NULL(map);
    MVFIT_CHECK_NOT_NULL(samples);
    const mvfit::Model& m = mvfit::capi::model_of(model);
    mvfit::capi::check_version(samples->version, MVFIT_OFFSET_SAMPLES_VERSION, "mvfit_offset_samples");
    mvfit::offsets::LearnOptions lo;
    if (opts) {
      mvfit::capi::check_version(opts->version, MVFIT_OFFSETS_LEARN_OPTIONS_VERSION, "mvfit_offsets_learn_options");
      if (opts->median != 0 && opts->median != 1) fail(Errc::inval, "opts->median must be 0 or 1");
      if (opts->min_samples < 1) fail(Errc::inval, "opts->min_samples must be >= 1");
      lo.median = opts->median == 1;
      lo.min_samples = static_cast<int64_t>(opts->min_samples);
      if (opts->note) lo.note = opts->note;
    }
    const size_t J = samples->num_truth_joints;
    if (J == 0 || J > 100000) fail(Errc::inval, "samples->num_truth_joints must be in 1..100000");
    if (samples->num_points > 100000) fail(Errc::inval, "samples->num_points is implausibly large");
    MVFIT_CHECK_ARG(samples->truth_joint_names != nullptr, "samples->truth_joint_names must not be NULL");
    std::vector<std::string> names;
    for (size_t j = 0; j < J; ++j) {
      if (!samples->truth_joint_names[j]) fail(Errc::inval, "samples->truth_joint_names[" + std::to_string(j) + "] is NULL");
      names.emplace_back(samples->truth_joint_names[j]);
    }
    mvfit::offsets::Samples s;
    s.num_frames = static_cast<int64_t>(samples->num_frames);
    s.num_points = static_cast<int>(samples->num_points);
    s.poses = samples->poses;
    s.points = samples->points;
    s.num_truth = static_cast<int>(J);
    s.truth = samples->truth;
    *out = new_offsets(mvfit::offsets::learn(m, layout_ptr(layout), map->map, names, s, lo));
  });
}

int mvfit_offsets_load(mvfit_offsets** out, const char* path) {
  if (out) *out = nullptr;
  return mvfit::capi::guard(__func__, [&] {
    MVFIT_CHECK_NOT_NULL(out);
    MVFIT_CHECK_NOT_NULL(path);
    *out = new_offsets(mvfit::io::read_offsets(path));
  });
}

int mvfit_offsets_save(const mvfit_offsets* offsets, const char* path) {
  return mvfit::capi::guard(__func__, [&] {
    const mvfit_offsets& o = offsets_of(offsets);
    MVFIT_CHECK_NOT_NULL(path);
    mvfit::io::write_offsets(path, o.offsets);
  });
}

void mvfit_offsets_free(mvfit_offsets* offsets) { delete offsets; }

int mvfit_offsets_count(size_t* out, const mvfit_offsets* offsets) {
  return mvfit::capi::guard(__func__, [&] {
    MVFIT_CHECK_NOT_NULL(out);
    *out = offsets_of(offsets).offsets.entries.size();
  });
}

int mvfit_offsets_layout_name(const char** out, const mvfit_offsets* offsets) {
  return mvfit::capi::guard(__func__, [&] {
    MVFIT_CHECK_NOT_NULL(out);
    *out = offsets_of(offsets).offsets.layout.c_str();
  });
}

int mvfit_offsets_get(mvfit_offset_info* out, const mvfit_offsets* offsets, size_t index) {
  return mvfit::capi::guard(__func__, [&] {
    MVFIT_CHECK_NOT_NULL(out);
    const mvfit_offsets& o = offsets_of(offsets);
    mvfit::capi::check_version(out->version, MVFIT_OFFSET_INFO_VERSION, "mvfit_offset_info");
    if (index >= o.offsets.entries.size())
      fail(Errc::inval, "offset index " + std::to_string(index) + " out of range (" +
                            std::to_string(o.offsets.entries.size()) + " offsets)");
    const auto& e = o.offsets.entries[index];
    out->frame_joint = e.frame_joint;
    out->point = o.point_names[index].c_str();
    for (int c = 0; c < 3; ++c) out->offset[c] = e.offset[c];
    out->samples = static_cast<size_t>(e.samples);
    out->rms_before = e.rms_before;
    out->rms_after = e.rms_after;
  });
}

int mvfit_offsets_apply(double* out, size_t capacity, size_t* out_count, const mvfit_offsets* offsets,
                        const mvfit_model* model, const mvfit_layout* layout, const double* pose,
                        const double* points, size_t num_points) {
  return mvfit::capi::guard(__func__, [&] {
    const mvfit_offsets& o = offsets_of(offsets);
    const mvfit::Model& m = mvfit::capi::model_of(model);
    MVFIT_CHECK_NOT_NULL(pose);
    MVFIT_CHECK_NOT_NULL(points);
    if (num_points > 100000) fail(Errc::inval, "num_points is implausibly large");
    if (!mvfit::capi::rows_wanted(out, capacity, out_count, num_points, "mvfit_offsets_apply")) return;
    // Into a copy first: on an error nothing is written, also when out == points.
    std::vector<double> res(3 * num_points);
    mvfit::offsets::apply(o.offsets, m, layout_ptr(layout), pose, points, res.data(), static_cast<int>(num_points));
    std::copy(res.begin(), res.end(), out);
  });
}

int mvfit_offsets_apply_result(double* out, size_t capacity, size_t* out_count, const mvfit_offsets* offsets,
                               const mvfit_fit_result* result, const mvfit_layout* layout) {
  return mvfit::capi::guard(__func__, [&] {
    const mvfit_offsets& o = offsets_of(offsets);
    MVFIT_CHECK_NOT_NULL(result);
    const mvfit::fit::FitResult& r = result->r;
    const mvfit::Layout* l = layout_ptr(layout);
    if (l && l->size() != r.keypoints.rows())
      fail(Errc::shape, "layout " + l->name + " has " + std::to_string(l->size()) + " keypoints, the result " +
                            std::to_string(r.keypoints.rows()));
    const size_t nj = static_cast<size_t>(result->model->num_joints());
    const size_t n = nj + (l ? static_cast<size_t>(l->size()) : 0);
    if (!mvfit::capi::rows_wanted(out, capacity, out_count, n, "mvfit_offsets_apply_result")) return;
    std::vector<double> pts(3 * n);
    mvfit::MatX3 joints(static_cast<Eigen::Index>(nj), 3);
    mvfit::forward(*result->model, r.betas.data(), static_cast<int>(r.betas.size()), r.pose.data(), r.trans, nullptr,
                   joints.data());
    std::copy(joints.data(), joints.data() + joints.size(), pts.begin());
    if (l) std::copy(r.keypoints.data(), r.keypoints.data() + r.keypoints.size(), pts.begin() + 3 * nj);
    mvfit::offsets::apply(o.offsets, *result->model, l, r.pose.data(), pts.data(), pts.data(), static_cast<int>(n));
    std::copy(pts.begin(), pts.end(), out);
  });
}

}  // extern "C"
