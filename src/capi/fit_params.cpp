#include "capi/fit_params.hpp"

#include <cmath>
#include <string>

#include "core/common/error.hpp"
#include "mvfit/fit.h"

namespace mvfit::capi {
namespace {

const ParamInfo kParams[] = {
    {MVFIT_PARAM_STAGE1_POSE_PRIOR, 0, 1e9, false},
    {MVFIT_PARAM_STAGE1_BONE, 0, 1e9, false},
    {MVFIT_PARAM_STAGE2_POSE_PRIOR, 0, 1e9, false},
    {MVFIT_PARAM_STAGE2_SHAPE, 0, 1e9, false},
    {MVFIT_PARAM_STAGE2_KEYPOINTS, 1e-12, 1e9, false},
    {MVFIT_PARAM_TEMPORAL_POSE, 0, 1e9, false},
    {MVFIT_PARAM_TEMPORAL_TRANS, 0, 1e9, false},
    {MVFIT_PARAM_SHAPE_BOUND, 0, 10, false},
    {MVFIT_PARAM_TOL, 1e-14, 1, false},
    {MVFIT_PARAM_ACCEPTABLE_TOL, 1e-14, 1e3, false},
    {MVFIT_PARAM_ACCEPTABLE_ITER, 0, 1000, true},
    {MVFIT_PARAM_MAX_ITER_STAGE1, 0, 100000, true},
    {MVFIT_PARAM_MAX_ITER_STAGE2, 0, 100000, true},
    {MVFIT_PARAM_MAX_CPU_TIME, 1e-3, 1e6, false},
    {MVFIT_PARAM_MIN_CONFIDENCE, 0, 1, false},
    {MVFIT_PARAM_ROBUST_THRESHOLD_PX, 1e-3, 1e6, false},
    {MVFIT_PARAM_USE_BOC, 0, 1, true},
    {MVFIT_PARAM_USE_CONFIDENCE, 0, 1, true},
    {MVFIT_PARAM_ROBUST_TRIANGULATION, 0, 1, true},
    {MVFIT_PARAM_WARM_START, 0, 1, true},
    {MVFIT_PARAM_BOC_WHEN_WARM, 0, 1, true},
    {MVFIT_PARAM_SHAPE_FRAMES, 0, 1e6, true},
    {MVFIT_PARAM_LIMITED_MEMORY, 0, 1, true},
    {MVFIT_PARAM_PRINT_LEVEL, 0, 12, true},
    {MVFIT_PARAM_ACCEPTABLE_OBJ_CHANGE, 1e-14, 1e20, false},
    {MVFIT_PARAM_WARM_MULTIPLIERS, 0, 1, true},
    {MVFIT_PARAM_WARM_MU_INIT, 1e-12, 1, false},
    {MVFIT_PARAM_PRESOLVE_ITER, 0, 1000, true},
    {MVFIT_PARAM_PRESOLVE_TOL, 1e-14, 1, false},
    {MVFIT_PARAM_STAGE2_REPROJECTION, 0, 1e9, false},
    {MVFIT_PARAM_REPROJECTION_SIGMA_PX, 0, 1e4, false},
    {MVFIT_PARAM_FACE, 0, 1, true},
    {MVFIT_PARAM_FACE_EXPRESSIONS, 0, 100, true},
    {MVFIT_PARAM_FACE_EXPRESSION_PRIOR, 0, 1e9, false},
    {MVFIT_PARAM_FACE_EYES, 0, 1, true},
    {MVFIT_PARAM_EXP_REUSE_SOLVER, 0, 1, true},
    {MVFIT_PARAM_EXP_DENSE_SOLVER, 0, 1, true},
    {MVFIT_PARAM_EXP_PRESOLVE_CERTIFY, 0, 1, true},
};

}  // namespace

const ParamInfo* find_param(int id) {
  for (const ParamInfo& p : kParams)
    if (p.id == id) return &p;
  return nullptr;
}

double get_param(const fit::FitOptions& o, int id) {
  switch (id) {
    case MVFIT_PARAM_STAGE1_POSE_PRIOR: return o.stage1.pose_prior;
    case MVFIT_PARAM_STAGE1_BONE: return o.stage1.bone;
    case MVFIT_PARAM_STAGE2_POSE_PRIOR: return o.stage2.pose_prior;
    case MVFIT_PARAM_STAGE2_SHAPE: return o.stage2.shape;
    case MVFIT_PARAM_STAGE2_KEYPOINTS: return o.stage2.keypoints;
    case MVFIT_PARAM_TEMPORAL_POSE: return o.temporal_pose;
    case MVFIT_PARAM_TEMPORAL_TRANS: return o.temporal_trans;
    case MVFIT_PARAM_SHAPE_BOUND: return o.shape_bound;
    case MVFIT_PARAM_TOL: return o.tol;
    case MVFIT_PARAM_ACCEPTABLE_TOL: return o.acceptable_tol;
    case MVFIT_PARAM_ACCEPTABLE_ITER: return o.acceptable_iter;
    case MVFIT_PARAM_MAX_ITER_STAGE1: return o.max_iter_stage1;
    case MVFIT_PARAM_MAX_ITER_STAGE2: return o.max_iter_stage2;
    case MVFIT_PARAM_MAX_CPU_TIME: return o.max_cpu_time;
    case MVFIT_PARAM_MIN_CONFIDENCE: return o.min_confidence;
    case MVFIT_PARAM_ROBUST_THRESHOLD_PX: return o.robust_threshold_px;
    case MVFIT_PARAM_USE_BOC: return o.use_boc;
    case MVFIT_PARAM_USE_CONFIDENCE: return o.use_confidence;
    case MVFIT_PARAM_ROBUST_TRIANGULATION: return o.robust_triangulation;
    case MVFIT_PARAM_WARM_START: return o.warm_start;
    case MVFIT_PARAM_BOC_WHEN_WARM: return o.boc_when_warm;
    case MVFIT_PARAM_SHAPE_FRAMES: return o.shape_frames;
    case MVFIT_PARAM_LIMITED_MEMORY: return o.limited_memory;
    case MVFIT_PARAM_PRINT_LEVEL: return o.print_level;
    case MVFIT_PARAM_ACCEPTABLE_OBJ_CHANGE: return o.acceptable_obj_change;
    case MVFIT_PARAM_WARM_MULTIPLIERS: return o.warm_multipliers;
    case MVFIT_PARAM_WARM_MU_INIT: return o.warm_mu_init;
    case MVFIT_PARAM_PRESOLVE_ITER: return o.presolve_iter;
    case MVFIT_PARAM_PRESOLVE_TOL: return o.presolve_tol;
    case MVFIT_PARAM_STAGE2_REPROJECTION: return o.stage2.reprojection;
    case MVFIT_PARAM_REPROJECTION_SIGMA_PX: return o.reprojection_sigma_px;
    case MVFIT_PARAM_FACE: return o.fit_face;
    case MVFIT_PARAM_FACE_EXPRESSIONS: return o.num_expression;
    case MVFIT_PARAM_FACE_EXPRESSION_PRIOR: return o.expression_prior;
    case MVFIT_PARAM_FACE_EYES: return o.fit_eyes;
    case MVFIT_PARAM_EXP_REUSE_SOLVER: return o.reuse_solver;
    case MVFIT_PARAM_EXP_PRESOLVE_CERTIFY: return o.presolve_certify;
    case MVFIT_PARAM_EXP_DENSE_SOLVER: return o.dense_solver;
    default: fail(Errc::inval, "unknown fit parameter " + std::to_string(id));
  }
}

void set_param(fit::FitOptions& o, int id, double v) {
  const ParamInfo* p = find_param(id);
  if (!p) fail(Errc::inval, "unknown fit parameter " + std::to_string(id));
  if (std::isnan(v) || v < p->lower || v > p->upper)
    fail(Errc::inval, "fit parameter " + std::to_string(id) + ": value " + std::to_string(v) +
                          " outside [" + std::to_string(p->lower) + ", " + std::to_string(p->upper) + "]");
  if (p->integral && v != std::floor(v))
    fail(Errc::inval, "fit parameter " + std::to_string(id) + " takes integer values");
  const int i = static_cast<int>(v);
  switch (id) {
    case MVFIT_PARAM_STAGE1_POSE_PRIOR: o.stage1.pose_prior = v; break;
    case MVFIT_PARAM_STAGE1_BONE: o.stage1.bone = v; break;
    case MVFIT_PARAM_STAGE2_POSE_PRIOR: o.stage2.pose_prior = v; break;
    case MVFIT_PARAM_STAGE2_SHAPE: o.stage2.shape = v; break;
    case MVFIT_PARAM_STAGE2_KEYPOINTS: o.stage2.keypoints = v; break;
    case MVFIT_PARAM_TEMPORAL_POSE: o.temporal_pose = v; break;
    case MVFIT_PARAM_TEMPORAL_TRANS: o.temporal_trans = v; break;
    case MVFIT_PARAM_SHAPE_BOUND: o.shape_bound = v; break;
    case MVFIT_PARAM_TOL: o.tol = v; break;
    case MVFIT_PARAM_ACCEPTABLE_TOL: o.acceptable_tol = v; break;
    case MVFIT_PARAM_ACCEPTABLE_ITER: o.acceptable_iter = i; break;
    case MVFIT_PARAM_MAX_ITER_STAGE1: o.max_iter_stage1 = i; break;
    case MVFIT_PARAM_MAX_ITER_STAGE2: o.max_iter_stage2 = i; break;
    case MVFIT_PARAM_MAX_CPU_TIME: o.max_cpu_time = v; break;
    case MVFIT_PARAM_MIN_CONFIDENCE: o.min_confidence = v; break;
    case MVFIT_PARAM_ROBUST_THRESHOLD_PX: o.robust_threshold_px = v; break;
    case MVFIT_PARAM_USE_BOC: o.use_boc = i != 0; break;
    case MVFIT_PARAM_USE_CONFIDENCE: o.use_confidence = i != 0; break;
    case MVFIT_PARAM_ROBUST_TRIANGULATION: o.robust_triangulation = i != 0; break;
    case MVFIT_PARAM_WARM_START: o.warm_start = i != 0; break;
    case MVFIT_PARAM_BOC_WHEN_WARM: o.boc_when_warm = i != 0; break;
    case MVFIT_PARAM_SHAPE_FRAMES: o.shape_frames = i; break;
    case MVFIT_PARAM_LIMITED_MEMORY: o.limited_memory = i != 0; break;
    case MVFIT_PARAM_PRINT_LEVEL: o.print_level = i; break;
    case MVFIT_PARAM_ACCEPTABLE_OBJ_CHANGE: o.acceptable_obj_change = v; break;
    case MVFIT_PARAM_WARM_MULTIPLIERS: o.warm_multipliers = i != 0; break;
    case MVFIT_PARAM_WARM_MU_INIT: o.warm_mu_init = v; break;
    case MVFIT_PARAM_PRESOLVE_ITER: o.presolve_iter = i; break;
    case MVFIT_PARAM_PRESOLVE_TOL: o.presolve_tol = v; break;
    case MVFIT_PARAM_STAGE2_REPROJECTION: o.stage2.reprojection = v; break;
    case MVFIT_PARAM_REPROJECTION_SIGMA_PX: o.reprojection_sigma_px = v; break;
    case MVFIT_PARAM_FACE: o.fit_face = i != 0; break;
    case MVFIT_PARAM_FACE_EXPRESSIONS: o.num_expression = i; break;
    case MVFIT_PARAM_FACE_EXPRESSION_PRIOR: o.expression_prior = v; break;
    case MVFIT_PARAM_FACE_EYES: o.fit_eyes = i != 0; break;
    case MVFIT_PARAM_EXP_REUSE_SOLVER: o.reuse_solver = i != 0; break;
    case MVFIT_PARAM_EXP_PRESOLVE_CERTIFY: o.presolve_certify = i != 0; break;
    case MVFIT_PARAM_EXP_DENSE_SOLVER: o.dense_solver = i != 0; break;
    default: fail(Errc::inval, "unknown fit parameter " + std::to_string(id));
  }
}

}  // namespace mvfit::capi
