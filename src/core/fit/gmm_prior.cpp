// SMPLify's Gaussian-mixture pose prior (max-mixture form), from arrays; the
// C shim reads them from a .npz (the core knows nothing of files).
#include <cmath>
#include <limits>
#include <string>

#include <Eigen/Cholesky>

#include "core/common/error.hpp"
#include "core/fit/pose_prior.hpp"

namespace mvfit::fit {

GmmPosePrior::GmmPosePrior(const std::vector<double>& means, const std::vector<double>& covars,
                           const std::vector<double>& weights, int k_count) {
  if (k_count < 1) fail(Errc::shape, "pose prior: the mixture has no components");
  const size_t k = static_cast<size_t>(k_count);
  if (means.size() != k * kBodyPose)
    fail(Errc::shape, "pose prior: 'means' must be K x 69 (K = " + std::to_string(k) + ")");
  if (covars.size() != k * kBodyPose * kBodyPose)
    fail(Errc::shape, "pose prior: 'covars' must be K x 69 x 69");
  if (weights.size() != k) fail(Errc::shape, "pose prior: 'weights' must have K entries");
  for (double v : means)
    if (!std::isfinite(v)) fail(Errc::nonfinite, "pose prior: 'means' has a NaN or Inf");
  for (double v : covars)
    if (!std::isfinite(v)) fail(Errc::nonfinite, "pose prior: 'covars' has a NaN or Inf");
  comps_.resize(k);
  const double log2pi = std::log(2.0 * M_PI);
  for (size_t c = 0; c < k; ++c) {
    if (!(weights[c] > 0.0) || !std::isfinite(weights[c]))
      fail(Errc::inval, "pose prior: mixture weight " + std::to_string(c) + " is not > 0");
    Component& comp = comps_[c];
    comp.mean = Eigen::Map<const Vec>(&means[c * kBodyPose]);
    Mat cov = Eigen::Map<const Mat>(&covars[c * kBodyPose * kBodyPose]);
    if (!cov.isApprox(cov.transpose(), 1e-8))
      fail(Errc::inval, "pose prior: covariance " + std::to_string(c) + " is not symmetric");
    Eigen::LLT<Mat> llt(cov);
    if (llt.info() != Eigen::Success)
      fail(Errc::inval, "pose prior: covariance " + std::to_string(c) + " is not positive definite");
    double logdet = 0.0;
    for (int i = 0; i < kBodyPose; ++i) logdet += 2.0 * std::log(llt.matrixL()(i, i));
    comp.precision = llt.solve(Mat::Identity());
    comp.precision = 0.5 * (comp.precision + comp.precision.transpose()).eval();
    Eigen::LLT<Mat> pllt(comp.precision);
    if (pllt.info() != Eigen::Success)
      fail(Errc::inval, "pose prior: covariance " + std::to_string(c) + " is too ill-conditioned");
    comp.chol_u = pllt.matrixU();
    comp.constant = -std::log(weights[c]) + 0.5 * (logdet + kBodyPose * log2pi);
  }
}

double GmmPosePrior::component_energy(int k, const double* body) const {
  const Component& c = comps_.at(static_cast<size_t>(k));
  const Vec d = Eigen::Map<const Vec>(body) - c.mean;
  const Vec u = c.chol_u.triangularView<Eigen::Upper>() * d;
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
  const Eigen::Map<const Vec> x(body);
  const Component* best = nullptr;
  double best_e = std::numeric_limits<double>::infinity();
  Vec u, best_u;
  for (const Component& c : comps_) {
    u.noalias() = c.chol_u.triangularView<Eigen::Upper>() * (x - c.mean);
    const double e = 0.5 * u.squaredNorm() + c.constant;
    if (e < best_e || !best) {
      best_e = e;
      best = &c;
      best_u = u;
    }
  }
  if (grad) Eigen::Map<Vec>(grad).noalias() += best->chol_u.transpose().triangularView<Eigen::Lower>() * best_u;
  if (hess) Eigen::Map<Mat>(hess) += best->precision;
  return best_e;
}

}  // namespace mvfit::fit
