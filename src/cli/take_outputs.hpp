// The files that cover the whole take, fed frame by frame in frame order:
// take.glb (--export glb, the default), take.bvh (bvh), take.trc (trc: fitted
// keypoints and --markers for OpenSim) and csv/ (csv: triangulated keypoints,
// fitted keypoints, joints, markers). All are streamed through the library's
// writers, so memory does not grow with the take; the up axis and the take's
// shape are settled on the first fitted frames (a few frames are held back
// until then).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "pipeline.hpp"

namespace mvcli {

class TakeOutputs {
 public:
  TakeOutputs(const Capture& cap, const mvfit_layout* layout, const mvfit_model* model, const OutputArgs& oa,
              const RunOptions& ro, const OutputDir& out);
  ~TakeOutputs();
  void add(const FrameResult& r);  // every frame, in frame order
  // Writes what is left; call once after the last frame.
  void finish();
  // The world's up axis as decided (for the report): 'y' or 'z'.
  char up() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The exports --export and its shorthands ask for, checked (exit kUsage).
struct Exports {
  bool glb = true, bvh = false, trc = false, csv = false;
};
Exports parse_exports(const OutputArgs& oa);
// Every take-file option checked (--export, --bvh-units, --trc-units; exit
// kUsage), before anything is read.
void check_take_outputs(const OutputArgs& oa);

struct MarkersFree { void operator()(mvfit_marker_set* p) const { mvfit_marker_set_free(p); } };
using MarkersPtr = std::unique_ptr<mvfit_marker_set, MarkersFree>;
// --markers: a marker-set file for this model (null if path is empty); its
// names must not be the layout's keypoints' (take.trc holds both).
MarkersPtr load_markers(const std::string& path, const mvfit_model* model, const mvfit_layout* layout);

}  // namespace mvcli
