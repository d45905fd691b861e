// glTF 2.0 binary (.glb) of a fitted take: skinned mesh, skeleton, one animation.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace mvfit::io {

struct SkinData {
  const double* rest_vertices = nullptr;  // V x 3, shape baked in, T pose
  const int32_t* faces = nullptr;         // F x 3
  const double* weights = nullptr;        // V x J
  const double* rest_joints = nullptr;    // J x 3
  const int32_t* parents = nullptr;       // J, parents[0] == -1
  std::vector<std::string> joint_names;   // J names (empty: joint_<k>)
  int64_t num_vertices = 0, num_faces = 0;
  int num_joints = 0;
};

struct GlbOptions {
  bool z_up = false;  // wrap the skeleton in a node rotating Z-up into glTF's Y-up
  double fps = 30.0;
};

// poses: frames x 3J axis-angle (SMPL layout), trans: frames x 3. Validates
// everything (inval, nonfinite, tree) before writing; atomic.
void write_glb(const std::string& path, const SkinData& skin, const double* poses,
               const double* trans, int64_t num_frames, const GlbOptions& options);

}  // namespace mvfit::io
