// The demo's synthetic capture: the body (any model; fingers move when it has
// finger joints) walking, reaching and squatting in
// a Z-up world, filmed by 4 cameras, with detector-like noise.
#pragma once

#include <random>
#include <string>
#include <vector>

#include "body.hpp"
#include "commands.hpp"
#include "util.hpp"

namespace mvcli {

struct Scene {
  RigPtr rig;
  std::vector<std::string> camera_names;
  std::vector<std::string> motions;       // "walk", "reach", "squat"
  std::vector<int> motion_of_frame;
  std::vector<Params> truth;              // per frame
  std::vector<std::vector<double>> kp2d;  // per frame: [view][keypoint][x, y, c]
  int num_keypoints = 0;
  std::string layout_name;
};

Scene make_scene(const mvfit_model* model, const mvfit_layout* layout, const BodyEval& body,
                 const DemoArgs& args);

// Writes the capture as `mvfit fit` reads it: calibration TOML and one folder of
// OpenPose JSON files per camera.
void write_scene_inputs(const Scene& scene, const std::string& calib_path,
                        const std::string& keypoints_root);

}  // namespace mvcli
