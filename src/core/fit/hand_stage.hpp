// The hand stage's plan for one model and layout (fitting.md, "Hands"): which
// pose values it frees (every finger joint and the wrists they hang from) and
// whether it runs at all - only when the model has finger joints and the
// layout hand keypoints that move with them. Body stages never see the hand
// keypoints, so noisy hand detections cannot pull the body.
#pragma once

#include <memory>
#include <vector>

#include "core/fit/fit_layout.hpp"
#include "core/fit/ipopt_stage.hpp"
#include "core/fit/joint_limits.hpp"
#include "core/fit/model_keypoints.hpp"
#include "core/fit/part_energy.hpp"
#include "core/model/model.hpp"

namespace mvfit::fit {

struct HandStagePlan {
  bool active = false;
  std::vector<int> joints;   // freed joints (fingers and wrists), ascending
  std::vector<bool> free;    // 3J: pose value i is a variable of the hand stage
  std::vector<int> keypoints;  // the layout's hand keypoints, ascending
};

HandStagePlan plan_hand_stage(const Model& model, const FitLayout& layout);

// The stage itself, for one model and layout. It evaluates only the hand
// keypoints (a third of a whole-body layout's), with their own keypoints and
// energy. Used by one thread at a time (the Fitter's).
class HandStage {
 public:
  HandStage(const Model& model, const FitLayout& layout, int num_betas);
  bool active() const { return plan_.active; }
  const HandStagePlan& plan() const { return plan_; }
  // Fits the fingers and wrists of pose (3J, updated in place when usable)
  // against target's hand rows (weights conf, the layout's K), shape, translation
  // and the rest of the pose held. common: stage 2's setup (prior, temporal
  // terms). A report with ran = false when no hand keypoint is present.
  StageReport run(const StageSetup& common, const FitOptions& options, const JointLimits& limits,
                  const MatX3& target, const std::vector<double>& conf, const double* betas,
                  const double* trans, bool warm, double* pose);
  void reset_solver() { ipopt_.reset(); }  // the options changed

 private:
  HandStagePlan plan_;
  std::unique_ptr<ModelKeypoints> kp_;
  std::unique_ptr<StageEnergy> energy_;
  std::unique_ptr<PartEnergy> part_;
  std::unique_ptr<IpoptStage> ipopt_;
  std::vector<int> free_;  // plan_.free as indices
};

// Mean distance (metres) between fitted and target keypoints per part (index =
// FitKeypoint::part, 0..3) over the keypoints with weight > 0; -1 where none.
void part_errors(const FitLayout& layout, const MatX3& fitted, const MatX3& target,
                 const std::vector<double>& conf, double out[4], int used[4]);

}  // namespace mvfit::fit
