// What a final frame's outputs need, from its fit result (never a second
// evaluation of the body: joints and keypoints as the fit computed them, the
// mesh only for --meshes and --overlays), and its per-frame files. Thread-safe:
// the pool's workers emit frames in parallel when there is no refinement.
#pragma once

#include <memory>

#include "body.hpp"
#include "overlays.hpp"
#include "pipeline.hpp"
#include "writers.hpp"

namespace mvcli {

class FrameEmitter {
 public:
  FrameEmitter(const Capture& cap, const mvfit_rig* rig, const mvfit_layout* layout, const mvfit_model* model,
               const InputArgs& in, const OutputArgs& oa, const RunOptions& ro, const OutputDir& out);
  ~FrameEmitter();
  // Fills r's evaluated fields (params, joints, keypoints, markers, errors)
  // and writes its per-frame files (keypoints3d/, frames/, smpl/, meshes/,
  // overlays/). The folders must exist (make_folders).
  void emit(FrameResult& r) const;
  // Creates the per-frame output folders (before workers write into them).
  void make_folders() const;

 private:
  void evaluate(FrameResult& r) const;
  const Capture& cap_;
  const mvfit_rig* rig_;
  const mvfit_layout* layout_;
  const mvfit_model* model_;
  const InputArgs& in_;
  const OutputArgs& oa_;
  const RunOptions& ro_;
  const OutputDir& out_;
  BodyEval body_;  // faces and skeleton edges for meshes and overlays
  EasyMocapBody body_kind_;  // smpl/*.json's flavour
  std::unique_ptr<Overlays> overlays_;
};

}  // namespace mvcli
