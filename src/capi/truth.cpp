// C shim of mvfit/offsets.h: ground truth and joint maps.
#include <cstddef>
#include <memory>

#include "capi/conventions.hpp"
#include "capi/layout_handle.hpp"
#include "capi/offsets_handles.hpp"
#include "io/offsets/offsets_file.hpp"
#include "io/offsets/truth_io.hpp"
#include "mvfit/offsets.h"

namespace {

using mvfit::Errc;
using mvfit::fail;

static_assert(sizeof(mvfit_truth_load_options) == 8, "truth load options layout");
static_assert(static_cast<int>(mvfit::io::TruthFormat::json) == MVFIT_TRUTH_JSON &&
                  static_cast<int>(mvfit::io::TruthFormat::csv) == MVFIT_TRUTH_CSV,
              "truth format enum");

const mvfit::offsets::Truth& truth_of(const mvfit_truth* t) {
  if (!t) fail(Errc::inval, "truth must not be NULL");
  return t->truth;
}

const mvfit::offsets::JointMap& map_of(const mvfit_joint_map* m) {
  if (!m) fail(Errc::inval, "map must not be NULL");
  return m->map;
}

// *out = names[index] (owned by the handle), or Errc::inval naming `what`.
void name_at(const char** out, const std::vector<std::string>& names, size_t index, const char* what) {
  MVFIT_CHECK_NOT_NULL(out);
  if (index >= names.size())
    fail(Errc::inval, std::string(what) + " index " + std::to_string(index) + " out of range (" +
                          std::to_string(names.size()) + ")");
  *out = names[index].c_str();
}

mvfit_joint_map* new_map(mvfit::offsets::JointMap m) {
  auto h = std::make_unique<mvfit_joint_map>();
  h->map = std::move(m);
  return h.release();
}

}  // namespace

extern "C" {

int mvfit_truth_load_options_init(mvfit_truth_load_options* opts, unsigned int version) {
  return mvfit::capi::guard(__func__, [&] {
    MVFIT_CHECK_NOT_NULL(opts);
    mvfit::capi::check_version(version, MVFIT_TRUTH_LOAD_OPTIONS_VERSION, "mvfit_truth_load_options");
    *opts = MVFIT_TRUTH_LOAD_OPTIONS_INIT;
    opts->version = version;
  });
}

int mvfit_truth_load(mvfit_truth** out, const char* path, const mvfit_truth_load_options* opts) {
  if (out) *out = nullptr;
  return mvfit::capi::guard(__func__, [&] {
    MVFIT_CHECK_NOT_NULL(out);
    MVFIT_CHECK_NOT_NULL(path);
    auto format = mvfit::io::TruthFormat::automatic;
    if (opts) {
      mvfit::capi::check_version(opts->version, MVFIT_TRUTH_LOAD_OPTIONS_VERSION, "mvfit_truth_load_options");
      if (opts->format < MVFIT_TRUTH_AUTO || opts->format > MVFIT_TRUTH_CSV)
        fail(Errc::inval, "opts->format " + std::to_string(opts->format) + " is not an mvfit_truth_format");
      format = static_cast<mvfit::io::TruthFormat>(opts->format);
    }
    auto h = std::make_unique<mvfit_truth>();
    h->truth = mvfit::io::read_truth(path, format);
    *out = h.release();
  });
}

void mvfit_truth_free(mvfit_truth* truth) { delete truth; }

int mvfit_truth_num_joints(size_t* out, const mvfit_truth* truth) {
  return mvfit::capi::guard(__func__, [&] {
    MVFIT_CHECK_NOT_NULL(out);
    *out = truth_of(truth).joints.size();
  });
}

int mvfit_truth_num_people(size_t* out, const mvfit_truth* truth) {
  return mvfit::capi::guard(__func__, [&] {
    MVFIT_CHECK_NOT_NULL(out);
    *out = truth_of(truth).people.size();
  });
}

int mvfit_truth_joint_name(const char** out, const mvfit_truth* truth, size_t index) {
  return mvfit::capi::guard(__func__, [&] { name_at(out, truth_of(truth).joints, index, "joint"); });
}

int mvfit_truth_person_id(const char** out, const mvfit_truth* truth, size_t index) {
  return mvfit::capi::guard(__func__, [&] { name_at(out, truth_of(truth).people, index, "person"); });
}

int mvfit_truth_frames(int64_t* out_first, int64_t* out_end, const char** out_up, const mvfit_truth* truth) {
  return mvfit::capi::guard(__func__, [&] {
    const auto& t = truth_of(truth);
    if (out_first) *out_first = t.first_frame;
    if (out_end) *out_end = t.end_frame();
    if (out_up) *out_up = t.up.c_str();
  });
}

int mvfit_truth_points(double* out, size_t capacity, size_t* out_count, const mvfit_truth* truth, int64_t frame,
                       const char* person) {
  return mvfit::capi::guard(__func__, [&] {
    const auto& t = truth_of(truth);
    MVFIT_CHECK_NOT_NULL(person);
    const int p = t.find_person(person);
    if (p < 0) fail(Errc::notfound, std::string("the ground truth has no person '") + person + "'");
    if (!mvfit::capi::rows_wanted(out, capacity, out_count, t.joints.size(), "mvfit_truth_points")) return;
    const mvfit::MatX3 pts = t.points(frame, p);
    std::copy(pts.data(), pts.data() + pts.size(), out);
  });
}

int mvfit_joint_map_builtin(mvfit_joint_map** out, const char* name) {
  if (out) *out = nullptr;
  return mvfit::capi::guard(__func__, [&] {
    MVFIT_CHECK_NOT_NULL(out);
    MVFIT_CHECK_NOT_NULL(name);
    *out = new_map(mvfit::offsets::builtin_joint_map(name));
  });
}

const char* mvfit_joint_map_builtin_name(size_t i) {
  const auto& names = mvfit::offsets::builtin_joint_map_names();
  return i < names.size() ? names[i].c_str() : nullptr;
}

int mvfit_joint_map_load(mvfit_joint_map** out, const char* path) {
  if (out) *out = nullptr;
  return mvfit::capi::guard(__func__, [&] {
    MVFIT_CHECK_NOT_NULL(out);
    MVFIT_CHECK_NOT_NULL(path);
    *out = new_map(mvfit::io::read_joint_map(path));
  });
}

int mvfit_joint_map_new(mvfit_joint_map** out, const char* name, const char* const* truth_names,
                        const char* const* points_a, const char* const* points_b, size_t count) {
  if (out) *out = nullptr;
  return mvfit::capi::guard(__func__, [&] {
    MVFIT_CHECK_NOT_NULL(out);
    MVFIT_CHECK_NOT_NULL(truth_names);
    MVFIT_CHECK_NOT_NULL(points_a);
    if (count == 0 || count > 100000) fail(Errc::inval, "count must be in 1..100000");
    mvfit::offsets::JointMap m;
    m.name = name ? name : "custom";
    for (size_t i = 0; i < count; ++i) {
      const std::string where = "entry " + std::to_string(i);
      if (!truth_names[i] || !points_a[i]) fail(Errc::inval, where + ": NULL name");
      mvfit::offsets::MapEntry e;
      e.truth = truth_names[i];
      e.points.push_back(mvfit::offsets::parse_point(points_a[i], where));
      if (points_b && points_b[i]) e.points.push_back(mvfit::offsets::parse_point(points_b[i], where));
      m.entries.push_back(std::move(e));
    }
    mvfit::offsets::validate(m);
    *out = new_map(std::move(m));
  });
}

void mvfit_joint_map_free(mvfit_joint_map* map) { delete map; }

int mvfit_joint_map_num_entries(size_t* out, const mvfit_joint_map* map) {
  return mvfit::capi::guard(__func__, [&] {
    MVFIT_CHECK_NOT_NULL(out);
    *out = map_of(map).entries.size();
  });
}

int mvfit_joint_map_truth_name(const char** out, const mvfit_joint_map* map, size_t index) {
  return mvfit::capi::guard(__func__, [&] {
    MVFIT_CHECK_NOT_NULL(out);
    const auto& m = map_of(map);
    if (index >= m.entries.size()) fail(Errc::inval, "entry index " + std::to_string(index) + " out of range");
    *out = m.entries[index].truth.c_str();
  });
}

int mvfit_joint_map_points(double* out, size_t capacity, size_t* out_count, const mvfit_joint_map* map,
                           const mvfit_layout* layout, const double* points, size_t num_points) {
  return mvfit::capi::guard(__func__, [&] {
    const auto& m = map_of(map);
    MVFIT_CHECK_NOT_NULL(points);
    const mvfit::Layout* l = layout ? &layout->layout : nullptr;
    const size_t expected = mvfit::kSmplJoints + (l ? static_cast<size_t>(l->size()) : 0);
    if (num_points != expected)
      fail(Errc::inval, std::to_string(num_points) + " points, expected " + std::to_string(expected) +
                            " (24 joints + the layout's keypoints)");
    std::vector<std::string> names;
    for (const auto& e : m.entries) names.push_back(e.truth);
    const mvfit::offsets::BoundMap bound = mvfit::offsets::bind_map(m, names, l);
    if (!mvfit::capi::rows_wanted(out, capacity, out_count, m.entries.size(), "mvfit_joint_map_points")) return;
    const mvfit::MatX3 p = mvfit::offsets::mapped_points(bound, points, static_cast<int>(num_points));
    std::copy(p.data(), p.data() + p.size(), out);
  });
}

}  // extern "C"
