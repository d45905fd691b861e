// Per layout keypoint: how far the fitted keypoints reproject from the
// detections, and where the detections (triangulated) sit relative to the
// fitted keypoints - in the body frame and in the frame of the joint the
// keypoint rides on (learned through mvfit_offsets_learn with the
// triangulation as "truth"): the data for choosing a layout's keypoint offsets.
#pragma once

#include <string>
#include <vector>

#include "pipeline.hpp"

namespace shelf {

// frames[i] and kp2d[i] ([view][K][x, y, c]) of one person's take; frames not
// fitted are skipped. Detections of confidence >= 0.3 are scored.
std::string keypoint_offset_table(const mvfit_model* model, const mvfit_layout* layout, const mvfit_rig* rig,
                                  const std::vector<FrameOut>& frames, const std::vector<std::vector<double>>& kp2d);

}  // namespace shelf
