// One person's take through the steps of `mvfit fit` (src/cli/pipeline.cpp,
// src/cli/fit_frame.cpp, src/cli/refine.cpp): triangulation with the CLI's
// options, the sequence-mode fit of the triangulated keypoints (shape averaged
// over the first 10 frames, then held; warm starts), then the whole-take
// refinement (mvfit/take.h) with the 2D detections the triangulation kept.
// Keep in step with the CLI.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "capi.hpp"

namespace shelf {

struct PipelineOptions {
  std::string name;              // row label
  bool fit = true;               // false: triangulation only
  bool robust = true;            // `mvfit fit` (default) / `--no-robust`
  bool refine = true;            // `mvfit fit` (default) / `--no-refine`
  bool learn_offsets = false;    // `--learn-offsets` (MVFIT_TAKE_PARAM_LEARN_OFFSETS)
  double fps = 25;               // the take's frame rate (Shelf: 25 frames/s)
  const mvfit_layout* layout = nullptr;  // another layout than the data's (same keypoints), or null
  double min_confidence = 0.05;  // `--min-confidence` default
  double temporal_pose = 0, temporal_trans = 0;  // MVFIT_PARAM_TEMPORAL_POSE / _TRANS
  std::vector<std::pair<int, double>> take_params;  // MVFIT_TAKE_PARAM_* values other than the defaults
};

struct FrameOut {
  bool fitted = false;
  std::vector<double> tri;     // K x 3 triangulated keypoints, NaN where missing
  std::vector<double> points;  // (24 + K) x 3 reported points (joints, keypoints); empty if not fitted
  double pose[72] = {0};
};

class TakeRunner {
 public:
  TakeRunner(const mvfit_model* model, const mvfit_layout* layout, const mvfit_rig* rig, const PipelineOptions& o);
  // kp2d: [view][keypoint][x, y, c] of this person.
  FrameOut run(const std::vector<double>& kp2d);
  // A frame without this person (a gap for the take refinement).
  void skip();
  // With refinement: refines the whole take and replaces the fitted frames'
  // points and poses (frames[i] for the i-th run()/skip() call).
  void finish(std::vector<FrameOut>& frames);

 private:
  static constexpr int kMinKeypoints = 6;  // the CLI's pipeline.cpp
  PipelineOptions o_;
  size_t views_ = 0, k_ = 0;
  Triangulator tri_;
  Fitter fitter_;
  TakeH take_;
  const mvfit_layout* layout_ = nullptr;
};

// Offsets learned (mvfit_offsets_learn) from fitted frames paired with truth
// rows: truth[i] holds truth_names.size() x 3 values for frames[i].
Offsets learn_from(const mvfit_model* model, const mvfit_layout* layout, const mvfit_joint_map* map,
                   const std::vector<const FrameOut*>& frames, const std::vector<const double*>& truth,
                   const std::vector<std::string>& truth_names, bool median, const std::string& note);

}  // namespace shelf
