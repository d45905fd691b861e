// C shim for the virtual markers of mvfit/export.h.
#include <cmath>
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "capi/conventions.hpp"
#include "capi/guard.hpp"
#include "capi/handles.hpp"
#include "io/results/markers.hpp"
#include "mvfit/export.h"

static_assert(offsetof(mvfit_marker_desc, vertices) == sizeof(void*), "mvfit_marker_desc layout");
static_assert(offsetof(mvfit_marker_desc, weights) == sizeof(void*) + 16, "mvfit_marker_desc layout");
static_assert(sizeof(mvfit_marker_desc) == sizeof(void*) + 48, "mvfit_marker_desc layout");

struct mvfit_marker_set {
  std::unique_ptr<mvfit::io::MarkerSet> set;
};

namespace {

mvfit_marker_set* make(const mvfit_model* model, std::vector<mvfit::io::MarkerDef> defs) {
  auto s = std::make_unique<mvfit_marker_set>();
  s->set = std::make_unique<mvfit::io::MarkerSet>(model->model, std::move(defs));
  return s.release();
}

}  // namespace

extern "C" {

int mvfit_marker_set_load(mvfit_marker_set** out, const char* path, const mvfit_model* model) {
  return mvfit::capi::guard(__func__, [&] {
    MVFIT_CHECK_NOT_NULL(out);
    *out = nullptr;
    MVFIT_CHECK_NOT_NULL(path);
    const mvfit::Model& m = mvfit::capi::model_of(model);
    *out = make(model, mvfit::io::read_marker_file(path, m.num_vertices()));
  });
}

int mvfit_marker_set_new(mvfit_marker_set** out, const mvfit_model* model, const mvfit_marker_desc* markers,
                         size_t num_markers) {
  return mvfit::capi::guard(__func__, [&] {
    MVFIT_CHECK_NOT_NULL(out);
    *out = nullptr;
    mvfit::capi::model_of(model);
    MVFIT_CHECK_ARG(num_markers > 0 && markers, "markers must list at least one marker");
    std::vector<mvfit::io::MarkerDef> defs;
    for (size_t i = 0; i < num_markers; ++i) {
      const mvfit_marker_desc& d = markers[i];
      MVFIT_CHECK_ARG(d.name != nullptr, "markers[" + std::to_string(i) + "].name must not be NULL");
      MVFIT_CHECK_ARG(d.reserved_ == 0, "markers[" + std::to_string(i) + "].reserved_ must be 0");
      mvfit::io::MarkerDef m;
      m.name = d.name;
      for (int s = 0; s < 3; ++s) {
        m.vertices[s] = d.vertices[s];
        m.weights[s] = d.vertices[s] >= 0 ? d.weights[s] : 0.0;
      }
      m.offset = d.offset;
      defs.push_back(m);
    }
    *out = make(model, std::move(defs));
  });
}

void mvfit_marker_set_free(mvfit_marker_set* set) { delete set; }

int mvfit_marker_set_count(size_t* out, const mvfit_marker_set* set) {
  return mvfit::capi::guard(__func__, [&] {
    MVFIT_CHECK_NOT_NULL(out);
    MVFIT_CHECK_NOT_NULL(set);
    *out = set->set->size();
  });
}

int mvfit_marker_set_name(const char** out, const mvfit_marker_set* set, size_t index) {
  return mvfit::capi::guard(__func__, [&] {
    MVFIT_CHECK_NOT_NULL(out);
    MVFIT_CHECK_NOT_NULL(set);
    MVFIT_CHECK_ARG(index < set->set->size(), "index " + std::to_string(index) + " out of range");
    *out = set->set->marker(index).name.c_str();
  });
}

int mvfit_marker_set_positions(double* out, size_t capacity, size_t* out_count, const mvfit_marker_set* set,
                               const double* betas, size_t num_betas, const double* pose, const double* trans) {
  return mvfit::capi::guard(__func__, [&] {
    MVFIT_CHECK_NOT_NULL(set);
    const size_t n = set->set->size();
    if (!mvfit::capi::rows_wanted(out, capacity, out_count, n, "mvfit_marker_set_positions")) return;
    const mvfit::Model& m = set->set->model();
    MVFIT_CHECK_ARG(num_betas <= static_cast<size_t>(m.num_betas()), "num_betas exceeds the model's shape directions");
    MVFIT_CHECK_ARG(num_betas == 0 || betas, "betas must not be NULL");
    const int np = m.num_pose_params();  // 3J
    std::vector<double> zero(static_cast<size_t>(np), 0.0);
    const double* p = pose ? pose : zero.data();
    const double* t = trans ? trans : zero.data();
    for (size_t i = 0; i < num_betas; ++i)
      if (!std::isfinite(betas[i])) mvfit::fail(mvfit::Errc::nonfinite, "betas[" + std::to_string(i) + "] is not finite");
    for (int i = 0; i < np; ++i)
      if (!std::isfinite(p[i])) mvfit::fail(mvfit::Errc::nonfinite, "pose[" + std::to_string(i) + "] is not finite");
    for (int i = 0; i < 3; ++i)
      if (!std::isfinite(t[i])) mvfit::fail(mvfit::Errc::nonfinite, "trans[" + std::to_string(i) + "] is not finite");
    set->set->positions(betas, static_cast<int>(num_betas), p, t, out);
  });
}

}  // extern "C"
