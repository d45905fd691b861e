// The take refinement's weights on real detections: one MVFIT_TAKE_PARAM_* at a
// time moved from its default, the fit otherwise at the CLI's defaults, scored
// on actor 0 (13-joint mean with Shelf's pelvis rule, PCP) on the learning
// frames, which alone may choose a default, and on the held-out frames.
#pragma once

#include <functional>
#include <string>

#include "capi.hpp"
#include "shelf_data.hpp"

namespace shelf {

// learning / held: actor 0's frames that choose, and the others.
std::string take_param_sweep(const ShelfData& d, const mvfit_model* model, const std::function<bool(size_t)>& learning,
                             const std::function<bool(size_t)>& held);

}  // namespace shelf
