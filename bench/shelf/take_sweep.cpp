#include "take_sweep.hpp"

#include <cstdio>
#include <vector>

#include "evaluate.hpp"
#include "report.hpp"

namespace shelf {

std::string take_param_sweep(const ShelfData& d, const mvfit_model* model, const std::function<bool(size_t)>& learning,
                             const std::function<bool(size_t)>& held) {
  struct Cand {
    const char* name;
    int param;
    double value;
  };
  // Around each default (include/mvfit/take.h): weaker and stronger, the robust
  // scales narrower and wider, the off-by-default smoothness terms on.
  const std::vector<Cand> cands = {
      {"defaults", -1, 0},
      {"POSE_PRIOR", MVFIT_TAKE_PARAM_POSE_PRIOR, 1},
      {"POSE_PRIOR", MVFIT_TAKE_PARAM_POSE_PRIOR, 2},
      {"POSE_PRIOR", MVFIT_TAKE_PARAM_POSE_PRIOR, 10},
      {"POSE_PRIOR", MVFIT_TAKE_PARAM_POSE_PRIOR, 20},
      {"SHAPE", MVFIT_TAKE_PARAM_SHAPE, 100},
      {"SHAPE", MVFIT_TAKE_PARAM_SHAPE, 30},
      {"SHAPE", MVFIT_TAKE_PARAM_SHAPE, 10},
      {"SHAPE", MVFIT_TAKE_PARAM_SHAPE, 3},
      {"SHAPE", MVFIT_TAKE_PARAM_SHAPE, 1},
      {"SHAPE", MVFIT_TAKE_PARAM_SHAPE, 3000},
      {"SHAPE_BOUND", MVFIT_TAKE_PARAM_SHAPE_BOUND, 2},
      {"SHAPE_BOUND", MVFIT_TAKE_PARAM_SHAPE_BOUND, 5},
      {"KEYPOINT_SIGMA_MM", MVFIT_TAKE_PARAM_KEYPOINT_SIGMA_MM, 20},
      {"KEYPOINT_SIGMA_MM", MVFIT_TAKE_PARAM_KEYPOINT_SIGMA_MM, 80},
      {"KEYPOINT_SIGMA_MM", MVFIT_TAKE_PARAM_KEYPOINT_SIGMA_MM, 0},
      {"REPROJECTION", MVFIT_TAKE_PARAM_REPROJECTION, 0},
      {"REPROJECTION", MVFIT_TAKE_PARAM_REPROJECTION, 0.03},
      {"REPROJECTION", MVFIT_TAKE_PARAM_REPROJECTION, 0.3},
      {"REPROJECTION", MVFIT_TAKE_PARAM_REPROJECTION, 1},
      {"REPROJECTION_SIGMA_PX", MVFIT_TAKE_PARAM_REPROJECTION_SIGMA_PX, 4},
      {"REPROJECTION_SIGMA_PX", MVFIT_TAKE_PARAM_REPROJECTION_SIGMA_PX, 16},
      {"POSE_ACCELERATION", MVFIT_TAKE_PARAM_POSE_ACCELERATION, 1e-3},
      {"POSE_ACCELERATION", MVFIT_TAKE_PARAM_POSE_ACCELERATION, 3e-2},
      {"POSE_ACCELERATION", MVFIT_TAKE_PARAM_POSE_ACCELERATION, 1e-1},
      {"POSE_VELOCITY", MVFIT_TAKE_PARAM_POSE_VELOCITY, 1e-3},
      {"POSE_VELOCITY", MVFIT_TAKE_PARAM_POSE_VELOCITY, 1e-2},
      {"TRANS_ACCELERATION", MVFIT_TAKE_PARAM_TRANS_ACCELERATION, 1e-7},
      {"TRANS_ACCELERATION", MVFIT_TAKE_PARAM_TRANS_ACCELERATION, 1e-5},
      {"TRANS_VELOCITY", MVFIT_TAKE_PARAM_TRANS_VELOCITY, 1e-5},
  };
  const Predictor p = fit_predictor(model, d.layout.get(), "shelf", d.truth_joints);
  Table t({"take parameter", "value", "actor " + d.actors[0] + " learning frames: 13-joint mean (mm)", "PCP (%)",
           "held-out frames: 13-joint mean (mm)", "PCP (%)"});
  for (const Cand& c : cands) {
    PipelineOptions o;
    o.name = "take sweep";
    if (c.param >= 0) o.take_params.push_back({c.param, c.value});
    const ActorRun r = run_actor(d, model, 0, o);
    const ActorScore l = score(d, 0, r, p, learning), h = score(d, 0, r, p, held);
    t.row({c.name, c.param >= 0 ? fmt("%g", c.value) : "-", fmt("%.1f", l.mean13_mm()), fmt("%.1f", 100 * l.pcp()),
           fmt("%.1f", h.mean13_mm()), fmt("%.1f", 100 * h.pcp())});
  }
  return t.str();
}

}  // namespace shelf
