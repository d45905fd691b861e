// Runs the fitting variants of the paper's Table 1 on synthetic captures and
// collects per-frame accuracy and timing against the ground truth.
#pragma once

#include <string>
#include <vector>

#include "capture.hpp"
#include "core/fit/options.hpp"

namespace bench {

struct Variant {
  std::string name;
  mvfit::fit::FitOptions options;
  bool sequence = false;  // frames of a motion fitted in order by one fitter (warm start, held shape)
};

// The five rows: unweighted DLT + stage 2; weighted DLT + stage 2; weighted +
// BOC + stage 2; + robust triangulation; + sequence mode. shape_frames: frames
// averaged for the held shape in sequence mode.
std::vector<Variant> table1_variants(int shape_frames);

struct FrameOut {
  bool ok = false;          // the fit ran and both stages were usable
  double joints_mm = 0;     // MPJPE of the 24 model joints
  double keypoints_mm = 0;  // MPJPE of the layout keypoints
  double pa_mm = 0;         // PA-MPJPE of the 24 joints
  double vertex_mm = 0;     // mean per-vertex error
  double tri_mm = 0;        // triangulated keypoints vs truth (those triangulated)
  double tri_share = 0;     // share of keypoints triangulated
  double cpu_s = 0;         // thread CPU time of fit_2d (triangulation + fit)
  double tri_s = 0, s1_s = 0, s2_s = 0;  // wall-clock per step
  int it1 = 0, it2 = 0;
  bool ran1 = false, warm = false, restarted = false;
};

struct Condition {
  std::string key;  // "s2g"
  DetectorSpec detector;
};

// results[variant][motion] = frames.
using Results = std::vector<std::vector<std::vector<FrameOut>>>;

struct CaptureStats {
  Detector::Stats det;
  long frames = 0;
};

// Generates each motion (frames per motion) for the rig and detector spec,
// then fits it with every variant. Progress goes to stderr.
Results run_condition(const RigSpec& rig, const Condition& cond, const std::vector<Variant>& variants,
                      int frames, uint64_t seed, CaptureStats* stats);

}  // namespace bench
