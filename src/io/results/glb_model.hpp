// The pieces of a take's .glb shared by the one-shot writer (glb_writer.cpp)
// and the streaming one (glb_stream.cpp): the body (mesh, skeleton, skin: what
// does not depend on the take's length), the per-frame animation samples, and
// the animation's views placed after the body's in the one buffer. Both writers
// build the same model, so their files are byte for byte the same.
#pragma once

#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-parameter"
#endif
#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#define TINYGLTF_NO_EXTERNAL_IMAGE
#include <tiny_gltf.h>
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif

#include <Eigen/Geometry>
#include <cstddef>
#include <vector>

#include "io/results/glb_writer.hpp"

namespace mvfit::io::glb {

// Checks the skin and options (inval, nonfinite, tree), then fills m with the
// asset, buffer 0 holding the body's data, the mesh, the joint nodes, the skin
// and the scene.
void add_body(tinygltf::Model& m, const SkinData& s, const GlbOptions& opt);

// Frame by frame: each joint's rotation as a quaternion (x, y, z, w), kept in
// the previous frame's hemisphere so LINEAR blending takes the short way, and
// the root's position; the root is turned into glTF's Y-up for a Z-up world.
class Samples {
 public:
  Samples(int num_joints, const GlbOptions& opt);
  int joints() const { return nj_; }
  // pose: 3J axis-angle -> quats: 4J floats (the next frame's).
  void rotations(const double* pose, float* quats);
  // The root's track at a frame: rest root joint J0 (the shape's) + trans.
  void root(const double* J0, const double* trans, float* out) const;

 private:
  int nj_ = 0;
  Eigen::Matrix3d Rw_;
  std::vector<float> prev_;  // the last frame's quaternions; empty before the first
};

// Throws nonfinite naming the value if any of n values is not finite.
void check_finite(const double* p, size_t n, const char* what);

// Where the animation's data sits in buffer 0 (byte offsets): times (F floats),
// rotations (joint by joint, F quaternions each), the root's track (F x 3 floats).
struct AnimationLayout {
  size_t times = 0, rotations = 0, root = 0, end = 0;
};

// Appends the animation of F frames (views, accessors, samplers, channels) to a
// model made by add_body. Its views follow buffer 0's current data, which the
// caller then extends (or streams) to layout.end.
AnimationLayout add_animation(tinygltf::Model& m, size_t F, int nj, double fps);

// The time of frame f, as written.
inline float frame_time(size_t f, double fps) { return static_cast<float>(f / fps); }

}  // namespace mvfit::io::glb
