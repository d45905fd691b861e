// mvfit_layout_keypoints: a layout's keypoints on a model for given parameters,
// through the fitter's own evaluation (joints and the layout's landmark
// vertices only, offsets included), so what a caller computes is exactly what
// the fit compares against the data.
#include <cmath>
#include <limits>
#include <vector>
#include <string>

#include "capi/guard.hpp"
#include "capi/handles.hpp"
#include "capi/layout_handle.hpp"
#include "core/fit/fit_layout.hpp"
#include "core/fit/model_keypoints.hpp"
#include "mvfit/fit.h"

namespace {

void check_finite(const double* v, size_t n, const char* what) {
  for (size_t i = 0; i < n; ++i)
    if (!std::isfinite(v[i])) mvfit::fail(mvfit::Errc::nonfinite, std::string(what) + " has a NaN or Inf");
}

}  // namespace

extern "C" {

int mvfit_layout_keypoints(double* out, size_t capacity, size_t* out_count, const mvfit_layout* layout,
                           const mvfit_model* model, const double* betas, size_t num_betas, const double* pose,
                           const double* trans) {
  return mvfit::capi::guard(__func__, [&] {
    const mvfit::Layout& l = mvfit::capi::layout_of(layout);
    const size_t k = static_cast<size_t>(l.size());
    if (!out && capacity == 0) {
      MVFIT_CHECK_ARG(out_count != nullptr, "out_count must not be NULL for a count query");
      *out_count = k;
      return;
    }
    const mvfit::Model& m = mvfit::capi::model_of(model);
    MVFIT_CHECK_ARG(num_betas <= static_cast<size_t>(m.num_betas()),
                    "num_betas " + std::to_string(num_betas) + " exceeds the model's " + std::to_string(m.num_betas()));
    MVFIT_CHECK_ARG(betas != nullptr || num_betas == 0, "betas must not be NULL when num_betas > 0");
    if (betas) check_finite(betas, num_betas, "betas");
    const size_t npp = static_cast<size_t>(m.num_pose_params());
    if (pose) check_finite(pose, npp, "pose");
    if (trans) check_finite(trans, 3, "trans");
    if (out_count) *out_count = k;
    if (capacity < k)
      mvfit::fail(mvfit::Errc::bufsize, "capacity " + std::to_string(capacity) + " < " + std::to_string(k) + " keypoints");
    MVFIT_CHECK_NOT_NULL(out);
    // Quiet: a missing landmark is a NaN row here, and this runs per frame; the
    // fitter warns once when the layout is set.
    const mvfit::fit::FitLayout fl = mvfit::fit::from_layout(l, m, true);
    mvfit::fit::ModelKeypoints kp(m, fl, static_cast<int>(num_betas));
    mvfit::fit::KeypointEval ev = kp.make_eval();
    const std::vector<double> zeros(npp, 0.0);
    kp.evaluate(betas, pose ? pose : zeros.data(), trans ? trans : zeros.data(), false, ev);
    for (size_t i = 0; i < k; ++i)
      for (int c = 0; c < 3; ++c)
        out[3 * i + c] = fl.keypoints[i].attached() ? ev.points(static_cast<Eigen::Index>(i), c)
                                                    : std::numeric_limits<double>::quiet_NaN();
  });
}

}  // extern "C"
