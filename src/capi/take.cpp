// C API of whole-take refinement (include/mvfit/take.h) over mvfit::take::Take.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "capi/conventions.hpp"
#include "capi/fit_handles.hpp"
#include "capi/guard.hpp"
#include "capi/rig_handle.hpp"
#include "capi/take_params.hpp"
#include "core/take/take.hpp"
#include "mvfit/take.h"

static_assert(sizeof(mvfit_take_options) == 24, "mvfit_take_options layout");
static_assert(sizeof(mvfit_take_summary) == 64, "mvfit_take_summary layout");

struct mvfit_take {
  std::shared_ptr<const mvfit::Model> model;
  std::unique_ptr<mvfit::take::Take> take;
  mvfit::take::TakeOptions options;
  size_t num_views = 0, num_keypoints = 0;
  bool use_confidence = true;
};

namespace {

using mvfit::Errc;
using mvfit::fail;
using mvfit::capi::check_version;
using mvfit::take::TakeOptions;

mvfit_take& take_of(const mvfit_take* t) {
  if (!t || !t->take) fail(Errc::inval, "take must not be NULL");
  return *const_cast<mvfit_take*>(t);
}

// The take rebuilt with new options (parameters apply from the next refine;
// the frames and the shape stay).
void apply(mvfit_take& t) { t.take->set_options(t.options); }

}  // namespace

extern "C" {

int mvfit_take_options_init(mvfit_take_options* opts, unsigned int version) {
  return mvfit::capi::guard(__func__, [&] {
    MVFIT_CHECK_NOT_NULL(opts);
    check_version(version, MVFIT_TAKE_OPTIONS_VERSION, "mvfit_take_options");
    *opts = mvfit_take_options MVFIT_TAKE_OPTIONS_INIT;
    opts->version = version;
  });
}

int mvfit_take_param_bounds(double* out_lower, double* out_upper, int id) {
  return mvfit::capi::guard(__func__, [&] { mvfit::capi::take_param_bounds(out_lower, out_upper, id); });
}

int mvfit_take_set_param(mvfit_take* take, int id, double value) {
  return mvfit::capi::guard(__func__, [&] {
    mvfit_take& t = take_of(take);
    mvfit::capi::set_take_param(t.options, id, value);
    apply(t);
  });
}

int mvfit_take_get_param(double* out, const mvfit_take* take, int id) {
  return mvfit::capi::guard(__func__, [&] {
    MVFIT_CHECK_NOT_NULL(out);
    *out = mvfit::capi::get_take_param(take_of(take).options, id);
  });
}

int mvfit_take_new(mvfit_take** out, const mvfit_fitter* fitter, const mvfit_rig* rig,
                   const mvfit_take_options* options) {
  return mvfit::capi::guard(__func__, [&] {
    MVFIT_CHECK_NOT_NULL(out);
    *out = nullptr;
    if (!fitter || !fitter->fitter) fail(Errc::inval, "fitter must not be NULL");
    mvfit_take_options o = MVFIT_TAKE_OPTIONS_INIT;
    if (options) {
      check_version(options->version, MVFIT_TAKE_OPTIONS_VERSION, "mvfit_take_options");
      o = *options;
    }
    MVFIT_CHECK_ARG(o.refine_shape == 0 || o.refine_shape == 1, "options.refine_shape must be 0 or 1");
    MVFIT_CHECK_ARG(o.fps > 0 && std::isfinite(o.fps), "options.fps must be > 0");
    MVFIT_CHECK_ARG(o.threads <= 256, "options.threads must be <= 256");
    const mvfit::fit::Fitter& f = *fitter->fitter;
    auto t = std::make_unique<mvfit_take>();
    t->model = fitter->model;
    t->options.fps = o.fps;
    t->options.refine_shape = o.refine_shape != 0;
    t->options.threads = static_cast<int>(o.threads);
    // The per-frame stage 2's weights carry over as the take's starting values,
    // but for the shape prior: the take's one shape sees every frame's data, and
    // its own default (TakeOptions::shape, a third of stage 2's) was chosen on
    // Shelf's learning frames (docs/fitting.md, "Take refinement").
    t->options.pose_prior = f.options().stage2.pose_prior;
    t->options.keypoints = f.options().stage2.keypoints;
    t->options.shape_bound = f.options().shape_bound;
    t->use_confidence = f.options().use_confidence;
    std::vector<mvfit::Camera> cams;
    if (rig) cams = rig->rig.cameras();
    t->num_views = cams.size();
    t->num_keypoints = static_cast<size_t>(f.layout().size());
    t->take = std::make_unique<mvfit::take::Take>(t->model, f.layout(), f.shared_pose_prior(), std::move(cams),
                                                  t->options, f.num_betas());
    *out = t.release();
  });
}

void mvfit_take_free(mvfit_take* take) { delete take; }

int mvfit_take_add_frame(mvfit_take* take, const mvfit_fit_result* fit, const double* keypoints, size_t num_views,
                         size_t num_keypoints) {
  return mvfit::capi::guard(__func__, [&] {
    mvfit_take& t = take_of(take);
    if (keypoints) {
      MVFIT_CHECK_ARG(t.num_views > 0, "2D keypoints given, but the take was created without a rig");
      MVFIT_CHECK_ARG(num_views == t.num_views, "num_views " + std::to_string(num_views) + ", the rig has " +
                                                    std::to_string(t.num_views) + " cameras");
      MVFIT_CHECK_ARG(num_keypoints == t.num_keypoints, "num_keypoints " + std::to_string(num_keypoints) +
                                                            ", the layout has " + std::to_string(t.num_keypoints));
    }
    t.take->add_frame(fit ? &fit->r : nullptr, keypoints, t.use_confidence);
  });
}

int mvfit_take_frames(size_t* out_first, size_t* out_end, const mvfit_take* take) {
  return mvfit::capi::guard(__func__, [&] {
    const mvfit_take& t = take_of(take);
    if (out_first) *out_first = t.take->first_frame();
    if (out_end) *out_end = t.take->end_frame();
  });
}

int mvfit_take_refine(mvfit_take_summary* out, mvfit_take* take, size_t first, size_t count) {
  return mvfit::capi::guard(__func__, [&] {
    mvfit_take& t = take_of(take);
    if (out) check_version(out->version, MVFIT_TAKE_SUMMARY_VERSION, "mvfit_take_summary");
    MVFIT_CHECK_ARG(count > 0, "count must be > 0");
    MVFIT_CHECK_ARG(first <= SIZE_MAX - count, "first + count overflows");
    const mvfit::take::RefineReport r = t.take->refine(first, first + count);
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

int mvfit_take_hold_shape(mvfit_take* take) {
  return mvfit::capi::guard(__func__, [&] { take_of(take).take->hold_shape(); });
}

int mvfit_take_betas(double* out, size_t capacity, size_t* out_count, const mvfit_take* take) {
  return mvfit::capi::guard(__func__, [&] {
    const mvfit_take& t = take_of(take);
    const std::vector<double> b = t.take->betas();
    if (!out && capacity == 0) {
      MVFIT_CHECK_ARG(out_count != nullptr, "out_count must not be NULL for a count query");
      *out_count = b.size();
      return;
    }
    if (out_count) *out_count = b.size();
    if (capacity < b.size())
      fail(Errc::bufsize, "capacity " + std::to_string(capacity) + " < " + std::to_string(b.size()) + " betas");
    MVFIT_CHECK_NOT_NULL(out);
    std::copy(b.begin(), b.end(), out);
  });
}

int mvfit_take_keypoint_offsets(double* out, size_t capacity, size_t* out_count, const mvfit_take* take) {
  return mvfit::capi::guard(__func__, [&] {
    const mvfit_take& t = take_of(take);
    const mvfit::MatX3 o = t.take->keypoint_offsets();
    if (!mvfit::capi::rows_wanted(out, capacity, out_count, static_cast<size_t>(o.rows()), __func__)) return;
    for (int k = 0; k < o.rows(); ++k)
      for (int c = 0; c < 3; ++c) out[3 * k + c] = o(k, c);
  });
}

int mvfit_take_result(mvfit_fit_result** out, mvfit_take* take, size_t frame) {
  return mvfit::capi::guard(__func__, [&] {
    MVFIT_CHECK_NOT_NULL(out);
    *out = nullptr;
    mvfit_take& t = take_of(take);
    auto r = std::make_unique<mvfit_fit_result>();
    r->model = t.model;
    r->r = t.take->result(frame);
    *out = r.release();
  });
}

int mvfit_take_release(mvfit_take* take, size_t before) {
  return mvfit::capi::guard(__func__, [&] { take_of(take).take->release(before); });
}

}  // extern "C"
