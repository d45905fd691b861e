// The face stage (fitting.md, "Face"): after the body, the jaw rotation (and,
// with FitOptions::fit_eyes, the eye joints) and the expression coefficients
// of an SMPL-X-like model against the layout's face keypoints, with the shape,
// the translation and the rest of the pose held. It runs only when the model has
// a jaw (or eye) joint or expression directions and the layout face keypoints
// attached to the model; the body stages then do not see the face keypoints,
// so noisy face detections cannot pull the body.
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

struct FaceStagePlan {
  bool active = false;
  std::vector<int> jaw, eyes;  // joints by role
  int num_expression = 0;      // coefficients fitted: min(options, the model's)
  std::vector<int> keypoints;  // the layout's attached face keypoints, ascending
};

FaceStagePlan plan_face_stage(const Model& model, const FitLayout& layout, int num_expression);

class FaceStage {
 public:
  FaceStage(const Model& model, const FitLayout& layout, int num_betas, int num_expression);
  bool active() const { return plan_.active; }
  const FaceStagePlan& plan() const { return plan_; }
  int num_expression() const { return plan_.num_expression; }
  // Fits the jaw (eyes) of pose (3J, updated in place when usable) and
  // expression (num_expression() values, in: the start, out: the fit) against
  // target's face rows (weights conf), betas / trans / the rest of the pose held.
  // common: stage 2's setup (prior, temporal terms). ran = false when no face
  // keypoint is present (pose and expression untouched).
  StageReport run(const StageSetup& common, const FitOptions& options, const JointLimits& limits,
                  const MatX3& target, const std::vector<double>& conf, const double* betas,
                  const double* trans, bool warm, double* pose, double* expression);
  // Writes the face keypoints' positions for (betas, pose, trans, expression)
  // into their rows of points (the layout's K x 3).
  void evaluate(const double* betas, const double* pose, const double* trans, const double* expression,
                MatX3& points);
  void reset_solver() { ipopt_.reset(); }

 private:
  FaceStagePlan plan_;
  int num_betas_ = 0;
  std::unique_ptr<ModelKeypoints> kp_;
  std::unique_ptr<StageEnergy> energy_;
  std::unique_ptr<PartEnergy> part_;
  std::unique_ptr<IpoptStage> ipopt_;
  std::vector<double> coef_;  // betas then expression
};

}  // namespace mvfit::fit
