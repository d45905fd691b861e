// The hand stage's plan for one model and layout (fitting.md, "Hands"): which
// pose values it frees (every finger joint and the wrists they hang from) and
// whether it runs at all - only when the model has finger joints and the
// layout hand keypoints that move with them. Body stages never see the hand
// keypoints, so noisy hand detections cannot pull the body.
#pragma once

#include <vector>

#include "core/fit/fit_layout.hpp"
#include "core/model/model.hpp"

namespace mvfit::fit {

struct HandStagePlan {
  bool active = false;
  std::vector<int> joints;   // freed joints (fingers and wrists), ascending
  std::vector<bool> free;    // 3J: pose value i is a variable of the hand stage
  std::vector<int> keypoints;  // the layout's hand keypoints, ascending
};

HandStagePlan plan_hand_stage(const Model& model, const FitLayout& layout);

// Mean distance (metres) between fitted and target keypoints per part (index =
// FitKeypoint::part, 0..3) over the keypoints with weight > 0; -1 where none.
void part_errors(const FitLayout& layout, const MatX3& fitted, const MatX3& target,
                 const std::vector<double>& conf, double out[4], int used[4]);

}  // namespace mvfit::fit
