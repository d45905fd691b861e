// The pose prior of a model of any skeleton: E over its 3 (J - 1) non-root
// pose values (pose[3:]), built from a prior on SMPL's 69 body values.
//
// Joints named as SMPL's body joints are seen by that prior's marginal over
// them (exact for the Gaussian and mixture priors: a model without SMPL's hand
// joints, as SMPL-H and SMPL-X, drops those six values and keeps the rest of
// the learned distribution). Every other joint gets an independent Gaussian per
// axis chosen by its role (joint_roles.hpp): fingers a relaxed, slightly curled
// hand with wide flexion and tight spread and twist, the jaw nearly closed, the
// eyes ahead, unknown joints a weak N(0, 1 rad) per component. Energies are
// negative log-likelihoods up to a constant, as the body priors'.
#pragma once

#include <memory>

#include "core/fit/pose_prior.hpp"

namespace mvfit {
struct Model;
}

namespace mvfit::fit {

// For SMPL's own tree (24 joints named as SMPL's) this is `body` itself. body
// must have dim() 69 (SMPL's body pose); null = learned_pose_prior().
std::shared_ptr<const PosePrior> prior_for_model(const Model& model,
                                                 std::shared_ptr<const PosePrior> body = nullptr);

}  // namespace mvfit::fit
