// One frame's body fit through mvfit/fit.h. Sequence state lives in the
// fitter: warm start from its previous frame, the shape held after the first
// kShapeFrames fits.
#pragma once

#include <memory>
#include <vector>

#include "pipeline.hpp"

namespace mvcli {

// Fits averaged for the take's shape before it is held.
constexpr int kShapeFrames = 10;

class FrameFitter {
 public:
  FrameFitter(const mvfit_model* model, const mvfit_layout* layout, const InputArgs& in);
  ~FrameFitter();
  // Fits the frame whose triangulation is in r, against exactly the points the
  // outputs report. cold: start from the torso (both stages) instead of the
  // previous frame, keeping a held shape. Sets r.result (owned), r.stages and
  // r.fitted; false with r.skip_reason when the fitter could not fit it.
  bool fit(FrameResult& r, bool cold);
  // Successful fits so far; the shape is held once there were kShapeFrames.
  int fits() const;
  const mvfit_fitter* handle() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mvcli
