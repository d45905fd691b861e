// The default pose prior: a Gaussian mixture fitted to CMU motion capture
// retargeted onto the model (tools/mocap/README.md), compiled in.
#include <vector>

#include "core/fit/learned_prior_data.hpp"
#include "core/fit/pose_prior.hpp"

namespace mvfit::fit {

std::shared_ptr<const PosePrior> learned_pose_prior() {
  // Built once (the covariances' Cholesky factors) and shared by every fitter.
  static const std::shared_ptr<const PosePrior> prior = [] {
    const size_t k = static_cast<size_t>(learned::kComponents);
    return std::make_shared<const GmmPosePrior>(
        std::vector<double>(learned::kMeans, learned::kMeans + k * kBodyPose),
        std::vector<double>(learned::kCovars, learned::kCovars + k * kBodyPose * kBodyPose),
        std::vector<double>(learned::kWeights, learned::kWeights + k), learned::kComponents);
  }();
  return prior;
}

}  // namespace mvfit::fit
