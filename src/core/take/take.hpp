// A take: the frames of one person, fitted frame by frame, then refined
// together (docs/fitting.md, "Take refinement"): one shape for the take,
// smooth motion, robust 3D and 2D data terms, joint limits as bounds, gaps
// filled. Frames are appended as they are fitted; a window of them can be
// refined while later frames keep arriving (a tracker refining behind the live
// frame), and refined frames can be released so memory stays bounded.
#pragma once

#include <cstdint>
#include <deque>
#include <memory>
#include <vector>

#include "core/camera/camera.hpp"
#include "core/fit/face_stage.hpp"
#include "core/fit/fit_layout.hpp"
#include "core/fit/joint_limits.hpp"
#include "core/fit/model_keypoints.hpp"
#include "core/fit/pose_prior.hpp"
#include "core/fit/result.hpp"
#include "core/take/take_options.hpp"
#include "core/take/take_solver.hpp"

namespace mvfit::take {

class Take {
 public:
  // The model (shared, immutable) and prior are kept alive by the take. prior:
  // on SMPL's 69 body-pose values; the take uses fit::prior_for_model() of it.
  // cameras: the rig the 2D observations come from (may be empty: no 2D term).
  Take(std::shared_ptr<const Model> model, const fit::FitLayout& layout,
       std::shared_ptr<const fit::PosePrior> prior, std::vector<Camera> cameras,
       const TakeOptions& options, int num_betas);
  ~Take();

  const TakeOptions& options() const { return options_; }
  // New weights and limits for later refinements (the frames and shape stay).
  void set_options(const TakeOptions& options);

  // Appends a frame. fit: its per-frame result (targets, weights, parameters),
  // or null for a frame that could not be fitted (a gap: its pose is filled
  // from its neighbours and refined by the smoothness terms). kp2d: [view]
  // [keypoint][u, v, confidence] for the take's cameras, or null; when
  // fit->view_mask is set only the views the triangulation kept are used, and
  // the observations are weighted as the fit weighted its keypoints (layout
  // weight x confidence, or x 1 without confidence weighting).
  // Throws Errc::shape (a fit of another layout or shape size), nonfinite.
  void add_frame(const fit::FitResult* fit, const double* kp2d, bool use_confidence);

  size_t first_frame() const { return offset_; }  // index of the oldest frame held
  size_t end_frame() const { return offset_ + frames_.size(); }
  size_t num_frames() const { return end_frame(); }  // frames ever added

  // Refines frames [first, last) (absolute indices, all still held); frames
  // around them are fixed context. The take's one shape is refined with them
  // unless it is held (options.refine_shape false, or hold_shape()). Throws
  // Errc::inval (a range outside the held frames), nodata (no frame in the
  // range has data and the shape was never estimated).
  RefineReport refine(size_t first, size_t last);
  // From now on the shape stays as it is (a live take: estimate it on the
  // first window, then hold it).
  void hold_shape() { shape_held_ = true; }
  bool shape_held() const { return shape_held_ || !options_.refine_shape; }
  // The take's shape: the first num_betas shared values.
  std::vector<double> betas() const { return {shared_.begin(), shared_.begin() + nb_}; }
  // Per layout keypoint, ModelKeypoints::source_offset with the learned values
  // (K x 3, metres; NaN rows for keypoints without an offset).
  MatX3 keypoint_offsets() const;

  // The current estimate of frame i as a fit result: the take's parameters, the
  // keypoints and their error against the frame's own targets, the per-frame
  // fit's diagnostics. A gap frame's result has failure set ("no data: filled
  // from its neighbours") and keypoints_used 0. Errc::inval if i is not held.
  fit::FitResult result(size_t i);
  bool has_data(size_t i) const;

  // Drops frames before `before` (their results can no longer be read); the
  // last two stay as context for the smoothness terms of later windows.
  void release(size_t before);

 private:
  struct Frame {
    TakeFrame tf;
    fit::FitResult fit;  // the per-frame result (diagnostics; parameters replaced on output)
    bool fitted = false;
  };
  Frame& at(size_t i);
  const Frame& at(size_t i) const;
  // Scales each observation's weight in work_ by the Cauchy loss's rho' at its
  // residual for the current estimate (one round of reweighting).
  // TakeOptions::keypoints_with_2d on the work frames' 3D weights.
  void balance_terms();
  void reweight();
  void make_problem();

  std::shared_ptr<const Model> model_;
  fit::FitLayout layout_;
  std::shared_ptr<const fit::PosePrior> prior_;  // the model's (prior_for_model)
  fit::JointLimits limits_;
  std::vector<Camera> cameras_;
  TakeOptions options_;
  int nb_;
  std::deque<Frame> frames_;
  std::vector<TakeFrame> work_;  // the window being refined (contiguous for TakeProblem)
  size_t offset_ = 0;            // frames released before frames_.front()
  std::vector<double> shared_;   // the shape, then the offset changes (kp_->num_betas() values)
  bool shape_estimated_ = false; // the shape came from a refinement (or was held)
  bool shape_held_ = false;
  std::unique_ptr<TakeProblem> problem_;
  std::unique_ptr<SpdFactor> chol_;  // options_.factor's, else block-banded
  RefineWorkspace workspace_;
  std::unique_ptr<fit::ModelKeypoints> kp_;
  // Frames whose per-frame fit ran the face stage keep its jaw, eyes and
  // expression: their face keypoints stay out of the refinement (which has no
  // expression), and the results' face points are evaluated with it.
  std::unique_ptr<fit::FaceStage> face_eval_;  // made with the first such frame (its plan: the jaw, eyes)
};

}  // namespace mvfit::take
