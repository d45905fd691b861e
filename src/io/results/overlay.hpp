// Overlay images: a mesh seen by one camera (filled with simple shading, or as a
// wireframe) and that camera's 2D detections, drawn over the camera's image or
// a blank canvas.
#pragma once

#include <cstdint>
#include <string>

#include "io/results/image_io.hpp"

namespace mvfit::io {

struct OverlayInput {
  const double* pixels = nullptr;      // V x 2
  const double* cam_points = nullptr;  // V x 3 camera frame
  int64_t num_vertices = 0;
  const int32_t* faces = nullptr;      // F x 3
  int64_t num_faces = 0;
  const double* keypoints = nullptr;   // K x 3 (u, v, c)
  const double* fitted = nullptr;      // K x 2 or null
  int64_t num_keypoints = 0;
  const int32_t* edges = nullptr;      // E x 2
  int64_t num_edges = 0;
};

struct OverlayStyle {
  bool wireframe = false;
  double mesh_opacity = 0.6;
  double min_confidence = 0.3;
  double mesh_rgb[3] = {120.0 / 255, 170.0 / 255, 1.0};  // the mesh's colour, 0..1
};

// Draws into canvas (which holds the background). Validates ids (Errc::inval).
void draw_overlay(Image& canvas, const OverlayInput& in, const OverlayStyle& style);

}  // namespace mvfit::io
