// Biovision hierarchy (.bvh) of a take, written frame by frame.
//
// Conventions (docs/formats.md, "take.bvh"): Y up (a Z-up world is rotated by
// -90 degrees about X, as for take.glb); the root has OFFSET 0 0 0 and six
// channels "Xposition Yposition Zposition Zrotation Xrotation Yrotation" holding
// its absolute position, so Blender (which reads root positions as absolute)
// and MotionBuilder (which adds them to the OFFSET) agree; every other joint
// has "Zrotation Xrotation Yrotation" (local rotation = Rz Rx Ry, degrees),
// each leaf an End Site. Euler angles are kept continuous from frame to frame
// (no 360-degree jumps, the equivalent triple nearest the previous frame).
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

namespace mvfit::io {

class StreamFile;

struct BvhSkeleton {
  std::vector<std::string> names;            // J joint names
  std::vector<int> parents;                  // J, parents[0] == -1
  std::vector<std::array<double, 3>> offsets;  // J: rest position minus the parent's (metres); [0] unused
  std::vector<std::array<double, 3>> end_sites;  // J: End Site offset of each leaf joint (metres)
};

struct BvhOptions {
  bool z_up = false;    // the poses are in a Z-up world
  double fps = 30.0;    // Frame Time = 1 / fps
  double scale = 100.0; // BVH units per metre (100: centimetres)
};

class BvhWriter {
 public:
  // Validates the skeleton (tree, names without whitespace, finite offsets) and
  // the options; nothing is written at path before finish().
  BvhWriter(const std::string& path, BvhSkeleton skeleton, const BvhOptions& options);
  ~BvhWriter();
  // One frame: pose [3J] axis-angle per joint, local to its parent (joint 0 the
  // global orientation about the root joint, SMPL's layout); root [3] the root
  // joint's world position (metres). Errc::nonfinite for NaN/Inf.
  void add(const double* pose, const double* root);
  // Writes the file (Errc::inval when no frame was added).
  void finish();
  int64_t frames() const { return frames_; }

 private:
  BvhSkeleton sk_;
  BvhOptions opt_;
  std::vector<int> order_;                      // depth-first, as written
  std::vector<std::array<double, 3>> prev_;     // previous ZXY angles per joint (radians)
  std::unique_ptr<StreamFile> file_;
  int64_t frames_ = 0;
  int decimals_ = 6;  // of lengths
};

// The local rotation R (row-major 3x3) as BVH's ZXY Euler angles (radians,
// R = Rz(z) Rx(x) Ry(y)), the equivalent triple nearest prev (no 2 pi jumps;
// at gimbal lock y stays prev's). Exposed for the tests.
std::array<double, 3> euler_zxy(const double R[9], const std::array<double, 3>& prev);

}  // namespace mvfit::io
