// C shim of mvfit/keypoints.h's indexes (a take read a range of frames at a
// time) and reusable person selectors.
#include <algorithm>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "capi/guard.hpp"
#include "capi/keypoint_handles.hpp"
#include "capi/rig_handle.hpp"
#include "io/keypoints/keypoint_folders.hpp"

struct mvfit_keypoint_index {
  mvfit::io::KeypointIndex index;
};

struct mvfit_person_selector {
  mvfit::PersonSelector selector;
  size_t views, keypoints;
};

namespace {

using mvfit::Errc;
using mvfit::fail;

const mvfit::io::KeypointIndex& index_of(const mvfit_keypoint_index* i) {
  if (!i) fail(Errc::inval, "index must not be NULL");
  return i->index;
}

}  // namespace

extern "C" {

int mvfit_keypoint_index_open(mvfit_keypoint_index** out, const char* const* camera_dirs, size_t num_cameras,
                              const mvfit_keypoint_read_options* opts) {
  return mvfit::capi::guard(__func__, [&] {
    MVFIT_CHECK_NOT_NULL(out);
    *out = nullptr;
    const std::vector<std::string> dirs = mvfit::capi::camera_dir_list(camera_dirs, num_cameras);
    const mvfit::capi::ReadOpts r = mvfit::capi::read_opts(opts);
    *out = new mvfit_keypoint_index{mvfit::io::KeypointIndex(dirs, r.k, r.format)};
  });
}

void mvfit_keypoint_index_free(mvfit_keypoint_index* index) { delete index; }

int mvfit_keypoint_index_num_frames(size_t* out, const mvfit_keypoint_index* index) {
  return mvfit::capi::guard(__func__, [&] {
    MVFIT_CHECK_NOT_NULL(out);
    *out = index_of(index).num_frames();
  });
}

int mvfit_keypoint_index_frame_number(int64_t* out, const mvfit_keypoint_index* index, size_t frame) {
  return mvfit::capi::guard(__func__, [&] {
    MVFIT_CHECK_NOT_NULL(out);
    const auto& i = index_of(index);
    if (frame >= i.num_frames())
      fail(Errc::inval, "frame " + std::to_string(frame) + " out of range (" + std::to_string(i.num_frames()) +
                            " frames)");
    *out = i.frame_number(frame);
  });
}

int mvfit_keypoint_index_read(mvfit_keypoint_sequence** out, const mvfit_keypoint_index* index, size_t first,
                              size_t count) {
  return mvfit::capi::guard(__func__, [&] {
    MVFIT_CHECK_NOT_NULL(out);
    *out = nullptr;
    auto h = std::make_unique<mvfit_keypoint_sequence>();
    h->seq = index_of(index).read(first, count);
    *out = h.release();
  });
}

int mvfit_person_selector_new(mvfit_person_selector** out, const mvfit_rig* rig, size_t num_keypoints,
                              const mvfit_select_options* opts) {
  return mvfit::capi::guard(__func__, [&] {
    MVFIT_CHECK_NOT_NULL(out);
    *out = nullptr;
    const mvfit::Rig& r = mvfit::capi::rig_of(rig);
    MVFIT_CHECK_ARG(num_keypoints > 0 && num_keypoints <= 100000, "num_keypoints must be in 1..100000");
    *out = new mvfit_person_selector{
        mvfit::PersonSelector(r, static_cast<int>(num_keypoints), mvfit::capi::select_opts(opts)),
        static_cast<size_t>(r.size()), num_keypoints};
  });
}

void mvfit_person_selector_free(mvfit_person_selector* selector) { delete selector; }

int mvfit_person_selector_select(double* out, size_t capacity, int32_t* out_person, double* out_error_px,
                                 double* out_points, mvfit_triangulated_info* out_info, double* out_track,
                                 size_t points_capacity,
                                 mvfit_person_selector* selector, const mvfit_keypoint_sequence* seq, size_t frame,
                                 const double* previous) {
  return mvfit::capi::guard(__func__, [&] {
    MVFIT_CHECK_NOT_NULL(selector);
    const auto& s = mvfit::capi::seq_of(seq);
    mvfit::capi::check_frame(s, frame);
    if (s.cameras.size() != selector->views || static_cast<size_t>(s.num_keypoints) != selector->keypoints)
      fail(Errc::inval, "the sequence has " + std::to_string(s.cameras.size()) + " views of " +
                            std::to_string(s.num_keypoints) + " keypoints, the selector " +
                            std::to_string(selector->views) + " of " + std::to_string(selector->keypoints));
    const size_t K = selector->keypoints;
    mvfit::capi::check_capacity(capacity, mvfit::capi::frame_size(s), "frame buffer");
    mvfit::capi::check_capacity(points_capacity, K, "points buffer");
    MVFIT_CHECK_NOT_NULL(out);
    MVFIT_CHECK_NOT_NULL(out_points);
    mvfit::Selection prev;  // the caller's last found person
    if (previous) {
      prev.views_used = 2;
      prev.points.resize(K);
      for (size_t k = 0; k < K; ++k) prev.points[k] = Eigen::Vector3d(previous[3 * k], previous[3 * k + 1], previous[3 * k + 2]);
    }
    const mvfit::Selection chosen = selector->selector.select(s.people[frame], previous ? &prev : nullptr, true);
    mvfit::fill_frame(s.people[frame], chosen.person, s.num_keypoints, out);
    if (out_person) std::copy(chosen.person.begin(), chosen.person.end(), out_person);
    if (out_error_px) *out_error_px = chosen.found() ? chosen.error_px : std::numeric_limits<double>::quiet_NaN();
    for (size_t k = 0; k < K; ++k) {
      if (out_track)
        for (int c = 0; c < 3; ++c) out_track[3 * k + static_cast<size_t>(c)] = chosen.points[k](c);
      const mvfit::TriPoint& p = chosen.tri[k];
      for (int c = 0; c < 3; ++c) out_points[3 * k + static_cast<size_t>(c)] = p.X(c);
      if (!out_info) continue;
      out_info[k].confidence = p.confidence;
      out_info[k].reproj_error_px = p.reproj_error_px;
      out_info[k].view_mask = p.view_mask;
      out_info[k].views_used = static_cast<uint32_t>(p.views_used);
      out_info[k].status = static_cast<int32_t>(p.status);
    }
  });
}

}  // extern "C"
