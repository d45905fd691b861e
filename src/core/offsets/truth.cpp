#include "core/offsets/truth.hpp"

#include <limits>

namespace mvfit::offsets {

int Truth::find_person(const std::string& id) const {
  for (size_t p = 0; p < people.size(); ++p)
    if (people[p] == id) return static_cast<int>(p);
  return -1;
}

MatX3 Truth::points(int64_t frame, int person) const {
  MatX3 out = MatX3::Constant(num_joints(), 3, std::numeric_limits<double>::quiet_NaN());
  if (frame < first_frame || frame >= end_frame() || person < 0) return out;
  const auto& f = frames[static_cast<size_t>(frame - first_frame)];
  if (static_cast<size_t>(person) < f.size() && f[static_cast<size_t>(person)].rows() == num_joints())
    out = f[static_cast<size_t>(person)];
  return out;
}

}  // namespace mvfit::offsets
