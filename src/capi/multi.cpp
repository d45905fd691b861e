// C API of multi-person capture (include/mvfit/multi.h) over mvfit::multi::People.
#include <algorithm>
#include <climits>
#include <cmath>
#include <cstddef>
#include <memory>
#include <string>

#include "capi/conventions.hpp"
#include "capi/fit_handles.hpp"
#include "capi/guard.hpp"
#include "capi/rig_handle.hpp"
#include "capi/take_params.hpp"
#include "core/fit/fit_2d.hpp"
#include "core/multi/people.hpp"
#include "mvfit/multi.h"

static_assert(sizeof(mvfit_tracker_options) == 112, "mvfit_tracker_options layout");
static_assert(offsetof(mvfit_tracker_options, epipolar_px) == 56, "mvfit_tracker_options layout");
static_assert(sizeof(mvfit_tracker_frame_summary) == 104, "mvfit_tracker_frame_summary layout");
static_assert(sizeof(mvfit_track_info) == 48, "mvfit_track_info layout");

struct mvfit_tracker {
  std::unique_ptr<mvfit::multi::People> people;
  std::shared_ptr<const mvfit::Model> model;
  size_t views = 0, keypoints = 0;
};

namespace {

using mvfit::Errc;
using mvfit::fail;
using mvfit::capi::check_version;

mvfit_tracker& tracker_of(const mvfit_tracker* t) {
  if (!t || !t->people) fail(Errc::inval, "tracker must not be NULL");
  return *const_cast<mvfit_tracker*>(t);
}

int count_of(uint32_t v, const char* name, uint32_t lower) {
  if (v < lower || v > 1000000u)
    fail(Errc::inval, std::string("options.") + name + " must be in [" + std::to_string(lower) + ", 1000000]");
  return static_cast<int>(v);
}

int frame_of(size_t f) {
  if (f > static_cast<size_t>(INT_MAX)) fail(Errc::nodata, "frame " + std::to_string(f) + " is not held");
  return static_cast<int>(f);
}

// Copies n items into the one buffer protocol (out NULL + capacity 0 = count query).
template <class T>
void give(T* out, size_t capacity, size_t* out_count, const std::vector<T>& v) {
  if (!out && capacity == 0) {
    MVFIT_CHECK_ARG(out_count != nullptr, "out_count must not be NULL for a count query");
    *out_count = v.size();
    return;
  }
  if (out_count) *out_count = v.size();
  if (capacity < v.size())
    fail(Errc::bufsize, "capacity " + std::to_string(capacity) + " < " + std::to_string(v.size()));
  MVFIT_CHECK_NOT_NULL(out);
  std::copy(v.begin(), v.end(), out);
}

const mvfit::multi::TrackFrame& held_frame(const mvfit_tracker& t, int32_t id, size_t frame) {
  const mvfit::multi::PersonTrack* p = t.people->find(id);
  if (!p) fail(Errc::notfound, "no track with id " + std::to_string(id));
  const mvfit::multi::TrackFrame* f = p->at(frame_of(frame));
  if (!f) fail(Errc::nodata, "track " + std::to_string(id) + " holds no frame " + std::to_string(frame));
  return *f;
}

mvfit::multi::PeopleOptions to_core(const mvfit_tracker_options& o, const mvfit::fit::Fitter* f) {
  MVFIT_CHECK_ARG(o.fit == 0 || o.fit == 1, "options.fit must be 0 or 1");
  MVFIT_CHECK_ARG(o.take == 0 || o.take == 1, "options.take must be 0 or 1");
  MVFIT_CHECK_ARG(o.fps > 0 && std::isfinite(o.fps), "options.fps must be finite and > 0");
  mvfit::multi::PeopleOptions p;
  mvfit::multi::AssociateOptions& a = p.associate;
  a.affinity.epipolar_px = o.epipolar_px;
  a.affinity.min_confidence = o.min_confidence;
  a.join_px = o.join_px;
  a.min_keypoints = count_of(o.min_keypoints, "min_keypoints", 1);
  a.min_views = count_of(o.min_views, "min_views", 2);
  a.triangulation = o.triangulation ? mvfit::capi::to_core(o.triangulation)
                    : f            ? mvfit::fit::triangulate_options(f->options())
                                   : mvfit::TriangulateOptions{};
  mvfit::multi::TrackOptions& tr = p.track;
  tr.fps = o.fps;
  tr.gate_m = o.gate_m;
  tr.tentative_gate_m = o.tentative_gate_m;
  tr.max_speed_mps = o.max_speed_mps;
  tr.max_missed = count_of(o.max_missed, "max_missed", 0);
  tr.min_hits = count_of(o.min_hits, "min_hits", 1);
  tr.min_hits_two_views = count_of(o.min_hits_two_views, "min_hits_two_views", 1);
  tr.max_people = count_of(o.max_people, "max_people", 0);
  p.shape_frames = count_of(o.shape_frames, "shape_frames", 0);
  p.keep_take = o.take != 0;
  p.take.fps = o.fps;
  if (f) {  // the per-frame stage 2's weights carry over as the takes' starting values (as mvfit_take_new)
    p.take.pose_prior = f->options().stage2.pose_prior;
    p.take.shape = f->options().stage2.shape;
    p.take.keypoints = f->options().stage2.keypoints;
    p.take.shape_bound = f->options().shape_bound;
  }
  p.validate();
  return p;
}

}  // namespace

extern "C" {

int mvfit_tracker_options_init(mvfit_tracker_options* opts, unsigned int version) {
  return mvfit::capi::guard(__func__, [&] {
    MVFIT_CHECK_NOT_NULL(opts);
    check_version(version, MVFIT_TRACKER_OPTIONS_VERSION, "mvfit_tracker_options");
    *opts = mvfit_tracker_options MVFIT_TRACKER_OPTIONS_INIT;
    opts->version = version;
  });
}

int mvfit_tracker_new(mvfit_tracker** out, const mvfit_rig* rig, const mvfit_fitter* fitter,
                      const mvfit_tracker_options* options) {
  return mvfit::capi::guard(__func__, [&] {
    MVFIT_CHECK_NOT_NULL(out);
    *out = nullptr;
    const mvfit::Rig& r = mvfit::capi::rig_of(rig);
    if (r.empty()) fail(Errc::inval, "the rig has no cameras");
    mvfit_tracker_options o = MVFIT_TRACKER_OPTIONS_INIT;
    if (options) {
      check_version(options->version, MVFIT_TRACKER_OPTIONS_VERSION, "mvfit_tracker_options");
      o = *options;
    }
    if (fitter && !fitter->fitter) fail(Errc::inval, "fitter is not a fitter");
    const mvfit::fit::Fitter* f = fitter ? fitter->fitter.get() : nullptr;
    if (o.fit && !f) fail(Errc::inval, "options.fit is 1 but no fitter was given");
    size_t k = o.num_keypoints;
    if (f) {
      const size_t lk = static_cast<size_t>(f->layout().size());
      if (k != 0 && k != lk)
        fail(Errc::inval, "options.num_keypoints " + std::to_string(k) + " differs from the fitter's layout (" +
                              std::to_string(lk) + ")");
      k = lk;
    }
    MVFIT_CHECK_ARG(k > 0 && k <= 100000, "options.num_keypoints must be given (1 .. 100000) without a fitter");
    const mvfit::multi::PeopleOptions po = to_core(o, f);
    std::unique_ptr<mvfit::multi::FitSetup> setup;
    if (o.fit) {
      setup = std::make_unique<mvfit::multi::FitSetup>();
      setup->model = fitter->model;
      setup->options = f->options();
      setup->layout = f->layout();
      setup->prior = f->shared_pose_prior();
      setup->limits = f->limits();
    }
    auto t = std::make_unique<mvfit_tracker>();
    if (o.fit) t->model = fitter->model;
    t->views = static_cast<size_t>(r.size());
    t->keypoints = k;
    t->people = std::make_unique<mvfit::multi::People>(r, static_cast<int>(k), std::move(setup), po);
    *out = t.release();
  });
}

void mvfit_tracker_free(mvfit_tracker* tracker) { delete tracker; }

int mvfit_tracker_add_frame(mvfit_tracker_frame_summary* out, mvfit_tracker* tracker, const double* keypoints,
                            const size_t* num_people, size_t num_views, size_t num_keypoints) {
  return mvfit::capi::guard(__func__, [&] {
    mvfit_tracker& t = tracker_of(tracker);
    if (out) check_version(out->version, MVFIT_TRACKER_FRAME_SUMMARY_VERSION, "mvfit_tracker_frame_summary");
    if (num_views != t.views)
      fail(Errc::inval, "num_views " + std::to_string(num_views) + ", the rig has " + std::to_string(t.views) + " cameras");
    MVFIT_CHECK_NOT_NULL(num_people);
    if (num_keypoints != t.keypoints)
      fail(Errc::shape, "num_keypoints " + std::to_string(num_keypoints) + ", the tracker's people have " +
                            std::to_string(t.keypoints));
    const mvfit::multi::Frame2D f = mvfit::multi::Frame2D::from_counts(keypoints, num_people, num_views, num_keypoints);
    const size_t frame = static_cast<size_t>(t.people->num_frames());
    const mvfit::multi::PeopleReport r = t.people->add_frame(f);
    if (!out) return;
    out->reserved_ = 0;
    out->frame = frame;
    out->detections = static_cast<size_t>(r.association.detections);
    out->detections_assigned = static_cast<size_t>(r.association.assigned);
    out->people = static_cast<size_t>(r.people);
    out->tracks_observed = static_cast<size_t>(r.observed);
    out->tracks_confirmed = static_cast<size_t>(r.confirmed);
    out->tracks_ended = static_cast<size_t>(r.ended);
    out->fits = static_cast<size_t>(r.fits);
    out->fits_failed = static_cast<size_t>(r.fits_failed);
    out->association_seconds = r.association.seconds;
    out->tracking_seconds = r.tracking_seconds;
    out->fit_seconds = r.fit_seconds;
  });
}

int mvfit_tracker_num_frames(size_t* out, const mvfit_tracker* tracker) {
  return mvfit::capi::guard(__func__, [&] {
    MVFIT_CHECK_NOT_NULL(out);
    *out = static_cast<size_t>(tracker_of(tracker).people->num_frames());
  });
}

int mvfit_tracker_observed(int32_t* out, size_t capacity, size_t* out_count, const mvfit_tracker* tracker) {
  return mvfit::capi::guard(__func__, [&] {
    const std::vector<int> ids = tracker_of(tracker).people->observed_ids();
    give(out, capacity, out_count, std::vector<int32_t>(ids.begin(), ids.end()));
  });
}

int mvfit_tracker_ids(int32_t* out, size_t capacity, size_t* out_count, const mvfit_tracker* tracker) {
  return mvfit::capi::guard(__func__, [&] {
    const std::vector<int> ids = tracker_of(tracker).people->ids();
    give(out, capacity, out_count, std::vector<int32_t>(ids.begin(), ids.end()));
  });
}

int mvfit_tracker_assignment(int32_t* out, size_t capacity, size_t* out_count, const mvfit_tracker* tracker) {
  return mvfit::capi::guard(__func__, [&] {
    const std::vector<int>& a = tracker_of(tracker).people->assignment();
    give(out, capacity, out_count, std::vector<int32_t>(a.begin(), a.end()));
  });
}

int mvfit_tracker_track(mvfit_track_info* out, const mvfit_tracker* tracker, int32_t id) {
  return mvfit::capi::guard(__func__, [&] {
    MVFIT_CHECK_NOT_NULL(out);
    check_version(out->version, MVFIT_TRACK_INFO_VERSION, "mvfit_track_info");
    const mvfit::multi::PersonTrack* p = tracker_of(tracker).people->find(id);
    if (!p) fail(Errc::notfound, "no track with id " + std::to_string(id));
    out->id = p->id;
    out->live = p->live ? 1 : 0;
    out->reserved_ = 0;
    out->first_frame = p->frames.empty() ? static_cast<size_t>(p->last_seen) : static_cast<size_t>(p->frames.front().frame);
    out->last_seen = static_cast<size_t>(p->last_seen);
    out->frames_observed = out->frames_fitted = 0;
    for (const mvfit::multi::TrackFrame& f : p->frames) {
      out->frames_observed += f.observed;
      out->frames_fitted += f.fitted;
    }
  });
}

int mvfit_tracker_track_points(double* out_points, mvfit_triangulated_info* out_info, size_t capacity,
                               size_t* out_count, const mvfit_tracker* tracker, int32_t id, size_t frame) {
  return mvfit::capi::guard(__func__, [&] {
    const mvfit_tracker& t = tracker_of(tracker);
    const mvfit::multi::TrackFrame& f = held_frame(t, id, frame);
    const size_t k = t.keypoints;
    if (!out_points && capacity == 0) {
      MVFIT_CHECK_ARG(out_count != nullptr, "out_count must not be NULL for a count query");
      *out_count = k;
      return;
    }
    if (out_count) *out_count = k;
    if (capacity < k) fail(Errc::bufsize, "capacity " + std::to_string(capacity) + " < " + std::to_string(k) + " keypoints");
    MVFIT_CHECK_NOT_NULL(out_points);
    const double nan = std::nan("");
    for (size_t i = 0; i < k; ++i) {
      const bool has = f.observed && i < f.points.size();
      const mvfit::TriPoint* p = has ? &f.points[i] : nullptr;
      for (int c = 0; c < 3; ++c) out_points[3 * i + static_cast<size_t>(c)] = p ? p->X(c) : nan;
      if (!out_info) continue;
      mvfit_triangulated_info& info = out_info[i];
      info.confidence = p ? p->confidence : 0.0;
      info.reproj_error_px = p ? p->reproj_error_px : nan;
      info.view_mask = p ? p->view_mask : 0;
      info.views_used = p ? static_cast<uint32_t>(p->views_used) : 0u;
      info.status = p ? static_cast<int32_t>(p->status) : MVFIT_TRI_MISSING;
    }
  });
}

int mvfit_tracker_track_detections(int32_t* out, size_t capacity, size_t* out_count, const mvfit_tracker* tracker,
                                   int32_t id, size_t frame) {
  return mvfit::capi::guard(__func__, [&] {
    const mvfit_tracker& t = tracker_of(tracker);
    const mvfit::multi::TrackFrame& f = held_frame(t, id, frame);
    std::vector<int32_t> d(t.views, -1);
    if (f.observed)
      for (size_t v = 0; v < t.views && v < f.detection.size(); ++v) d[v] = f.detection[v];
    give(out, capacity, out_count, d);
  });
}

int mvfit_tracker_track_result(mvfit_fit_result** out, mvfit_tracker* tracker, int32_t id, size_t frame) {
  return mvfit::capi::guard(__func__, [&] {
    MVFIT_CHECK_NOT_NULL(out);
    *out = nullptr;
    mvfit_tracker& t = tracker_of(tracker);
    if (!t.people->fitting()) fail(Errc::inval, "the tracker does not fit bodies (options.fit 0)");
    auto r = std::make_unique<mvfit_fit_result>();
    r->model = t.model;
    r->r = t.people->result(id, frame_of(frame));
    *out = r.release();
  });
}

int mvfit_tracker_refine(mvfit_take_summary* out, mvfit_tracker* tracker, int32_t id, size_t first, size_t count) {
  return mvfit::capi::guard(__func__, [&] {
    mvfit_tracker& t = tracker_of(tracker);
    if (out) check_version(out->version, MVFIT_TAKE_SUMMARY_VERSION, "mvfit_take_summary");
    MVFIT_CHECK_ARG(count > 0, "count must be > 0");
    MVFIT_CHECK_ARG(first <= SIZE_MAX - count, "first + count overflows");
    const int a = static_cast<int>(std::min(first, static_cast<size_t>(INT_MAX)));
    const int b = static_cast<int>(std::min(first + count, static_cast<size_t>(INT_MAX)));
    const mvfit::take::RefineReport r = t.people->refine(id, a, b);
    if (!out) return;
    out->iterations = r.iterations;
    out->factorizations = r.factorizations;
    out->converged = r.stop == "iteration limit" ? 0 : 1;
    out->reserved_ = 0;
    out->objective_before = r.f0;
    out->objective_after = r.f;
    out->seconds = r.seconds;
    out->factor_seconds = r.factor_seconds;
    out->eval_seconds = r.eval_seconds;
  });
}

int mvfit_tracker_set_take_param(mvfit_tracker* tracker, int param, double value) {
  return mvfit::capi::guard(__func__, [&] {
    mvfit_tracker& t = tracker_of(tracker);
    mvfit::take::TakeOptions o = t.people->options().take;
    mvfit::capi::set_take_param(o, param, value);
    t.people->set_take_options(o);
  });
}

int mvfit_tracker_get_take_param(double* out, const mvfit_tracker* tracker, int param) {
  return mvfit::capi::guard(__func__, [&] {
    MVFIT_CHECK_NOT_NULL(out);
    *out = mvfit::capi::get_take_param(tracker_of(tracker).people->options().take, param);
  });
}

int mvfit_tracker_release(mvfit_tracker* tracker, size_t before) {
  return mvfit::capi::guard(__func__, [&] {
    tracker_of(tracker).people->release(static_cast<int>(std::min(before, static_cast<size_t>(INT_MAX))));
  });
}

}  // extern "C"
