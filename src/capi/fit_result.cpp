// C API of fit results (include/mvfit/fit.h): parameters, EasyMocap
// conversion, diagnostics, keypoints, joints and vertices on request.
#include <cmath>
#include <cstring>
#include <limits>
#include <string>

#include "capi/fit_handles.hpp"
#include "capi/guard.hpp"
#include "capi/handles.hpp"
#include "capi/offsets_handles.hpp"
#include "core/fit/easymocap.hpp"
#include "core/model/kinematics.hpp"
#include "mvfit/fit.h"

namespace {

using mvfit::Errc;
using mvfit::fail;

const mvfit::fit::FitResult& result_of(const mvfit_fit_result* r) {
  if (!r) fail(Errc::inval, "result must not be NULL");
  return r->r;
}

void need(size_t capacity, size_t needed, const char* what) {
  if (capacity < needed)
    fail(Errc::bufsize, std::string(what) + ": capacity " + std::to_string(capacity) +
                            " is smaller than the " + std::to_string(needed) + " values needed");
}

void fill_stage(const mvfit::fit::StageReport& s, mvfit_fit_stage_info& o) {
  o.ran = s.ran ? 1 : 0;
  o.status = s.status;
  o.iterations = s.iterations;
  o.presolve_iterations = s.presolve_iterations;
  o.seconds = s.seconds;
  o.objective = s.objective;
  o.terms = {s.terms.prior, s.terms.bone, s.terms.shape, s.terms.keypoints, s.terms.temporal};
  o.status_name = s.ran ? s.status_name.c_str() : "Not_Run";
}

// The fixed-size pose outputs of the 0.x functions hold SMPL's 72 values: a
// model of another skeleton needs mvfit_fit_result_pose's sized buffer. (The
// guard names the calling function.)
void check_smpl_pose_buffer(const mvfit::fit::FitResult& r) {
  if (r.pose.size() != 72)
    fail(Errc::bufsize, "the model's pose has " + std::to_string(r.pose.size()) +
                            " values, more than the 72 this function writes; use mvfit_fit_result_pose");
}

}  // namespace

extern "C" {

void mvfit_fit_result_free(mvfit_fit_result* result) { delete result; }

int mvfit_fit_result_params(const mvfit_fit_result* result, double* betas, size_t betas_capacity,
                            size_t* out_num_betas, double pose[72], double trans[3]) {
  return mvfit::capi::guard(__func__, [&] {
    const mvfit::fit::FitResult& r = result_of(result);
    const size_t nb = r.betas.size();
    if (betas) need(betas_capacity, nb, "betas");
    if (pose) check_smpl_pose_buffer(r);
    if (betas) std::copy(r.betas.begin(), r.betas.end(), betas);
    if (out_num_betas) *out_num_betas = nb;
    if (pose) std::copy(r.pose.begin(), r.pose.end(), pose);
    if (trans) std::memcpy(trans, r.trans, sizeof r.trans);
  });
}

int mvfit_fit_result_pose(double* out, size_t capacity, size_t* out_count, const mvfit_fit_result* result) {
  return mvfit::capi::guard(__func__, [&] {
    const mvfit::fit::FitResult& r = result_of(result);
    const size_t nj = r.pose.size() / 3;
    if (!mvfit::capi::rows_wanted(out, capacity, out_count, nj, __func__)) return;
    std::copy(r.pose.begin(), r.pose.end(), out);
  });
}

int mvfit_fit_result_expression(double* out, size_t capacity, size_t* out_count,
                                const mvfit_fit_result* result) {
  return mvfit::capi::guard(__func__, [&] {
    const mvfit::fit::FitResult& r = result_of(result);
    if (!mvfit::capi::rows_wanted(out, capacity, out_count, r.expression.size(), __func__)) return;
    std::copy(r.expression.begin(), r.expression.end(), out);
  });
}

int mvfit_fit_result_easymocap(const mvfit_fit_result* result, double rh[3], double th[3],
                               double poses[72]) {
  return mvfit::capi::guard(__func__, [&] {
    const mvfit::fit::FitResult& r = result_of(result);
    if (poses) check_smpl_pose_buffer(r);
    double a[3], b[3];
    mvfit::fit::to_easymocap(*result->model, r.betas.data(), static_cast<int>(r.betas.size()), r.pose.data(),
                             r.trans, a, b, r.expression.data(), static_cast<int>(r.expression.size()));
    if (rh) std::memcpy(rh, a, sizeof a);
    if (th) std::memcpy(th, b, sizeof b);
    if (poses) {
      std::copy(r.pose.begin(), r.pose.end(), poses);
      poses[0] = poses[1] = poses[2] = 0.0;
    }
  });
}

int mvfit_params_to_easymocap(double rh[3], double th[3], const mvfit_model* model,
                              const double* betas, size_t num_betas, const double* pose,
                              const double trans[3]) {
  return mvfit::capi::guard(__func__, [&] {
    MVFIT_CHECK_NOT_NULL(rh);
    MVFIT_CHECK_NOT_NULL(th);
    MVFIT_CHECK_NOT_NULL(pose);
    MVFIT_CHECK_NOT_NULL(trans);
    const mvfit::Model& m = mvfit::capi::model_of(model);
    if (num_betas > 0 && !betas) fail(Errc::inval, "betas must not be NULL when num_betas > 0");
    if (num_betas > static_cast<size_t>(m.num_betas()))
      fail(Errc::inval, "num_betas exceeds the model's " + std::to_string(m.num_betas()));
    mvfit::capi::require_finite(betas, num_betas, "betas");
    mvfit::capi::require_finite(pose, static_cast<size_t>(m.num_pose_params()), "pose");
    mvfit::capi::require_finite(trans, 3, "trans");
    mvfit::fit::to_easymocap(m, betas, static_cast<int>(num_betas), pose, trans, rh, th);
  });
}

int mvfit_fit_result_summary(mvfit_fit_summary* out, const mvfit_fit_result* result) {
  return mvfit::capi::guard(__func__, [&] {
    MVFIT_CHECK_NOT_NULL(out);
    const mvfit::fit::FitResult& r = result_of(result);
    std::memset(out, 0, sizeof *out);
    out->mpjpe = r.mpjpe;
    out->keypoints_used = r.keypoints_used;
    out->num_betas = static_cast<int32_t>(r.betas.size());
    out->warm = r.warm;
    out->shape_held = r.shape_fixed;
    out->triangulation_seconds = r.triangulation_seconds;
    out->total_seconds = r.total_seconds;
    for (int s = 0; s < 2; ++s) fill_stage(r.stage[s], out->stage[s]);
  });
}

int mvfit_fit_result_keypoints(const mvfit_fit_result* result, double* out, size_t capacity,
                               size_t* out_count) {
  return mvfit::capi::guard(__func__, [&] {
    const mvfit::fit::FitResult& r = result_of(result);
    const size_t k = static_cast<size_t>(r.keypoints.rows());
    if (out_count) *out_count = k;
    if (!out) return;
    need(capacity, 3 * k, "keypoints");
    for (size_t i = 0; i < k; ++i)
      for (int c = 0; c < 3; ++c)
        out[3 * i + c] = r.keypoints(static_cast<int>(i), c);
  });
}

int mvfit_fit_result_targets(const mvfit_fit_result* result, double* points, double* confidences,
                             size_t capacity, size_t* out_count) {
  return mvfit::capi::guard(__func__, [&] {
    const mvfit::fit::FitResult& r = result_of(result);
    const size_t k = r.target_conf.size();
    if (out_count) *out_count = k;
    if (points || confidences) need(capacity, k, "targets (keypoints)");
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (size_t i = 0; i < k; ++i) {
      const bool present = r.target_conf[i] > 0.0;
      if (points)
        for (int c = 0; c < 3; ++c) points[3 * i + c] = present ? r.target(static_cast<int>(i), c) : nan;
      if (confidences) confidences[i] = r.target_conf[i];
    }
  });
}

int mvfit_fit_result_joints(const mvfit_fit_result* result, double* out, size_t capacity) {
  return mvfit::capi::guard(__func__, [&] {
    const mvfit::fit::FitResult& r = result_of(result);
    MVFIT_CHECK_NOT_NULL(out);
    need(capacity, static_cast<size_t>(3 * result->model->num_joints()), "joints");
    mvfit::forward(*result->model, r.betas.data(), static_cast<int>(r.betas.size()), r.pose.data(), r.trans,
                   nullptr, out, r.expression.data(), static_cast<int>(r.expression.size()));
  });
}

int mvfit_fit_result_vertices(const mvfit_fit_result* result, double* out, size_t capacity,
                              size_t* out_count) {
  return mvfit::capi::guard(__func__, [&] {
    const mvfit::fit::FitResult& r = result_of(result);
    const size_t n = static_cast<size_t>(result->model->num_vertices());
    if (out_count) *out_count = n;
    if (!out) return;
    need(capacity, 3 * n, "vertices");
    mvfit::forward(*result->model, r.betas.data(), static_cast<int>(r.betas.size()), r.pose.data(), r.trans,
                   out, nullptr, r.expression.data(), static_cast<int>(r.expression.size()));
  });
}

}  // extern "C"
