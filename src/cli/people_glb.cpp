#include "people_glb.hpp"

#include <cmath>

namespace mvcli {
namespace {
constexpr size_t kUpFrames = 10;  // TakeOutputs' count
}

PeopleGlb::PeopleGlb(const std::string& path, const mvfit_model* model, const std::string& up, double fps,
                     long first_frame)
    : model_(model), path_(path), fps_(fps), first_(first_frame) {
  if (up == "y" || up == "z") open(up == "z");
}

PeopleGlb::~PeopleGlb() = default;

void PeopleGlb::open(bool z_up) {
  mvfit_glb_options o = MVFIT_GLB_OPTIONS_INIT;
  o.fps = fps_;
  o.z_up = z_up ? 1 : 0;
  mvfit_glb_scene_writer* w = nullptr;
  check(mvfit_glb_scene_writer_new(&w, path_.c_str(), model_, &o), kOutput, path_);
  writer_.reset(w);
}

void PeopleGlb::write(int32_t id, Pose p) {
  mvfit_glb_scene_writer* w = writer_.get();
  auto it = last_.find(id);
  // Frames since the person's last fitted one hold its pose, so the animation
  // keeps the capture's timing.
  if (it != last_.end())
    for (long fr = it->second.frame + 1; fr < p.frame; ++fr)
      check(mvfit_glb_scene_writer_add(w, id, static_cast<size_t>(fr - first_), it->second.pose.data(),
                                       it->second.trans.data(), 1),
            kOutput, path_);
  check(mvfit_glb_scene_writer_add(w, id, static_cast<size_t>(p.frame - first_), p.pose.data(), p.trans.data(), 1),
        kOutput, path_);
  last_[id] = std::move(p);
}

void PeopleGlb::decide() {
  // The world direction of the model's up axis (the second column of
  // R(global orientation)), summed over the frames held.
  open(!held_.empty() && std::abs(up_z_) > std::abs(up_y_));
  for (auto& [id, p] : held_) write(id, std::move(p));
  held_.clear();
}

void PeopleGlb::add(int32_t id, const FrameResult& r) {
  if (!r.fitted) return;
  Pose p{r.params.pose, r.params.trans, r.params.betas, r.frame};
  if (writer_) return write(id, std::move(p));
  if (!held_.empty() && held_.front().first != id) decide();  // the main person's frames are all in
  else {
    double R[9];
    check(mvfit_rotation_to_matrix(R, p.pose.data()), kInternal, "rotation");
    up_y_ += R[4];
    up_z_ += R[7];
    held_.emplace_back(id, std::move(p));
    if (held_.size() >= kUpFrames) decide();
    return;
  }
  write(id, std::move(p));
}

void PeopleGlb::finish() {
  if (!writer_) decide();
  if (last_.empty()) return;
  for (const auto& [id, p] : last_)
    check(mvfit_glb_scene_writer_set_shape(writer_.get(), id, p.betas.data(), p.betas.size()), kOutput, path_);
  check(mvfit_glb_scene_writer_finish(writer_.get()), kOutput, path_);
}

}  // namespace mvcli
