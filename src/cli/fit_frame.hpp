// One frame's body fit through mvfit/fit.h (sequence state lives in the fitter:
// warm start, shape held after the first frames).
#pragma once

#include <memory>
#include <vector>

#include "pipeline.hpp"

namespace mvcli {

class FrameFitter {
 public:
  FrameFitter(const mvfit_model* model, const mvfit_layout* layout, const mvfit_rig* rig,
              const InputArgs& in);
  ~FrameFitter();
  // Fits the frame whose 2D keypoints are kp2d ([view][keypoint][x, y, c]) and
  // whose triangulation is in r. Fills r.params, r.Rh, r.Th, r.stages; returns
  // false with r.skip_reason when the fitter could not fit it.
  bool fit(const std::vector<double>& kp2d, FrameResult& r);
  // The last fit's result (borrowed until the next fit), for the take refinement.
  const mvfit_fit_result* last() const;
  const mvfit_fitter* handle() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mvcli
