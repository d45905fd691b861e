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
#include <string>
#include <vector>

#include "io/results/glb_writer.hpp"

namespace mvfit::io::glb {

// Checks the skin and options (inval, nonfinite, tree), then fills m with the
// asset, buffer 0 holding the body's data, the mesh, the joint nodes, the skin
// and the scene.
void add_body(tinygltf::Model& m, const SkinData& s, const GlbOptions& opt);

// The pieces of add_body, for a scene of several bodies (glb_scene.cpp):
// check_skin throws what add_body would; start_model sets the asset and the one
// buffer; append_body adds a checked skin's mesh (named `name`), its mesh node
// (`name`), one node per joint right after it and its skin (`skin_name`), and
// returns the mesh node's index (the root joint's is the next).
void check_skin(const SkinData& s, const GlbOptions& opt);
void start_model(tinygltf::Model& m);
int append_body(tinygltf::Model& m, const SkinData& s, const std::string& name, const std::string& skin_name);
// Float data known now, in buffer 0: a view (no target) and an accessor of
// `type` (TINYGLTF_TYPE_*) over it, with min/max when given.
int add_data_view(tinygltf::Model& m, const void* data, size_t bytes);
int add_data_accessor(tinygltf::Model& m, int view, int type, size_t count, std::vector<double> mn = {},
                      std::vector<double> mx = {});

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

// Where one body's tracks sit in buffer 0 (byte offsets): its times (F
// floats), rotations (joint by joint, F quaternions each), root's track (F x
// 3), and with expressions the morph weights (F x E floats, frame by frame).
struct TrackLayout {
  size_t times = 0, rotations = 0, root = 0, weights = 0;
};

// The animation of a one-body take: its tracks and where buffer 0 ends.
struct AnimationLayout : TrackLayout {
  size_t end = 0;
};

// Appends to anim one body's tracks over F keys at times t0..t1 (the data to
// come at *end, which grows): a LINEAR rotation channel per joint node
// first_joint.. first_joint + nj - 1, the root's translation and, when
// num_expression > 0, the morph weights of the mesh node (first_joint - 1).
TrackLayout add_tracks(tinygltf::Model& m, tinygltf::Animation& anim, size_t* end, size_t F, int nj,
                       int first_joint, float t0, float t1, int num_expression = 0);

// Appends the animation of F frames (views, accessors, samplers, channels) to a
// model made by add_body. Its views follow buffer 0's current data, which the
// caller then extends (or streams) to layout.end.
AnimationLayout add_animation(tinygltf::Model& m, size_t F, int nj, double fps, int num_expression = 0);

// The time of frame f, as written.
inline float frame_time(size_t f, double fps) { return static_cast<float>(f / fps); }

}  // namespace mvfit::io::glb
