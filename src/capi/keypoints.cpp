// C shim of mvfit/keypoints.h: keypoint files and folders, frame buffers and
// cross-view person selection.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <memory>
#include <string>

#include "capi/guard.hpp"
#include "capi/keypoint_handles.hpp"
#include "capi/layout_handle.hpp"
#include "capi/rig_handle.hpp"
#include "core/triangulate/select_person.hpp"
#include "io/keypoints/keypoint_folders.hpp"
#include "io/keypoints/keypoint_json.hpp"
#include "mvfit/keypoints.h"

namespace mvfit::capi {

std::vector<std::string> camera_dir_list(const char* const* camera_dirs, size_t num_cameras) {
  MVFIT_CHECK_NOT_NULL(camera_dirs);
  MVFIT_CHECK_ARG(num_cameras > 0, "num_cameras must be > 0");
  std::vector<std::string> dirs;
  for (size_t i = 0; i < num_cameras; ++i) {
    if (!camera_dirs[i]) fail(Errc::inval, "camera_dirs[" + std::to_string(i) + "] is NULL");
    dirs.emplace_back(camera_dirs[i]);
  }
  return dirs;
}

ReadOpts read_opts(const mvfit_keypoint_read_options* o) {
  ReadOpts r;
  if (!o) return r;
  if (o->version != MVFIT_KEYPOINT_READ_OPTIONS_VERSION)
    fail(Errc::version, "unsupported mvfit_keypoint_read_options version " + std::to_string(o->version));
  if (o->format < MVFIT_KEYPOINTS_AUTO || o->format > MVFIT_KEYPOINTS_MMPOSE)
    fail(Errc::inval, "options.format " + std::to_string(o->format) + " is not an mvfit_keypoint_format");
  r.format = static_cast<mvfit::io::KeypointFormat>(o->format);
  if (o->num_keypoints > 100000) fail(Errc::inval, "options.num_keypoints is implausibly large");
  r.k = static_cast<int>(o->num_keypoints);
  if (o->layout) {
    const int lk = o->layout->layout.size();
    if (r.k > 0 && r.k != lk)
      fail(Errc::inval, "options.num_keypoints " + std::to_string(r.k) + " disagrees with layout '" +
                            o->layout->layout.name + "' (" + std::to_string(lk) + " keypoints)");
    r.k = lk;
  }
  return r;
}

mvfit::SelectOptions select_opts(const mvfit_select_options* o) {
  mvfit::SelectOptions s;
  if (!o) return s;
  if (o->version != MVFIT_SELECT_OPTIONS_VERSION)
    fail(Errc::version, "unsupported mvfit_select_options version " + std::to_string(o->version));
  MVFIT_CHECK_ARG(o->track == 0 || o->track == 1, "options.track must be 0 or 1");
  s.track = o->track != 0;
  s.max_error_px = o->max_error_px;
  s.min_keypoints = o->min_keypoints;
  s.max_seeds = o->max_seeds;
  s.track_px_per_m = o->track_px_per_m;
  s.triangulation = mvfit::capi::to_core(&o->triangulation);
  s.validate();
  return s;
}

const mvfit::KeypointSequence& seq_of(const mvfit_keypoint_sequence* s) {
  if (!s) fail(Errc::inval, "seq must not be NULL");
  return s->seq;
}

void check_frame(const mvfit::KeypointSequence& s, size_t frame) {
  if (frame >= s.people.size())
    fail(Errc::inval, "frame " + std::to_string(frame) + " out of range (" +
                          std::to_string(s.people.size()) + " frames)");
}

size_t frame_size(const mvfit::KeypointSequence& s) {
  return s.cameras.size() * 3 * static_cast<size_t>(s.num_keypoints);
}

void check_capacity(size_t capacity, size_t need, const char* what) {
  if (capacity < need)
    fail(Errc::bufsize, std::string(what) + ": capacity " + std::to_string(capacity) + " < " +
                            std::to_string(need) + " needed");
}

}  // namespace mvfit::capi

namespace {

using mvfit::Errc;
using mvfit::fail;
using mvfit::capi::check_capacity;
using mvfit::capi::check_frame;
using mvfit::capi::frame_size;
using mvfit::capi::read_opts;
using mvfit::capi::ReadOpts;
using mvfit::capi::select_opts;
using mvfit::capi::seq_of;

static_assert(sizeof(mvfit_keypoint_read_options) == 16 + sizeof(void*), "read options layout");
static_assert(offsetof(mvfit_select_options, triangulation) == 32, "select options layout");
static_assert(static_cast<int>(mvfit::io::KeypointFormat::openpose) == MVFIT_KEYPOINTS_OPENPOSE &&
                  static_cast<int>(mvfit::io::KeypointFormat::easymocap) == MVFIT_KEYPOINTS_EASYMOCAP &&
                  static_cast<int>(mvfit::io::KeypointFormat::mmpose) == MVFIT_KEYPOINTS_MMPOSE,
              "format enum");

void check_view(const mvfit::KeypointSequence& s, size_t view) {
  if (view >= s.cameras.size())
    fail(Errc::inval, "view " + std::to_string(view) + " out of range (" +
                          std::to_string(s.cameras.size()) + " views)");
}

const mvfit::Rig& rig_for(const mvfit::KeypointSequence& s, const mvfit_rig* rig) {
  const mvfit::Rig& r = mvfit::capi::rig_of(rig);
  if (static_cast<size_t>(r.size()) != s.cameras.size())
    fail(Errc::inval, "the rig has " + std::to_string(r.size()) + " cameras, the sequence " +
                          std::to_string(s.cameras.size()) + " views");
  return r;
}

void new_sequence(mvfit_keypoint_sequence** out, const std::vector<std::string>& dirs,
                  const mvfit_keypoint_read_options* opts) {
  const ReadOpts r = read_opts(opts);
  auto h = std::make_unique<mvfit_keypoint_sequence>();
  h->seq = mvfit::io::read_keypoint_folders(dirs, r.k, r.format);
  *out = h.release();
}

}  // namespace

extern "C" {

int mvfit_keypoint_read_options_init(mvfit_keypoint_read_options* opts, unsigned int version) {
  return mvfit::capi::guard(__func__, [&] {
    MVFIT_CHECK_NOT_NULL(opts);
    if (version != MVFIT_KEYPOINT_READ_OPTIONS_VERSION)
      fail(Errc::version, "unsupported mvfit_keypoint_read_options version " + std::to_string(version));
    *opts = mvfit_keypoint_read_options MVFIT_KEYPOINT_READ_OPTIONS_INIT;
  });
}

int mvfit_select_options_init(mvfit_select_options* opts, unsigned int version) {
  return mvfit::capi::guard(__func__, [&] {
    MVFIT_CHECK_NOT_NULL(opts);
    if (version != MVFIT_SELECT_OPTIONS_VERSION)
      fail(Errc::version, "unsupported mvfit_select_options version " + std::to_string(version));
    *opts = mvfit_select_options MVFIT_SELECT_OPTIONS_INIT;
  });
}

int mvfit_keypoints_read_file(double* out, size_t capacity, uint32_t* out_people,
                              uint32_t* out_keypoints, const char* path,
                              const mvfit_keypoint_read_options* opts) {
  return mvfit::capi::guard(__func__, [&] {
    MVFIT_CHECK_NOT_NULL(path);
    const ReadOpts r = read_opts(opts);
    const auto people = mvfit::io::read_keypoint_file(path, r.k, r.format);
    const size_t k = people.empty() ? static_cast<size_t>(r.k) : people[0].keypoints.size() / 3;
    if (out_people) *out_people = static_cast<uint32_t>(people.size());
    if (out_keypoints) *out_keypoints = static_cast<uint32_t>(k);
    check_capacity(capacity, people.size() * k * 3, "keypoint buffer");
    if (!people.empty()) MVFIT_CHECK_NOT_NULL(out);
    for (size_t p = 0; p < people.size(); ++p)
      std::copy(people[p].keypoints.begin(), people[p].keypoints.end(), out + p * k * 3);
  });
}

int mvfit_keypoint_sequence_read(mvfit_keypoint_sequence** out, const char* const* camera_dirs,
                                 size_t num_cameras, const mvfit_keypoint_read_options* opts) {
  return mvfit::capi::guard(__func__, [&] {
    MVFIT_CHECK_NOT_NULL(out);
    *out = nullptr;
    const std::vector<std::string> dirs = mvfit::capi::camera_dir_list(camera_dirs, num_cameras);
    new_sequence(out, dirs, opts);
  });
}

int mvfit_keypoint_sequence_read_root(mvfit_keypoint_sequence** out, const char* root,
                                      const mvfit_keypoint_read_options* opts) {
  return mvfit::capi::guard(__func__, [&] {
    MVFIT_CHECK_NOT_NULL(out);
    *out = nullptr;
    MVFIT_CHECK_NOT_NULL(root);
    new_sequence(out, mvfit::io::discover_camera_dirs(root), opts);
  });
}

void mvfit_keypoint_sequence_free(mvfit_keypoint_sequence* seq) { delete seq; }

int mvfit_keypoint_sequence_num_views(size_t* out, const mvfit_keypoint_sequence* seq) {
  return mvfit::capi::guard(__func__, [&] {
    MVFIT_CHECK_NOT_NULL(out);
    *out = seq_of(seq).cameras.size();
  });
}

int mvfit_keypoint_sequence_num_frames(size_t* out, const mvfit_keypoint_sequence* seq) {
  return mvfit::capi::guard(__func__, [&] {
    MVFIT_CHECK_NOT_NULL(out);
    *out = seq_of(seq).people.size();
  });
}

int mvfit_keypoint_sequence_num_keypoints(uint32_t* out, const mvfit_keypoint_sequence* seq) {
  return mvfit::capi::guard(__func__, [&] {
    MVFIT_CHECK_NOT_NULL(out);
    *out = static_cast<uint32_t>(seq_of(seq).num_keypoints);
  });
}

int mvfit_keypoint_sequence_camera_name(const char** out, const mvfit_keypoint_sequence* seq,
                                        size_t view) {
  return mvfit::capi::guard(__func__, [&] {
    MVFIT_CHECK_NOT_NULL(out);
    const auto& s = seq_of(seq);
    check_view(s, view);
    *out = s.cameras[view].c_str();
  });
}

int mvfit_keypoint_sequence_frame_number(int64_t* out, const mvfit_keypoint_sequence* seq,
                                         size_t frame) {
  return mvfit::capi::guard(__func__, [&] {
    MVFIT_CHECK_NOT_NULL(out);
    const auto& s = seq_of(seq);
    check_frame(s, frame);
    *out = s.frame_numbers[frame];
  });
}

int mvfit_keypoint_sequence_num_people(uint32_t* out, const mvfit_keypoint_sequence* seq,
                                       size_t frame, size_t view) {
  return mvfit::capi::guard(__func__, [&] {
    MVFIT_CHECK_NOT_NULL(out);
    const auto& s = seq_of(seq);
    check_frame(s, frame);
    check_view(s, view);
    *out = static_cast<uint32_t>(s.people[frame][view].size());
  });
}

int mvfit_keypoint_sequence_person(double* out, size_t capacity, const mvfit_keypoint_sequence* seq,
                                   size_t frame, size_t view, uint32_t person) {
  return mvfit::capi::guard(__func__, [&] {
    const auto& s = seq_of(seq);
    check_frame(s, frame);
    check_view(s, view);
    const auto& people = s.people[frame][view];
    if (person >= people.size())
      fail(Errc::inval, "person " + std::to_string(person) + " out of range (" +
                            std::to_string(people.size()) + " people in frame " +
                            std::to_string(frame) + " view " + std::to_string(view) + ")");
    check_capacity(capacity, people[person].keypoints.size(), "person buffer");
    MVFIT_CHECK_NOT_NULL(out);
    std::copy(people[person].keypoints.begin(), people[person].keypoints.end(), out);
  });
}

int mvfit_keypoint_sequence_frame(double* out, size_t capacity, const mvfit_keypoint_sequence* seq,
                                  size_t frame, const int32_t* person) {
  return mvfit::capi::guard(__func__, [&] {
    const auto& s = seq_of(seq);
    check_frame(s, frame);
    check_capacity(capacity, frame_size(s), "frame buffer");
    MVFIT_CHECK_NOT_NULL(out);
    std::vector<int> choice(s.cameras.size(), 0);
    for (size_t v = 0; v < choice.size(); ++v) {
      const int n = static_cast<int>(s.people[frame][v].size());
      if (!person) {
        choice[v] = n > 0 ? 0 : -1;
        continue;
      }
      if (person[v] < -1 || person[v] >= n)
        fail(Errc::inval, "person[" + std::to_string(v) + "] = " + std::to_string(person[v]) +
                              " out of range (" + std::to_string(n) + " people in frame " +
                              std::to_string(frame) + " view " + std::to_string(v) + ")");
      choice[v] = person[v];
    }
    mvfit::fill_frame(s.people[frame], choice, s.num_keypoints, out);
  });
}

int mvfit_keypoint_sequence_select_frame(double* out, size_t capacity, int32_t* out_person,
                                         double* out_error_px, const mvfit_keypoint_sequence* seq,
                                         size_t frame, const mvfit_rig* rig,
                                         const mvfit_select_options* opts) {
  return mvfit::capi::guard(__func__, [&] {
    const auto& s = seq_of(seq);
    check_frame(s, frame);
    const mvfit::Rig& r = rig_for(s, rig);
    check_capacity(capacity, frame_size(s), "frame buffer");
    MVFIT_CHECK_NOT_NULL(out);
    mvfit::PersonSelector sel(r, s.num_keypoints, select_opts(opts));
    const mvfit::Selection chosen = sel.select(s.people[frame], nullptr);
    mvfit::fill_frame(s.people[frame], chosen.person, s.num_keypoints, out);
    if (out_person)
      for (size_t v = 0; v < chosen.person.size(); ++v) out_person[v] = chosen.person[v];
    if (out_error_px)
      *out_error_px = chosen.found() ? chosen.error_px : std::numeric_limits<double>::quiet_NaN();
  });
}

int mvfit_keypoint_sequence_select_all(int32_t* out_person, size_t capacity, double* out_error_px,
                                       const mvfit_keypoint_sequence* seq, const mvfit_rig* rig,
                                       const mvfit_select_options* opts) {
  return mvfit::capi::guard(__func__, [&] {
    const auto& s = seq_of(seq);
    const mvfit::Rig& r = rig_for(s, rig);
    const size_t nv = s.cameras.size();
    check_capacity(capacity, s.people.size() * nv, "person buffer");
    MVFIT_CHECK_NOT_NULL(out_person);
    const auto all = mvfit::select_sequence(s, r, select_opts(opts));
    for (size_t f = 0; f < all.size(); ++f) {
      for (size_t v = 0; v < nv; ++v) out_person[f * nv + v] = all[f].person[v];
      if (out_error_px)
        out_error_px[f] = all[f].found() ? all[f].error_px : std::numeric_limits<double>::quiet_NaN();
    }
  });
}

}  // extern "C"
