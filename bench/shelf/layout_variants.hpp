// Variants of a built-in layout with other keypoint offsets (mvfit_layout_desc
// version 2), for choosing the built-in layouts' offsets from data.
#pragma once

#include "capi.hpp"

#include <vector>

namespace shelf {

// One joint whose offset terms a variant re-sets: the offset in the frame of
// joint `frame` (-1: the joint's own), x multiplied by `side` (+1 for the
// person's left, -1 to mirror onto the right).
struct TermEdit {
  int joint;
  int frame;
  double side;
};

// `base` with every term on an edited joint that already carries an offset in
// `base` (so the neck blend's plain shoulder terms stay as they are) given the
// offset (lateral outwards, up, forward) in metres; weight > 0: the weight of
// every keypoint with such a term (else as in `base`).
LayoutH with_term_offset(const mvfit_layout* base, const std::vector<TermEdit>& edits, double lateral,
                         double up, double forward, double weight = 0.0);

}  // namespace shelf
