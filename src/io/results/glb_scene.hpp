// A glTF 2.0 binary of several people in one take: one skinned mesh and
// skeleton per person (its own shape), one animation. A person is in the scene
// in the frames given for it and hidden in the others: its root joint's scale
// is 0 there (a STEP track keyed where it appears or leaves), which collapses
// its skinned mesh to a point; its rotations and translation are keyed at its
// own frames only. Streamed like GlbStreamWriter: each person's frames go to
// its own unlinked spool beside path, the shapes come at the end.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>

#include "io/results/glb_writer.hpp"

namespace mvfit::io {

class GlbSceneWriter {
 public:
  // Checks the options and path's folder (io).
  GlbSceneWriter(std::string path, int num_joints, const GlbOptions& options);
  ~GlbSceneWriter();
  GlbSceneWriter(const GlbSceneWriter&) = delete;
  GlbSceneWriter& operator=(const GlbSceneWriter&) = delete;

  // n frames (3J + 3 values each) of person `id` (>= 0), scene frames first ..
  // first + n - 1; first must follow the person's last frame added (frames
  // skipped in between: the person is hidden there). All checked first.
  void add(int32_t id, int64_t first, const double* poses, const double* trans, int64_t n);
  // Writes path with each person's skin (every person with frames, none other;
  // checked as write_glb checks a skin). Once only; after an io error the
  // writer is spent.
  void finish(const std::map<int32_t, SkinData>& skins);
  bool has_person(int32_t id) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mvfit::io
