// take.glb of a multi-person run: one scene with a skinned body per person
// (mvfit_glb_scene_writer, mvfit/export.h), time 0 at the take's first frame.
// Each person is shown from its first fitted frame to its last, a frame it was
// not fitted in holding the pose before it (as a single person's take.glb),
// and hidden in every other frame; its shape is its last fitted frame's (the
// take's). Frames come person by person, the main person first, each person's
// in frame order. The world's up axis is --up's, or decided on the main
// person's first fitted frames as TakeOutputs decides it for one person (those
// frames are held until then); else only the last fitted pose is held per person.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "pipeline.hpp"

namespace mvcli {

class PeopleGlb {
 public:
  // path: the scene's file; up: --up (auto, y, z); first_frame: the take's first frame number.
  PeopleGlb(const std::string& path, const mvfit_model* model, const std::string& up, double fps, long first_frame);
  ~PeopleGlb();
  void add(int32_t id, const FrameResult& r);
  void finish();  // exit kOutput on failure; nothing is written when nobody was fitted

 private:
  struct Pose {
    std::vector<double> pose, trans, betas;
    long frame = 0;
  };
  void open(bool z_up);
  void write(int32_t id, Pose p);
  void decide();  // the up axis from what is held, then writes it
  struct WriterFree { void operator()(mvfit_glb_scene_writer* w) const { mvfit_glb_scene_writer_free(w); } };
  std::unique_ptr<mvfit_glb_scene_writer, WriterFree> writer_;
  const mvfit_model* model_;
  std::map<int32_t, Pose> last_;              // per person: the last fitted frame written
  std::vector<std::pair<int32_t, Pose>> held_;  // before the up axis is decided
  std::string path_;
  double fps_;
  long first_ = 0;
  double up_y_ = 0, up_z_ = 0;
};

}  // namespace mvcli
