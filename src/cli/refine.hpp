// The whole-take refinement of `mvfit fit` (mvfit/take.h): per-frame fits go
// in as they are made; windows of them are refined and come back in frame
// order, so memory is bounded by the window, not the take.
#pragma once

#include <memory>
#include <vector>

#include "pipeline.hpp"

namespace mvcli {

class TakeRefiner {
 public:
  TakeRefiner(const mvfit_fitter* fitter, const mvfit_rig* rig, const InputArgs& in, double fps);
  ~TakeRefiner();
  // Adds the next frame: fit is its per-frame result (null if it was skipped);
  // kp2d its detections, masked to the views its triangulation used.
  void add(const mvfit_fit_result* fit, const std::vector<double>& kp2d);
  // Refines what is pending when a window is full (or, at the end, all of it);
  // returns how many more frames (from the oldest pending) are final.
  size_t step(bool end);
  // Replaces r's result by frame i's refined one (a fitted frame).
  void apply(size_t i, FrameResult& r);
  // Frames before `i` are no longer needed.
  void release(size_t i);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// kp2d with the confidence of every observation the triangulation did not use
// set to 0 (what the refinement's 2D term should see).
std::vector<double> masked_observations(const std::vector<double>& kp2d, const FrameResult& r, size_t views);

}  // namespace mvcli
