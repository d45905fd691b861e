// The objective of one stage as a function of the stage's variable vector x:
// f, gradient and Hessian (Gauss-Newton J^T J of the least-squares terms plus
// the pose prior's exact Hessian), with a cache so that Ipopt's eval_f /
// eval_grad_f / eval_h at the same x evaluate the kinematics once.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "core/fit/options.hpp"
#include "core/fit/pose_prior.hpp"
#include "core/fit/result.hpp"
#include "core/fit/terms.hpp"

namespace mvfit::fit {

enum class StageKind { bones = 1, keypoints = 2 };

// What a stage fits against and what it holds fixed. Pointers are borrowed for
// the duration of the solve.
struct StageSetup {
  StageKind kind = StageKind::keypoints;
  StageVars vars;
  StageWeights weights;
  const std::vector<Bone>* bones = nullptr;          // stage 1
  const MatX3* target = nullptr;                     // stage 2: K x 3
  const std::vector<double>* conf = nullptr;         // stage 2: K
  const Observations2D* obs2d = nullptr;             // stage 2: reprojection term (null: off)
  double reprojection_sigma_px = 0.0;
  double keypoint_sigma_mm = 0.0;                    // stage 2: Cauchy scale of the 3D term (0: squares)
  const PosePrior* prior = nullptr;     // over pose[3:] (dim() = 3 (J - 1)): prior_for_model()
  const double* fixed_betas = nullptr;   // used when vars.betas < 0 (num_betas values)
  const double* fixed_trans = nullptr;   // used when vars.trans < 0 (3 values)
  const double* prev_pose = nullptr;     // temporal term (null: off)
  const double* prev_trans = nullptr;
  double temporal_pose = 0.0, temporal_trans = 0.0;
  int shape_prior_first = 0;  // the shape term covers coefficients from this one on (face stage: the expression)
  double gn_damping = 0.0;  // scale of the omitted-curvature bound added to H (0: pure GN, as FitOptions)
};

class StageEnergy {
 public:
  explicit StageEnergy(ModelKeypoints& keypoints);
  void setup(const StageSetup& s);
  const StageSetup& current() const { return s_; }
  int n() const { return s_.vars.n; }

  double value(const double* x);
  void gradient(const double* x, double* g);
  // Full symmetric n x n Hessian (row-major) into h.
  void hessian(const double* x, double* h);
  // Only its lower triangle (h[i * n + j], j <= i; the rest is left as it was):
  // all the solvers read, and no n x n mirror and zeroing per call.
  void hessian_lower(const double* x, double* h);
  // The least-squares residuals at x (and their Jacobian if with_jac): for tests.
  const Residuals& residuals(const double* x, bool with_jac) {
    compute(x, with_jac);
    return res_;
  }
  // Each term's value at x.
  TermValues terms(const double* x);
  // Unpacks x into (betas, pose, trans) using the fixed values where needed.
  void unpack(const double* x, double* betas, double* pose, double* trans) const;

 private:
  void compute(const double* x, bool with_jac);
  bool prior_is_diagonal() const { return s_.prior && s_.prior->hessian_is_diagonal(); }
  const double* prior_constant_hessian() const { return s_.prior ? s_.prior->constant_hessian() : nullptr; }
  ModelKeypoints& kp_;
  StageSetup s_;
  KeypointEval eval_;
  Residuals res_;
  Eigen::VectorXd x_;
  bool have_value_ = false, have_jac_ = false;
  TermValues terms_;
  double f_ = 0.0;
  std::vector<double> betas_;
  std::vector<double> pose_;  // 3J
  double trans_[3];
  Eigen::VectorXd prior_grad_;  // the prior's dim(): 3 (J - 1)
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> prior_hess_;
  std::vector<int> nz_;        // hessian(): a row block's nonzero columns
  std::vector<double> zeros_;  // hessian(): stands in for the rows past the last
};

}  // namespace mvfit::fit
