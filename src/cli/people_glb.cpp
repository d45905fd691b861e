#include "people_glb.hpp"

#include <cmath>

namespace mvcli {

PeopleGlb::PeopleGlb(const std::string& path, const mvfit_model* model, bool z_up, double fps, long first_frame)
    : path_(path), first_(first_frame) {
  mvfit_glb_options o = MVFIT_GLB_OPTIONS_INIT;
  o.fps = fps;
  o.z_up = z_up ? 1 : 0;
  mvfit_glb_scene_writer* w = nullptr;
  check(mvfit_glb_scene_writer_new(&w, path.c_str(), model, &o), kOutput, path);
  writer_.reset(w);
}

PeopleGlb::~PeopleGlb() = default;

void PeopleGlb::add(int32_t id, const FrameResult& r) {
  if (!r.fitted) return;
  auto it = held_.find(id);
  mvfit_glb_scene_writer* w = writer_.get();
  // Frames since the person's last fitted one hold its pose, so the animation
  // keeps the capture's timing.
  if (it != held_.end())
    for (long fr = it->second.frame + 1; fr < r.frame; ++fr)
      check(mvfit_glb_scene_writer_add(w, id, static_cast<size_t>(fr - first_), it->second.pose.data(),
                                       it->second.trans.data(), 1),
            kOutput, path_);
  check(mvfit_glb_scene_writer_add(w, id, static_cast<size_t>(r.frame - first_), r.params.pose.data(),
                                   r.params.trans.data(), 1),
        kOutput, path_);
  Held& h = held_[id];
  h.pose = r.params.pose;
  h.trans = r.params.trans;
  h.betas = r.params.betas;
  h.frame = r.frame;
}

void PeopleGlb::finish() {
  if (held_.empty()) return;
  for (const auto& [id, h] : held_)
    check(mvfit_glb_scene_writer_set_shape(writer_.get(), id, h.betas.data(), h.betas.size()), kOutput, path_);
  check(mvfit_glb_scene_writer_finish(writer_.get()), kOutput, path_);
}

bool scene_z_up(const std::string& up, const std::vector<FrameResult>& main_person) {
  if (up == "y" || up == "z") return up == "z";
  constexpr size_t kUpFrames = 10;  // TakeOutputs' count
  double y = 0, z = 0;
  size_t seen = 0;
  for (const FrameResult& r : main_person) {
    if (!r.fitted) continue;
    // The world direction of the model's up axis: the second column of
    // R(global orientation).
    double R[9];
    check(mvfit_rotation_to_matrix(R, r.params.pose.data()), kInternal, "rotation");
    y += R[4];
    z += R[7];
    if (++seen >= kUpFrames) break;
  }
  return seen > 0 && std::abs(z) > std::abs(y);
}

}  // namespace mvcli
