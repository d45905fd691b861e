// 3D ground truth of a take: named joints, people by id, one set of points per
// person per frame (docs/offsets.md gives the file forms; io/offsets reads them).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/model/model.hpp"

namespace mvfit::offsets {

struct Truth {
  std::vector<std::string> joints;  // J names
  std::vector<std::string> people;  // person ids, in order of first appearance
  std::string up;                   // "x", "y", "z" (optionally signed) or "" if not given
  int64_t first_frame = 0;          // frame number of frames[0]
  // frames[f][p]: J x 3 metres for person p in frame first_frame + f; 0 rows
  // when the person is absent; a NaN row is a joint not annotated.
  std::vector<std::vector<MatX3>> frames;

  int num_joints() const { return static_cast<int>(joints.size()); }
  int64_t end_frame() const { return first_frame + static_cast<int64_t>(frames.size()); }
  int find_person(const std::string& id) const;  // -1 if absent
  // Person p's points in frame number `frame` (J x 3), all NaN when the frame
  // is outside the take or the person is absent from it.
  MatX3 points(int64_t frame, int person) const;
};

}  // namespace mvfit::offsets
