// Internal to core/layout: the body layouts the whole-body layouts extend
// (builtin.cpp) and the whole-body layouts (builtin_whole.cpp).
#pragma once

#include "core/layout/layout.hpp"

namespace mvfit::layout_detail {

Layout body25();
Layout coco17();
Layout halpe26();

Layout body25_hands_face();   // 25 + 21 + 21 + 70 = 137
Layout coco_wholebody133();   // 17 + 6 + 68 + 21 + 21
Layout halpe136();            // 26 + 68 + 21 + 21

}  // namespace mvfit::layout_detail
