// The whole-take least-squares problem (docs/fitting.md, "Take refinement").
//
// Variables: per frame the pose (3J) and translation (3), and one shape for
// the take (num_betas, then with learn_offsets 3 values per keypoint-offset
// group: fit::ModelKeypoints' free offsets), ordered frame by frame with the
// shape last. Energy:
// each frame's stage-2 terms (pose prior, robust 3D keypoints, robust 2D
// reprojection through the cameras) evaluated by fit::StageEnergy, the shape
// prior once per frame with data, and smoothness terms (velocity and
// acceleration of every pose and translation value) that couple each frame to
// its neighbours. The Gauss-Newton Hessian is therefore block-banded with the
// shape's dense rows at the end; it is assembled straight into a fixed
// compressed-column pattern, so CHOLMOD analyses it once per window.
//
// Frames are evaluated in parallel: each thread has its own kinematics
// workspace over the shared, immutable model.
#pragma once

#include <memory>
#include <vector>

#include "core/camera/camera.hpp"
#include "core/fit/fit_layout.hpp"
#include "core/fit/joint_limits.hpp"
#include "core/fit/pose_prior.hpp"
#include "core/fit/terms.hpp"
#include "core/model/model.hpp"
#include "core/take/spd_factor.hpp"
#include "core/take/take_options.hpp"

namespace mvfit::take {

// One frame of a take.
struct TakeFrame {
  bool has_data = false;       // false: a gap, filled by the smoothness terms
  MatX3 target;                // K x 3 triangulated keypoints (metres)
  std::vector<double> conf;    // K: weight of each (confidence x layout weight; 0 = missing)
  fit::Observations2D obs;     // 2D observations (weights likewise); no cameras: none
  std::vector<double> pose;    // 3J: the current estimate (initially the per-frame fit)
  double trans[3] = {0};
  bool cut_before = false;     // a new shot starts here: no smoothness term reaches back past it
};

// Values of the energy's parts, as in the objective.
struct TakeTerms {
  double prior = 0, keypoints = 0, reprojection = 0, shape = 0, smoothness = 0;
  double total() const { return prior + keypoints + reprojection + shape + smoothness; }
};

class TakeProblem {
 public:
  // model, layout and prior must outlive the problem; prior is over the model's
  // pose[3:] (fit::prior_for_model).
  TakeProblem(const Model& model, const fit::FitLayout& layout, const fit::PosePrior& prior,
              const TakeOptions& options, int num_betas);
  ~TakeProblem();
  TakeProblem(const TakeProblem&) = delete;
  TakeProblem& operator=(const TakeProblem&) = delete;

  // Frames [first, last) of `frames` become the variables; up to two frames on
  // either side are fixed context for the smoothness terms. The shape is a
  // variable (free_shape) or held at `betas`; either way `betas` (num_betas
  // values) is the starting point. `frames` is borrowed until the next setup.
  // The pattern is rebuilt (and must be re-analysed) only when the window size
  // or the shape mode changes.
  void setup(std::vector<TakeFrame>& frames, int first, int last, bool free_shape,
             const std::vector<double>& betas);
  bool pattern_changed() const { return pattern_changed_; }

  int n() const { return n_; }
  int num_frames() const { return last_ - first_; }
  const SparsePattern& pattern() const { return pattern_; }
  void initial_point(std::vector<double>& x) const;
  void bounds(std::vector<double>& lower, std::vector<double>& upper) const;

  double value(const double* x);
  // The objective (returned), its gradient (n) and the Gauss-Newton Hessian
  // (plus the prior's exact one) as values in pattern() order.
  double derivatives(const double* x, double* grad, double* hessian_values);
  TakeTerms terms(const double* x);
  // Writes x back: poses and translations into the frames, the shape into betas().
  void store(const double* x);
  // The shared values: num_betas shape coefficients, then the offset changes.
  const std::vector<double>& betas() const { return betas_; }
  int num_shared() const { return nb_; }
  int num_shape_betas() const { return nshape_; }

 private:
  struct Worker;
  struct LocalEntry {
    int h;     // index into the frame's dense n_loc x n_loc Hessian (row-major)
    int col;   // local column (< 3J + 3)
    int rank;  // position among its column's rows of that kind
  };
  void build_pattern();
  void run_frames(const double* x, bool derivs, double* grad, double* hvals, TakeTerms* terms);
  // Frame v's part of the smoothness terms (take_smoothness.cpp); thread-safe
  // across frames: writes only frame v's gradient and Hessian columns.
  double smooth_frame(int v, const double* x, double* grad, double* hvals) const;
  int n_loc() const { return fv_ + (free_shape_ ? nb_ : 0); }

  const Model& model_;
  fit::FitLayout layout_;
  const fit::PosePrior& prior_;
  TakeOptions o_;
  int nb_;      // shared values: shape coefficients and offset changes
  int nshape_;  // ... of which shape coefficients
  int np_;   // pose values per frame (3J)
  int fv_;   // variables per frame: pose and translation
  fit::JointLimits limits_;
  std::vector<std::unique_ptr<Worker>> workers_;

  std::vector<TakeFrame>* frames_ = nullptr;
  int first_ = 0, last_ = 0;
  bool free_shape_ = true;
  std::vector<double> betas_;
  int n_ = 0;
  int data_frames_ = 0;
  int band_ = 0;  // frames coupled by the smoothness terms (1 or 2), 0 for none
  bool pattern_changed_ = true;
  int built_frames_ = -1, built_nb_ = -1, built_band_ = -1;

  SparsePattern pattern_;
  std::vector<LocalEntry> ff_, bf_;   // frame x frame and shape x frame entries
  std::vector<int> ff_count_;         // per local column: its frame-block rows
  std::vector<int> bb_;               // shape x shape entries: h index
  std::vector<int> bb_slot_;          // ... and position in the shape columns
};

}  // namespace mvfit::take
