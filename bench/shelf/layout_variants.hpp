// Variants of a built-in layout with other keypoint offsets (mvfit_layout_desc
// version 2), for choosing the built-in layouts' offsets from data.
#pragma once

#include "capi.hpp"

namespace shelf {

// `base` with every hip term (joints 1 and 2 in LHip, RHip, MidHip, ... of any
// keypoint) given the offset (lateral outwards, up, forward) in metres, in the
// frame of joint `frame` (-1: the hip joint's own; 0: the pelvis).
LayoutH with_hip_offset(const mvfit_layout* base, double lateral, double up, double forward, int frame);

}  // namespace shelf
