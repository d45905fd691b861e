// The embedded default body model ("mannequin"), generated deterministically by
// project code (design.md section 2): a closed, smooth human mesh on SMPL's
// 24-joint tree (SMPL joint order, semantics and T-pose rest, y up, +z the
// person's front, +x the person's left), smooth skinning weights, a joint
// regressor, 10 shape directions with beta_i ~ N(0,1) spanning real variation,
// named landmarks. The result is validated and finalized.
#pragma once

#include "core/model/model.hpp"

namespace mvfit {

// Builds the mannequin (deterministic: the same bytes on every call and machine).
Model make_mannequin();

// The mannequin built once per process and cached (thread-safe).
const Model& default_model();

}  // namespace mvfit
