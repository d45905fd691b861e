// mvfit::Rig: an ordered set of uniquely named, validated cameras. Immutable once
// built (add() before sharing); const access is thread-safe.
#pragma once

#include <string>
#include <vector>

#include "core/camera/camera.hpp"

namespace mvfit {

class Rig {
 public:
  Rig() = default;
  explicit Rig(std::vector<Camera> cameras);  // validates each, names unique

  // Validates cam and appends it; Errc::inval if the name is already taken.
  void add(Camera cam);

  int size() const { return static_cast<int>(cameras_.size()); }
  bool empty() const { return cameras_.empty(); }
  const Camera& operator[](int i) const { return cameras_[static_cast<size_t>(i)]; }
  const Camera& at(int i) const;  // Errc::inval when out of range
  const std::vector<Camera>& cameras() const { return cameras_; }
  // Index of the camera called name, or -1.
  int find(const std::string& name) const;

 private:
  std::vector<Camera> cameras_;
};

}  // namespace mvfit
