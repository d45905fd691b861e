#include "core/camera/rig.hpp"

#include "core/common/error.hpp"

namespace mvfit {

Rig::Rig(std::vector<Camera> cameras) {
  cameras_.reserve(cameras.size());
  for (auto& c : cameras) add(std::move(c));
}

void Rig::add(Camera cam) {
  validate(cam);
  if (find(cam.name) >= 0) fail(Errc::inval, "duplicate camera name '" + cam.name + "'");
  cameras_.push_back(std::move(cam));
}

const Camera& Rig::at(int i) const {
  if (i < 0 || i >= size())
    fail(Errc::inval, "camera index " + std::to_string(i) + " out of range (rig has " +
                          std::to_string(size()) + " cameras)");
  return cameras_[static_cast<size_t>(i)];
}

int Rig::find(const std::string& name) const {
  for (size_t i = 0; i < cameras_.size(); ++i)
    if (cameras_[i].name == name) return static_cast<int>(i);
  return -1;
}

}  // namespace mvfit
