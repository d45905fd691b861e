// C API of the fitter (include/mvfit/fit.h): creation, parameters, layout,
// prior, the fit calls. Results are read in fit_result.cpp.
#include <cmath>
#include <cstddef>
#include <memory>
#include <string>

#include "capi/fit_handles.hpp"
#include "capi/fit_params.hpp"
#include "capi/guard.hpp"
#include "capi/handles.hpp"
#include "capi/layout_handle.hpp"
#include "capi/rig_handle.hpp"
#include "core/fit/fit_2d.hpp"
#include "io/npz/npz.hpp"
#include "mvfit/fit.h"

static_assert(sizeof(mvfit_fitter_options) == 36, "mvfit_fitter_options layout");
static_assert(sizeof(mvfit_fit_terms) == 40, "mvfit_fit_terms layout");
static_assert(sizeof(mvfit_fit_stage_info) == 80, "mvfit_fit_stage_info layout");
static_assert(offsetof(mvfit_fit_stage_info, terms) == 32, "mvfit_fit_stage_info layout");
static_assert(offsetof(mvfit_fit_summary, stage) == 40, "mvfit_fit_summary layout");

namespace {

using mvfit::Errc;
using mvfit::fail;

mvfit::fit::FitOptions to_core(const mvfit_fitter_options* o) {
  mvfit::fit::FitOptions f;
  if (!o) return f;
  if (o->version != MVFIT_FITTER_OPTIONS_VERSION)
    fail(Errc::version, "unsupported mvfit_fitter_options version " + std::to_string(o->version));
  auto flag = [](int32_t v, const char* name) {
    if (v != 0 && v != 1) fail(Errc::inval, std::string("options.") + name + " must be 0 or 1");
    return v != 0;
  };
  if (o->num_betas < 0) fail(Errc::inval, "options.num_betas must be >= 0");
  f.num_betas = o->num_betas;
  f.use_boc = flag(o->use_boc, "use_boc");
  f.use_confidence = flag(o->use_confidence, "use_confidence");
  f.robust_triangulation = flag(o->robust_triangulation, "robust_triangulation");
  f.warm_start = flag(o->warm_start, "warm_start");
  f.limited_memory = flag(o->limited_memory, "limited_memory");
  f.shape_frames = o->shape_frames;
  f.print_level = o->print_level;
  return f;
}

mvfit::fit::Fitter& fitter_of(mvfit_fitter* f) {
  if (!f || !f->fitter) fail(Errc::inval, "fitter must not be NULL");
  return *f->fitter;
}

bool same_cameras(const std::vector<mvfit::Camera>& a, const std::vector<mvfit::Camera>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    const mvfit::Camera &x = a[i], &y = b[i];
    if (x.fx != y.fx || x.fy != y.fy || x.cx != y.cx || x.cy != y.cy || x.skew != y.skew ||
        x.model != y.model || x.dist != y.dist || x.R != y.R || x.t != y.t)
      return false;
  }
  return true;
}

// Stores the result in the fitter, hands a copy to *out, maps a failed stage to ESOLVER.
void finish(mvfit_fit_result** out, mvfit_fitter* f, mvfit::fit::FitResult&& r) {
  auto res = std::make_unique<mvfit_fit_result>();
  res->model = f->model;
  res->r = std::move(r);
  if (out) *out = new mvfit_fit_result(*res);
  f->last = std::move(res);
  if (!f->last->r.ok()) fail(Errc::solver, f->last->r.failure);
}

}  // namespace

extern "C" {

int mvfit_fitter_options_init(mvfit_fitter_options* opts, unsigned int version) {
  return mvfit::capi::guard(__func__, [&] {
    MVFIT_CHECK_NOT_NULL(opts);
    if (version != MVFIT_FITTER_OPTIONS_VERSION)
      fail(Errc::version, "unsupported mvfit_fitter_options version " + std::to_string(version));
    *opts = mvfit_fitter_options MVFIT_FITTER_OPTIONS_INIT;
  });
}

int mvfit_fitter_new(mvfit_fitter** out, const mvfit_model* model, const mvfit_fitter_options* options) {
  return mvfit::capi::guard(__func__, [&] {
    MVFIT_CHECK_NOT_NULL(out);
    *out = nullptr;
    const mvfit::Model& m = mvfit::capi::model_of(model);
    auto f = std::make_unique<mvfit_fitter>();
    f->model = model->model;
    f->fitter = std::make_unique<mvfit::fit::Fitter>(m, to_core(options));
    *out = f.release();
  });
}

void mvfit_fitter_free(mvfit_fitter* fitter) { delete fitter; }

int mvfit_fitter_set_param(mvfit_fitter* fitter, int param, double value) {
  return mvfit::capi::guard(__func__, [&] {
    mvfit::fit::Fitter& f = fitter_of(fitter);
    mvfit::fit::FitOptions o = f.options();
    mvfit::capi::set_param(o, param, value);
    f.set_options(o);
  });
}

int mvfit_fitter_get_param(double* out, const mvfit_fitter* fitter, int param) {
  return mvfit::capi::guard(__func__, [&] {
    MVFIT_CHECK_NOT_NULL(out);
    const mvfit::fit::Fitter& f = fitter_of(const_cast<mvfit_fitter*>(fitter));
    *out = mvfit::capi::get_param(f.options(), param);
  });
}

int mvfit_fitter_param_bounds(double* out_lower, double* out_upper, int param) {
  return mvfit::capi::guard(__func__, [&] {
    const mvfit::capi::ParamInfo* p = mvfit::capi::find_param(param);
    if (!p) fail(Errc::inval, "unknown fit parameter " + std::to_string(param));
    if (out_lower) *out_lower = p->lower;
    if (out_upper) *out_upper = p->upper;
  });
}

int mvfit_fitter_set_layout(mvfit_fitter* fitter, const mvfit_layout* layout) {
  return mvfit::capi::guard(__func__, [&] {
    mvfit::fit::Fitter& f = fitter_of(fitter);
    const mvfit::Layout& l = mvfit::capi::layout_of(layout);
    f.set_layout(mvfit::fit::from_layout(l, *fitter->model));
    fitter->last.reset();
  });
}

int mvfit_fitter_num_keypoints(size_t* out, const mvfit_fitter* fitter) {
  return mvfit::capi::guard(__func__, [&] {
    MVFIT_CHECK_NOT_NULL(out);
    *out = static_cast<size_t>(fitter_of(const_cast<mvfit_fitter*>(fitter)).layout().size());
  });
}

int mvfit_fitter_load_pose_prior(mvfit_fitter* fitter, const char* path) {
  return mvfit::capi::guard(__func__, [&] {
    mvfit::fit::Fitter& f = fitter_of(fitter);
    if (!path) {
      f.set_pose_prior(nullptr);
      return;
    }
    const auto arrays = mvfit::io::read_npz(path);
    auto get = [&](const char* key) -> const mvfit::io::NpyArray& {
      auto it = arrays.find(key);
      if (it == arrays.end()) fail(Errc::missing, std::string(path) + ": no '" + key + "' array");
      if (it->second.data.empty() && it->second.size() > 0)
        fail(Errc::shape, std::string(path) + ": '" + key + "' is not numeric");
      return it->second;
    };
    const auto& means = get("means");
    const auto& covars = get("covars");
    const auto& weights = get("weights");
    if (means.shape.size() != 2 || means.shape[1] != 69)
      fail(Errc::shape, std::string(path) + ": 'means' must be K x 69");
    const int64_t k = means.shape[0];
    if (covars.shape != std::vector<int64_t>{k, 69, 69})
      fail(Errc::shape, std::string(path) + ": 'covars' must be K x 69 x 69");
    if (weights.shape.size() != 1 || weights.shape[0] != k)
      fail(Errc::shape, std::string(path) + ": 'weights' must have K entries");
    f.set_pose_prior(std::make_shared<mvfit::fit::GmmPosePrior>(means.data, covars.data,
                                                                weights.data, static_cast<int>(k)));
  });
}

int mvfit_fitter_reset(mvfit_fitter* fitter) {
  return mvfit::capi::guard(__func__, [&] {
    fitter_of(fitter).reset();
    fitter->last.reset();
  });
}

int mvfit_fitter_fit_2d(mvfit_fit_result** out, mvfit_fitter* fitter, const mvfit_rig* rig,
                        const double* keypoints, size_t num_views, size_t num_keypoints) {
  return mvfit::capi::guard(__func__, [&] {
    if (out) *out = nullptr;
    mvfit::fit::Fitter& f = fitter_of(fitter);
    const mvfit::Rig& r = mvfit::capi::rig_of(rig);
    MVFIT_CHECK_NOT_NULL(keypoints);
    if (r.empty()) fail(Errc::inval, "the rig has no cameras");
    if (num_views != static_cast<size_t>(r.size()))
      fail(Errc::inval, "num_views (" + std::to_string(num_views) + ") differs from the rig's " +
                            std::to_string(r.size()) + " cameras");
    if (num_keypoints != static_cast<size_t>(f.layout().size()))
      fail(Errc::shape, "num_keypoints (" + std::to_string(num_keypoints) + ") differs from the layout's " +
                            std::to_string(f.layout().size()));
    if (!fitter->tri || !same_cameras(fitter->tri_cameras, r.cameras())) {
      fitter->tri = std::make_unique<mvfit::Triangulator>(r, mvfit::fit::triangulate_options(f.options()));
      fitter->tri_cameras = r.cameras();
    }
    finish(out, fitter, mvfit::fit::fit_2d(f, *fitter->tri, keypoints, static_cast<int>(num_keypoints)));
  });
}

int mvfit_fitter_fit_3d(mvfit_fit_result** out, mvfit_fitter* fitter, const double* keypoints,
                        const double* confidences, size_t num_keypoints) {
  return mvfit::capi::guard(__func__, [&] {
    if (out) *out = nullptr;
    mvfit::fit::Fitter& f = fitter_of(fitter);
    MVFIT_CHECK_NOT_NULL(keypoints);
    if (num_keypoints != static_cast<size_t>(f.layout().size()))
      fail(Errc::shape, "num_keypoints (" + std::to_string(num_keypoints) + ") differs from the layout's " +
                            std::to_string(f.layout().size()));
    const int k = static_cast<int>(num_keypoints);
    mvfit::MatX3 target(k, 3);
    std::vector<double> conf(static_cast<size_t>(k), 1.0);
    for (int i = 0; i < k; ++i) {
      for (int c = 0; c < 3; ++c) target(i, c) = keypoints[3 * i + c];
      if (confidences) conf[i] = confidences[i];
    }
    finish(out, fitter, f.fit(target, conf));
  });
}

int mvfit_fitter_last_result(const mvfit_fit_result** out, const mvfit_fitter* fitter) {
  return mvfit::capi::guard(__func__, [&] {
    MVFIT_CHECK_NOT_NULL(out);
    *out = nullptr;
    MVFIT_CHECK_NOT_NULL(fitter);
    if (!fitter->last) fail(Errc::nodata, "the fitter has no result yet");
    *out = fitter->last.get();
  });
}

}  // extern "C"
