// Pose priors E_theta on the 69 body-pose values (theta[3:72], SMPL layout).
// Both priors are negative log-likelihoods (natural log), so lambda_theta means
// the same thing whichever is used (docs/fitting.md, "Priors").
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace mvfit::fit {

constexpr int kBodyPose = 69;

class PosePrior {
 public:
  virtual ~PosePrior() = default;
  virtual std::string name() const = 0;
  // body: 69 values. Returns E(body). If grad is non-null adds dE/dbody (69);
  // if hess is non-null adds d2E/dbody2 (69 x 69 row-major, full). Thread-safe.
  virtual double evaluate(const double* body, double* grad, double* hess) const = 0;
  // True if evaluate() only ever adds to the Hessian's diagonal: callers may
  // then skip the 69 x 69 dense work (a few us per call, tens of calls per fit).
  virtual bool hessian_is_diagonal() const { return false; }
  // Non-null if the Hessian is this 69 x 69 row-major matrix everywhere (a single
  // Gaussian): callers may then read it once instead of asking evaluate() to add
  // it on every call (~2 us per gradient call, bench_fit --parts).
  virtual const double* constant_hessian() const { return nullptr; }
};

// The hand-tuned prior of earlier versions: independent Gaussians per joint axis
// around a relaxed standing pose, with anatomically scaled standard deviations
// (small for twists and for the knees'/elbows' off-hinge axes). No longer the
// default (learned_pose_prior() is); kept as the diagonal reference for tests
// and benchmarks. See builtin_prior.cpp.
class BuiltinPosePrior final : public PosePrior {
 public:
  BuiltinPosePrior();
  std::string name() const override { return "builtin"; }
  double evaluate(const double* body, double* grad, double* hess) const override;
  bool hessian_is_diagonal() const override { return true; }
  const Eigen::Matrix<double, kBodyPose, 1>& mean() const { return mean_; }
  const Eigen::Matrix<double, kBodyPose, 1>& sigma() const { return sigma_; }

 private:
  Eigen::Matrix<double, kBodyPose, 1> mean_, sigma_, inv_var_;
};

// SMPLify's max-mixture prior: E = min_k [ 1/2 d_k^T S_k^-1 d_k - log w_k
// + 1/2 log det(2 pi S_k) ], d_k = body - mean_k. The active (minimising)
// component gives the gradient and Hessian; E is continuous where the active
// component switches (a kink, which Ipopt's line search tolerates).
// Evaluation: one triangular product U_k d_k per component (P_k = U_k^T U_k, so
// d^T P d = |U d|^2 at half a full product's flops) and, for the active one,
// U^T (U d) for the gradient; nothing is allocated.
class GmmPosePrior final : public PosePrior {
 public:
  // means: K x 69, covars: K x 69 x 69, weights: K (C order). Throws
  // mvfit::Error (shape, nonfinite, inval: weight <= 0 or covariance not SPD).
  GmmPosePrior(const std::vector<double>& means, const std::vector<double>& covars,
               const std::vector<double>& weights, int num_components);
  std::string name() const override { return "gmm"; }
  double evaluate(const double* body, double* grad, double* hess) const override;
  int num_components() const { return static_cast<int>(comps_.size()); }
  const double* constant_hessian() const override {
    return comps_.size() == 1 ? comps_[0].precision.data() : nullptr;
  }
  // Energy of one component (for tests of the min's switching).
  double component_energy(int k, const double* body) const;
  int active_component(const double* body) const;

 private:
  using Vec = Eigen::Matrix<double, kBodyPose, 1>;
  using Mat = Eigen::Matrix<double, kBodyPose, kBodyPose, Eigen::RowMajor>;
  struct Component {
    Vec mean;
    Mat precision;
    Mat chol_u;       // upper-triangular U with precision = U^T U
    double constant;  // -log w + 1/2 log det(2 pi S)
  };
  std::vector<Component> comps_;
};

// The default prior: a Gaussian mixture fitted to CMU motion capture retargeted
// onto the model (tools/mocap/, the same as data/mocap/cmu_prior.npz); built once.
std::shared_ptr<const PosePrior> learned_pose_prior();

}  // namespace mvfit::fit
