// The Pose2Sim demo part of the benchmark: per keypoint type, the median
// reprojection error of the fitted keypoints and where the detections sit
// relative to the fitted keypoints (in the body frame and in the keypoint's
// carrier-joint frame), the data for choosing layout keypoint offsets.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "pipeline.hpp"

namespace shelf {

// The demo's balancing trial as its reports read it: the default model, the
// demo's calibration, BODY_25B, every file's detections, and `mvfit fit`'s
// person selection (`--person auto`) per frame and view (-1: none).
struct Pose2SimDemo {
  Model model;
  Rig rig;
  LayoutH layout;
  Sequence seq;
  size_t views = 0, frames = 0;
  std::vector<int32_t> person;  // frames x views
};

// False when the demo's files are absent (*skipped then holds the report's line).
bool load_pose2sim(const std::string& dir, Pose2SimDemo& d, std::string* skipped, const std::string& model_path = "");

// The selected person's frames through `runner` (no finish()), with each
// frame's 2D rows (views x 25 x 3) in *kp2d.
std::vector<FrameOut> fit_selected(const Pose2SimDemo& d, TakeRunner& runner,
                                   std::vector<std::vector<double>>* kp2d);

std::string pose2sim_report(const std::string& dir, const std::string& model_path = "");

}  // namespace shelf
