// The realistic-motion benchmark's two halves, kept apart so that variants (a
// whole-take refinement, a 2D reprojection term) can be added by calling
// run_fit() with other options or by writing another fitting loop over the same
// captures:
//  1. make_captures(): held-out takes played on the embedded model with a body
//     shape each, the detector's 3D points (detector_points.hpp) seen by the rig
//     (exact, or through bench/accuracy's detector: noise, z-buffer occlusion,
//     outliers, left/right swaps).
//  2. run_fit(): each capture fitted frame by frame in sequence mode as the CLI
//     does (2D keypoints -> fit_2d, one fitter per take), with per-frame errors.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "capture.hpp"
#include "core/fit/fitter.hpp"
#include "core/layout/layout.hpp"
#include "core/take/take_options.hpp"
#include "core/model/model.hpp"
#include "takes.hpp"

namespace bench {

struct CaptureSpec {
  bool exact = false;      // true: the projections themselves, confidence 0.9, nothing hidden
  DetectorSpec detector;   // used when !exact
};

struct CaptureFrame {
  mvfit::MatX3 joints;       // 24 x 3 ground-truth model joints
  mvfit::MatX3 keypoints;    // K x 3 the detector's 3D points (layout order)
  std::vector<double> obs;   // [view][keypoint][x, y, c]
};

struct Capture {
  std::string take;
  std::vector<double> betas;  // the body shape playing it
  std::vector<CaptureFrame> frames;
};

struct CaptureTotals {
  Detector::Stats det;
  long frames = 0;
};

// shapes: body shapes; take t is played by shapes[t % shapes.size()].
std::vector<Capture> make_captures(const std::vector<Take>& takes, const std::vector<std::vector<double>>& shapes,
                                   const RigSpec& rig, const CaptureSpec& spec, uint64_t seed,
                                   CaptureTotals* totals, std::string* detector_notes = nullptr);

struct FitVariant {
  std::string name;
  mvfit::fit::FitOptions options;               // shape_frames 10 as the CLI
  std::shared_ptr<const mvfit::fit::PosePrior> prior;  // null: the fitter's default
  mvfit::fit::JointLimits limits = mvfit::fit::default_joint_limits();
  // true: the fit layout's hips and neck are the detector's own vertex means
  // (DetectorPoints::attach), an oracle without the keypoint-definition error.
  bool detector_layout = false;
  // The layout fitted (null: the built-in BODY_25), e.g. with other keypoint offsets.
  std::shared_ptr<const mvfit::Layout> layout;
  // Then the whole-take refinement of each capture (as `mvfit fit` by default).
  bool refine = false;
  mvfit::take::TakeOptions take;
};

// The body the takes are played on and fitted with: the embedded default, or the
// .npz that set_body_model() loaded (bench_mocap --model PATH, to compare bodies).
const mvfit::Model& body_model();
void set_body_model(const std::string& path);

// The CLI's options (mvfit fit: sequence mode, shape held after 10 frames).
mvfit::fit::FitOptions cli_options(bool robust);

struct FrameScore {
  bool ok = false;
  double joints_mm = 0;      // MPJPE over the 24 model joints
  double per_joint_mm[24] = {0};
  double pa_mm = 0;          // PA-MPJPE over the 24 joints
  double tri_mm = 0;         // triangulated keypoints vs the detector's 3D points
  double cpu_s = 0;          // thread CPU of fit_2d
  // For --diagnose (diagnose.hpp): per keypoint the triangulation's and the
  // fitted body's error against the detector's 3D points (NaN where missing),
  // the views the triangulation kept, and the fitted joints.
  std::vector<double> tri_kp_mm, fit_kp_mm;
  std::vector<uint64_t> view_mask;
  mvfit::MatX3 fit_joints;
};

// scores[capture][frame].
std::vector<std::vector<FrameScore>> run_fit(const std::vector<Capture>& captures, const RigSpec& rig,
                                             const FitVariant& variant);

}  // namespace bench
