// What the streaming .glb writers share (glb_stream.cpp: one body's take,
// glb_scene.cpp: a scene of several): a body's frames spooled to an unlinked
// file beside the target, then scattered into the animation's views; the GLB's
// header and JSON chunk for a model whose buffer data ends at `end`; the file
// being written, by offset.
#pragma once

#include <sys/types.h>

#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "io/results/glb_model.hpp"

namespace mvfit::io::glb {

// The largest file a GLB's 32-bit lengths can describe.
constexpr uint64_t kGlbMax = 0xFFFFFFFFull;

// A file written at given offsets; the first failure is kept (errno) and
// reported by close().
class GlbFile {
 public:
  GlbFile(const std::string& tmp, const std::string& path);  // throws io
  ~GlbFile();
  void put(off_t at, const void* p, size_t n);
  bool ok() const { return ok_; }
  void note(bool good);  // a failure elsewhere (reading a spool) spoils the file too
  void close();          // throws io naming path
 private:
  std::FILE* f_ = nullptr;
  std::string path_;
  bool ok_ = true;
  int err_ = 0;
};

// One body's frames: per frame its quaternions (glb::Samples, so the
// hemispheres follow from frame to frame), translation and opt.num_expression
// morph weights, in a spool file.
class TrackSpool {
 public:
  TrackSpool(const std::string& path, int num_joints, const GlbOptions& opt);  // io
  ~TrackSpool();
  TrackSpool(const TrackSpool&) = delete;
  TrackSpool& operator=(const TrackSpool&) = delete;
  int joints() const { return samples_.joints(); }
  size_t frames() const { return frames_; }
  // One frame (3J + 3 values and E expression values, NULL: zeros; checked
  // finite by the caller); io on failure.
  void add(const double* pose, const double* trans, const double* expression = nullptr);
  // Writes the spooled frames into out at base + L: time_of(i) for the i-th
  // frame's time, the rotations joint by joint, the root's track from the
  // shape's rest root joint J0, the morph weights when E > 0.
  void copy(GlbFile& out, off_t base, const TrackLayout& L, const double* J0,
            const std::function<float(size_t)>& time_of);

 private:
  std::string path_;
  Samples samples_;
  std::FILE* spool_ = nullptr;
  size_t num_expression_ = 0, record_ = 0, frames_ = 0;
  std::vector<unsigned char> rec_;
};

// The GLB's first bytes: 12-byte header, JSON chunk (tinygltf's serialization
// of m with buffer 0's byteLength set to end), the BIN chunk's header. m's
// buffer data is not serialized (the caller writes it). inval when the file
// would pass 4 GiB.
std::string glb_head(tinygltf::Model& m, size_t end, const std::string& path);

}  // namespace mvfit::io::glb
