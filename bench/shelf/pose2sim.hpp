// The Pose2Sim demo part of the benchmark: per keypoint type, the median
// reprojection error of the fitted keypoints and where the detections sit
// relative to the fitted keypoints (in the body frame and in the keypoint's
// carrier-joint frame), the data for choosing layout keypoint offsets.
#pragma once

#include <string>

namespace shelf {

std::string pose2sim_report(const std::string& dir);

}  // namespace shelf
