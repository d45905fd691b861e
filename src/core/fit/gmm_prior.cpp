// SMPLify's Gaussian-mixture pose prior (max-mixture form), from arrays; the
// C shim reads them from a .npz (the core knows nothing of files).
#include <cmath>
#include <limits>
#include <string>

#include <Eigen/Cholesky>

#include "core/common/error.hpp"
#include "core/fit/pose_prior.hpp"

namespace mvfit::fit {
namespace {

// Evaluation vectors live on the stack (no allocation per call) up to this size.
constexpr int kMaxGmmDim = 128;
using StackVec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxGmmDim, 1>;

}  // namespace

GmmPosePrior::GmmPosePrior(const std::vector<double>& means, const std::vector<double>& covars,
                           const std::vector<double>& weights, int k_count, int dim)
    : dim_(dim) {
  if (k_count < 1) fail(Errc::shape, "pose prior: the mixture has no components");
  if (dim < 1 || dim > kMaxGmmDim)
    fail(Errc::shape, "pose prior: dimension " + std::to_string(dim) + " outside 1.." +
                          std::to_string(kMaxGmmDim));
  const size_t k = static_cast<size_t>(k_count), d = static_cast<size_t>(dim);
  const std::string ds = std::to_string(dim);
  if (means.size() != k * d)
    fail(Errc::shape, "pose prior: 'means' must be K x " + ds + " (K = " + std::to_string(k) + ")");
  if (covars.size() != k * d * d)
    fail(Errc::shape, "pose prior: 'covars' must be K x " + ds + " x " + ds);
  if (weights.size() != k) fail(Errc::shape, "pose prior: 'weights' must have K entries");
  for (double v : means)
    if (!std::isfinite(v)) fail(Errc::nonfinite, "pose prior: 'means' has a NaN or Inf");
  for (double v : covars)
    if (!std::isfinite(v)) fail(Errc::nonfinite, "pose prior: 'covars' has a NaN or Inf");
  comps_.resize(k);
  weights_ = weights;
  covars_.resize(k);
  const double log2pi = std::log(2.0 * M_PI);
  for (size_t c = 0; c < k; ++c) {
    if (!(weights[c] > 0.0) || !std::isfinite(weights[c]))
      fail(Errc::inval, "pose prior: mixture weight " + std::to_string(c) + " is not > 0");
    Component& comp = comps_[c];
    comp.mean = Eigen::Map<const Vec>(&means[c * d], dim);
    Mat cov = Eigen::Map<const Mat>(&covars[c * d * d], dim, dim);
    if (!cov.isApprox(cov.transpose(), 1e-8))
      fail(Errc::inval, "pose prior: covariance " + std::to_string(c) + " is not symmetric");
    Eigen::LLT<Mat> llt(cov);
    if (llt.info() != Eigen::Success)
      fail(Errc::inval, "pose prior: covariance " + std::to_string(c) + " is not positive definite");
    double logdet = 0.0;
    for (int i = 0; i < dim; ++i) logdet += 2.0 * std::log(llt.matrixL()(i, i));
    comp.precision = llt.solve(Mat::Identity(dim, dim));
    comp.precision = 0.5 * (comp.precision + comp.precision.transpose()).eval();
    Eigen::LLT<Mat> pllt(comp.precision);
    if (pllt.info() != Eigen::Success)
      fail(Errc::inval, "pose prior: covariance " + std::to_string(c) + " is too ill-conditioned");
    comp.chol_u = pllt.matrixU();
    comp.constant = -std::log(weights[c]) + 0.5 * (logdet + dim * log2pi);
    covars_[c] = std::move(cov);
  }
}

std::shared_ptr<const PosePrior> GmmPosePrior::marginal(const std::vector<int>& dims) const {
  const int m = static_cast<int>(dims.size());
  if (m < 1) return nullptr;
  for (int i : dims)
    if (i < 0 || i >= dim_) fail(Errc::inval, "pose prior marginal: index " + std::to_string(i) + " out of range");
  const size_t k = comps_.size();
  std::vector<double> means(k * m), covs(k * m * m);
  for (size_t c = 0; c < k; ++c)
    for (int a = 0; a < m; ++a) {
      means[c * m + a] = comps_[c].mean[dims[a]];
      for (int b = 0; b < m; ++b) covs[(c * m + a) * m + b] = covars_[c](dims[a], dims[b]);
    }
  return std::make_shared<const GmmPosePrior>(means, covs, weights_, static_cast<int>(k), m);
}

double GmmPosePrior::component_energy(int k, const double* body) const {
  const Component& c = comps_.at(static_cast<size_t>(k));
  const StackVec d = Eigen::Map<const Vec>(body, dim_) - c.mean;
  const StackVec u = c.chol_u.triangularView<Eigen::Upper>() * d;
  return 0.5 * u.squaredNorm() + c.constant;
}

int GmmPosePrior::active_component(const double* body) const {
  int best = 0;
  double best_e = std::numeric_limits<double>::infinity();
  for (int k = 0; k < num_components(); ++k) {
    const double e = component_energy(k, body);
    if (e < best_e) {
      best_e = e;
      best = k;
    }
  }
  return best;
}

double GmmPosePrior::evaluate(const double* body, double* grad, double* hess) const {
  const Eigen::Map<const Vec> x(body, dim_);
  const Component* best = nullptr;
  double best_e = std::numeric_limits<double>::infinity();
  StackVec u(dim_), best_u(dim_);
  for (const Component& c : comps_) {
    u.noalias() = c.chol_u.triangularView<Eigen::Upper>() * (x - c.mean);
    const double e = 0.5 * u.squaredNorm() + c.constant;
    if (e < best_e || !best) {
      best_e = e;
      best = &c;
      best_u = u;
    }
  }
  if (grad)
    Eigen::Map<Vec>(grad, dim_).noalias() += best->chol_u.transpose().triangularView<Eigen::Lower>() * best_u;
  if (hess) Eigen::Map<Mat>(hess, dim_, dim_) += best->precision;
  return best_e;
}

}  // namespace mvfit::fit
