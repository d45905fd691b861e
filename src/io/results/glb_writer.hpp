// glTF 2.0 binary (.glb) of a fitted take: skinned mesh, skeleton, one animation.
#pragma once

#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

namespace mvfit::io {

struct SkinData {
  const double* rest_vertices = nullptr;  // V x 3, shape baked in, T pose
  const int32_t* faces = nullptr;         // F x 3
  const double* weights = nullptr;        // V x J
  const double* rest_joints = nullptr;    // J x 3
  const int32_t* parents = nullptr;       // J, parents[0] == -1
  // SMPL-X's expression directions as morph targets: E x V x 3 vertex
  // displacements per unit coefficient (NULL when num_expression is 0).
  const double* expression_dirs = nullptr;
  int num_expression = 0;
  std::vector<std::string> joint_names;   // J names (empty: joint_<k>)
  int64_t num_vertices = 0, num_faces = 0;
  int num_joints = 0;
};

struct GlbOptions {
  bool z_up = false;  // wrap the skeleton in a node rotating Z-up into glTF's Y-up
  double fps = 30.0;
  // Expression coefficients per frame (0: none); the skin then needs as many
  // directions, written as morph targets with a weights track.
  int num_expression = 0;
};

// poses: frames x 3J axis-angle (SMPL layout), trans: frames x 3, expressions:
// frames x options.num_expression (NULL: all 0). Validates everything (inval,
// nonfinite, tree) before writing; atomic.
void write_glb(const std::string& path, const SkinData& skin, const double* poses,
               const double* trans, int64_t num_frames, const GlbOptions& options,
               const double* expressions = nullptr);

// The same file, written frame by frame so a long take is never in memory:
// each frame's rotations and translation go to a spool file beside path
// (created unlinked, so nothing is left behind whatever happens); finish() gets
// the skin (the take's shape may be settled last) and writes the GLB (JSON
// chunk, body, then the animation copied from the spool) to a temporary file
// renamed to path. Byte for byte what write_glb writes for the same frames.
class GlbStreamWriter {
 public:
  // Checks the options and path's folder (io).
  GlbStreamWriter(std::string path, int num_joints, const GlbOptions& options);
  ~GlbStreamWriter();
  GlbStreamWriter(const GlbStreamWriter&) = delete;
  GlbStreamWriter& operator=(const GlbStreamWriter&) = delete;

  // Appends n frames (3J + 3 values each, and options.num_expression
  // expression values, NULL: all 0); all are checked before any is added.
  void add(const double* poses, const double* trans, int64_t n, const double* expressions = nullptr);
  int64_t frames() const { return frames_; }
  // Writes path with this skin of num_joints joints (checked as write_glb
  // checks it); inval without a frame. Once only; after an error the writer is spent.
  void finish(const SkinData& skin);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int64_t frames_ = 0;
};

}  // namespace mvfit::io
