// Offsets (mvfit/offsets.h) in the tool: `mvfit offsets learn` and
// `mvfit fit --offsets FILE` (docs/offsets.md).
#pragma once

#include <memory>
#include <string>

#include "pipeline.hpp"

namespace mvcli {

struct OffsetsFree { void operator()(mvfit_offsets* p) const { mvfit_offsets_free(p); } };
using OffsetsPtr = std::unique_ptr<mvfit_offsets, OffsetsFree>;

// Loads --offsets and checks that they apply to this model and layout (exit
// kInput naming the file otherwise).
OffsetsPtr load_offsets(const std::string& path, const mvfit_model* model, const mvfit_layout* layout);

// Moves a fitted frame's reported joints and model keypoints by the offsets.
void apply_offsets(const mvfit_offsets* offsets, const mvfit_model* model, const mvfit_layout* layout,
                   FrameResult& r);

}  // namespace mvcli
