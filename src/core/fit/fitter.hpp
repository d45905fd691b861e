// The fitter: runs initialization, stage 1 (bone orientations, pose only) and
// stage 2 (shape, pose, translation) on one frame of 3D keypoints, and keeps
// the state of a sequence (warm start, temporal term, shape held after N
// frames). A Fitter borrows an immutable Model (shareable between threads) and
// is used by one thread at a time.
#pragma once

#include <memory>
#include <vector>

#include "core/fit/fit_layout.hpp"
#include "core/fit/joint_limits.hpp"
#include "core/fit/options.hpp"
#include "core/fit/pose_prior.hpp"
#include "core/fit/result.hpp"
#include "core/fit/terms.hpp"

namespace mvfit::fit {

class Fitter {
 public:
  // Throws Errc::inval for invalid options. The layout defaults to the model's
  // joints until set_layout().
  explicit Fitter(const Model& model, const FitOptions& options = {});
  ~Fitter();

  const Model& model() const { return model_; }
  const FitOptions& options() const { return options_; }
  void set_options(const FitOptions& options);   // validates; keeps sequence state
  void set_layout(const FitLayout& layout);      // resets sequence state
  const FitLayout& layout() const;
  // The body prior on SMPL's 69 body-pose values (null: learned_pose_prior());
  // the fit uses prior_for_model() of it (model_prior.hpp).
  void set_pose_prior(std::shared_ptr<const PosePrior> prior);
  const PosePrior& pose_prior() const { return *prior_; }
  std::shared_ptr<const PosePrior> shared_pose_prior() const { return prior_; }
  const PosePrior& model_pose_prior() const { return *model_prior_; }
  const JointLimits& limits() const { return limits_; }
  // Replaces the joint limits (default: joint_limits_for(model)): a table of the
  // model's 3J values, or of SMPL's 24 joints (mapped by joint_limits_for). C++
  // only, for benchmarks comparing tables. The pose of a later fit is clamped
  // into them. Throws Errc::shape for a table of another size.
  void set_joint_limits(const JointLimits& limits);

  // target: K x 3 metres (rows of missing keypoints are ignored), conf: K
  // values, <= 0 means missing. K = layout size. Throws Errc::shape (K wrong),
  // nonfinite (NaN/Inf in a present keypoint or a confidence), nodata (fewer
  // than 3 usable keypoints). Solver outcomes are reported in the result; if a
  // stage failed, result.failure says why (and the sequence state is kept).
  // obs2d (optional, borrowed for the call): the 2D observations behind the
  // target, for stage 2's reprojection term (weight options().stage2.reprojection;
  // their weights are multiplied by the layout weights here).
  FitResult fit(const MatX3& target, const std::vector<double>& conf,
                const Observations2D* obs2d = nullptr);

  // Forgets the sequence (previous frame, accumulated and held shape).
  void reset();
  bool has_previous() const { return has_prev_; }
  bool shape_held() const { return shape_fixed_; }
  const std::vector<double>& held_shape() const { return fixed_betas_; }

  int num_betas() const;

 private:
  struct Solvers;
  FitResult fit_once(const MatX3& target, const std::vector<double>& conf, bool warm,
                     const Observations2D* obs2d);
  const Model& model_;
  FitOptions options_;
  std::shared_ptr<const PosePrior> prior_, model_prior_;
  JointLimits limits_;
  std::unique_ptr<Solvers> solvers_;

  bool has_prev_ = false;
  std::vector<double> prev_betas_;
  std::vector<double> prev_pose_;  // 3J
  std::vector<double> prev_expression_;
  double prev_trans_[3] = {0};
  std::vector<double> beta_sum_;
  int beta_count_ = 0;
  bool shape_fixed_ = false;
  std::vector<double> fixed_betas_;
};

}  // namespace mvfit::fit
