// Overlay PNGs: the fitted mesh projected into every camera with its 2D detections.
#pragma once

#include <string>
#include <vector>

#include "body.hpp"
#include "pipeline.hpp"

namespace mvcli {

class Overlays {
 public:
  // images_root: --images (may be empty: blank canvases). Image folders are
  // matched to cameras like keypoint folders (capture.cpp).
  Overlays(const mvfit_rig* rig, const Capture& cap, const std::string& images_root, bool wireframe);
  // Writes dir/<frame>_<camera>.png for every camera. rgb: the mesh's colour
  // (0..1; null: the default); over_previous: draw over that frame's PNGs as
  // written by the previous call (several people in one image).
  void write(const OutputDir& out, const FrameResult& r, const std::vector<double>& vertices,
             const BodyEval& body, const std::vector<double>& kp2d, const double* rgb = nullptr,
             bool over_previous = false);

 private:
  const mvfit_rig* rig_;
  std::vector<mvfit_camera_desc> cams_;
  std::vector<std::vector<std::string>> images_;  // per camera, sorted
  bool wireframe_;
};

// Matches sub-folders to cameras: by name when every camera finds exactly one
// folder (names compared case-insensitively on letters and digits, ignoring a
// trailing "json": cam01_json == cam_01 == CAM01), else by sorted order when the
// counts agree. Returns folder per camera; sets how ("name" / "order").
std::vector<std::string> match_folders(const std::vector<std::string>& cameras,
                                       std::vector<std::string> folders, const std::string& what,
                                       const std::string& root, std::string* how);

}  // namespace mvcli
