// take.glb of a multi-person run: one scene with a skinned body per person
// (mvfit_glb_scene_writer, mvfit/export.h), time 0 at the take's first frame.
// Each person is shown from its first fitted frame to its last, a frame it was
// not fitted in holding the pose before it (as a single person's take.glb),
// and hidden in every other frame; its shape is its last fitted frame's (the
// take's). Frames come person by person or interleaved, each person's in frame
// order; nothing but the last fitted pose is held per person.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "pipeline.hpp"

namespace mvcli {

class PeopleGlb {
 public:
  // path: the scene's file; first_frame: the take's first frame number.
  PeopleGlb(const std::string& path, const mvfit_model* model, bool z_up, double fps, long first_frame);
  ~PeopleGlb();
  void add(int32_t id, const FrameResult& r);
  void finish();  // exit kOutput on failure; nothing is written when nobody was fitted

 private:
  struct Held {
    std::vector<double> pose, trans, betas;
    long frame = 0;  // the last fitted frame's number
  };
  struct WriterFree { void operator()(mvfit_glb_scene_writer* w) const { mvfit_glb_scene_writer_free(w); } };
  std::unique_ptr<mvfit_glb_scene_writer, WriterFree> writer_;
  std::map<int32_t, Held> held_;
  std::string path_;
  long first_ = 0;
};

// The world's up axis of a multi-person take's scene: --up y|z, else from the
// main person's first fitted frames (its body's up direction), as
// TakeOutputs decides it for one person.
bool scene_z_up(const std::string& up, const std::vector<FrameResult>& main_person);

}  // namespace mvcli
