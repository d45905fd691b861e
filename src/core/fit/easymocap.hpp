// EasyMocap's parameter convention: poses[:3] = 0 and a separate global
// rotation Rh and translation Th applied to the whole posed model:
//   v = R(Rh) * v0 + Th,  v0 = the model with poses[:3] = 0 and no translation.
// mvfit (like SMPL) rotates about the root joint J0(beta) and then adds gamma:
//   v = R(theta0) * (v0 - J0) + J0 + gamma.
// Hence Rh = theta0 and Th = gamma + J0 - R(theta0) * J0.
#pragma once

#include "core/model/model.hpp"

namespace mvfit::fit {

// The rest root joint J0(beta, psi) = j_template[0] + j_shapedirs[0:3] * beta
// (+ j_exprdirs[0:3] * psi: smplx shapes the rest joints with the expression too).
void rest_root(const Model& model, const double* betas, int num_betas, double out[3],
               const double* expression = nullptr, int num_expression = 0);

void to_easymocap(const Model& model, const double* betas, int num_betas, const double* pose,
                  const double* trans, double rh[3], double th[3], const double* expression = nullptr,
                  int num_expression = 0);
// The inverse: gamma from (Rh, Th) (theta0 = Rh).
void from_easymocap(const Model& model, const double* betas, int num_betas, const double* rh,
                    const double* th, double trans[3]);

}  // namespace mvfit::fit
