// Pose priors E_theta on the body-pose values: the 69 values theta[3:72] of
// SMPL's 24 joints (the priors users load and the built-in ones), or, through
// prior_for_model(), the 3 (J - 1) non-root values of a model of any skeleton.
// All are negative log-likelihoods (natural log), so lambda_theta means the same
// thing whichever is used (docs/fitting.md, "Priors").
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
  // D, the number of values the prior sees (69 for SMPL's body pose).
  virtual int dim() const { return kBodyPose; }
  // body: D values. Returns E(body). If grad is non-null adds dE/dbody (D);
  // if hess is non-null adds d2E/dbody2 (D x D row-major, full). Thread-safe.
  virtual double evaluate(const double* body, double* grad, double* hess) const = 0;
  // True if evaluate() only ever adds to the Hessian's diagonal: callers may
  // then skip the D x D dense work (a few us per call, tens of calls per fit).
  virtual bool hessian_is_diagonal() const { return false; }
  // Non-null if the Hessian is this D x D row-major matrix everywhere (a single
  // Gaussian): callers may then read it once instead of asking evaluate() to add
  // it on every call (~2 us per gradient call, bench_fit --parts).
  virtual const double* constant_hessian() const { return nullptr; }
  // Which values the Hessian may couple: group[i] (D entries) is value i's
  // group, -1 when its row is diagonal; values of different groups never
  // couple. The part stages split their normal equations by it (part_energy.hpp).
  virtual std::vector<int> coupling_groups() const {
    return std::vector<int>(static_cast<size_t>(dim()), hessian_is_diagonal() ? -1 : 0);
  }
  // The prior of a subset of the values (dims: distinct indices < D, in the
  // order the new prior sees them): the marginal distribution, exact for the
  // Gaussians and Gaussian mixtures below. Null if the prior cannot marginalize.
  virtual std::shared_ptr<const PosePrior> marginal(const std::vector<int>& dims) const {
    (void)dims;
    return nullptr;
  }
};

// The hand-tuned prior of earlier versions: independent Gaussians per joint axis
// around a relaxed standing pose, with anatomically scaled standard deviations
// (small for twists and for the knees'/elbows' off-hinge axes). No longer the
// default (learned_pose_prior() is); kept as the diagonal reference for tests
// and benchmarks. See builtin_prior.cpp.
class BuiltinPosePrior final : public PosePrior {
 public:
  BuiltinPosePrior();
  // Independent Gaussians of these means and standard deviations (> 0).
  BuiltinPosePrior(Eigen::VectorXd mean, Eigen::VectorXd sigma, std::string name = "builtin");
  std::string name() const override { return name_; }
  int dim() const override { return static_cast<int>(mean_.size()); }
  double evaluate(const double* body, double* grad, double* hess) const override;
  bool hessian_is_diagonal() const override { return true; }
  std::shared_ptr<const PosePrior> marginal(const std::vector<int>& dims) const override;
  const Eigen::VectorXd& mean() const { return mean_; }
  const Eigen::VectorXd& sigma() const { return sigma_; }

 private:
  Eigen::VectorXd mean_, sigma_, inv_var_;
  std::string name_ = "builtin";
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
  // means: K x D, covars: K x D x D, weights: K (C order); D = 69 unless given.
  // Throws mvfit::Error (shape, nonfinite, inval: weight <= 0 or covariance not SPD).
  GmmPosePrior(const std::vector<double>& means, const std::vector<double>& covars,
               const std::vector<double>& weights, int num_components, int dim = kBodyPose);
  std::string name() const override { return "gmm"; }
  int dim() const override { return dim_; }
  double evaluate(const double* body, double* grad, double* hess) const override;
  int num_components() const { return static_cast<int>(comps_.size()); }
  const double* constant_hessian() const override {
    return comps_.size() == 1 ? comps_[0].precision.data() : nullptr;
  }
  // Each component's marginal (sub-mean, sub-covariance), the same weights.
  std::shared_ptr<const PosePrior> marginal(const std::vector<int>& dims) const override;
  // Energy of one component (for tests of the min's switching).
  double component_energy(int k, const double* body) const;
  int active_component(const double* body) const;

 private:
  using Vec = Eigen::VectorXd;
  using Mat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  int dim_ = kBodyPose;
  std::vector<double> weights_;
  std::vector<Mat> covars_;  // kept for marginal()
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
