// The fit / triangulate pipeline shared by `mvfit fit`, `mvfit triangulate` and
// `mvfit demo`: a capture in memory -> per-frame results -> files.
//
// Frames are triangulated and fitted in parallel (fit_pool.hpp: chunks of the
// take, each on its own warm-started fitter once the shape is held), refined
// in windows (refine.hpp) and handed on in frame order; what is written per
// frame is written as soon as a frame is final (frame_eval.hpp), what covers
// the take (take.glb, .bvh, .trc, CSV, the report) is streamed in frame order
// (take_outputs.hpp, report.hpp), so memory is bounded by the refinement
// window, not by the take.
#pragma once

#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "body.hpp"
#include "commands.hpp"
#include "output_dir.hpp"
#include "running_median.hpp"
#include "util.hpp"

namespace mvcli {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Multi-view 2D keypoints of one person, views in the rig's camera order.
struct Capture {
  std::vector<std::string> cameras;       // rig camera names
  std::vector<std::string> folders;       // keypoint folder of each camera
  std::string matched_by;                 // "name" or "order"
  int num_keypoints = 0;
  std::string layout_name;
  std::vector<long> frame_numbers;
  // Read whole: per frame [view][keypoint][x, y, c]. Streamed (frame_source.hpp):
  // empty; frame f is the index's frame index_first + f.
  std::vector<std::vector<double>> kp2d;
  std::shared_ptr<mvfit_keypoint_index> index;
  size_t index_first = 0;
  // Or (no kp2d, no index) served by a function: frames [first, first + count),
  // each [view][keypoint][x, y, c] - the multi-person path's one tracked person,
  // read range by range (multi_track.hpp). Called from the pool's threads.
  std::function<std::vector<std::vector<double>>(size_t first, size_t count)> source;
  // Streamed only: a frame with several people in a view stops the pipeline
  // (CrowdedCapture) - `mvfit fit --person all` fits a one-person capture on
  // the single-person path while it reads it, without a first pass to count
  // its people.
  bool single_only = false;
};

// Thrown by the pipeline's reading for a Capture::single_only with a crowded frame.
struct CrowdedCapture : CliError {
  CrowdedCapture() : CliError(kInternal, "several people in a view of a one-person run") {}
};

// --keypoints' camera folders matched to the rig's cameras (cap gets cameras,
// folders, matched_by, num_keypoints). Exit kInput naming the folder at fault.
void match_keypoint_folders(const InputArgs& in, const mvfit_rig* rig, const mvfit_layout* layout, Capture& cap);
// Exit kInput for a reading error rc (a wrong --layout named for MVFIT_ESHAPE).
void check_read(int rc, const InputArgs& in, const Capture& cap);

struct SequenceFree {
  void operator()(mvfit_keypoint_sequence* s) const;
};
using SequencePtr = std::unique_ptr<mvfit_keypoint_sequence, SequenceFree>;

struct StageDiag {
  std::string name, status;
  int iterations = 0;
  double time_ms = 0;
  std::vector<std::pair<std::string, double>> energies;
};

struct ResultFree { void operator()(mvfit_fit_result* p) const { mvfit_fit_result_free(p); } };
using ResultPtr = std::unique_ptr<mvfit_fit_result, ResultFree>;

struct FrameResult {
  size_t index = 0;                        // in the capture
  long frame = 0;                          // file frame number
  bool fitted = false;
  std::string skip_reason;                 // why it was not fitted
  std::vector<double> points3d;            // K x 3, NaN where missing
  std::vector<mvfit_triangulated_info> tri;
  int triangulated = 0;                    // keypoints with status OK
  std::vector<double> kp2d;                // the detections, [view][keypoint][x, y, c]
  ResultPtr result;                        // the fit: per-frame, then refined; null if not fitted
  bool shape_final = false;                // the shape is the take's (held or refined)
  // From the result (frame_eval.cpp):
  Params params;
  double Rh[3] = {0, 0, 0}, Th[3] = {0, 0, 0};
  std::vector<double> joints, model_kp;    // J x 3 (the model's joints), K x 3 (after --offsets)
  std::vector<double> markers;             // M x 3 with --markers
  std::vector<StageDiag> stages;
  double reproj_px = kNaN;                 // median over views x keypoints
  double mpjpe_tri_mm = kNaN;              // mean |model keypoint - triangulation|
  std::vector<double> reproj_cam_px;       // per camera: median over its keypoints (NaN: none)
  std::vector<double> kp_err_mm;           // per keypoint: |model - triangulation| (NaN: either missing)
  std::vector<double> kp_reproj_px;        // per keypoint: median over views (NaN: none)
};

struct RunOptions {
  bool fit = true;  // false: triangulation only
  double fps = 30;
  const char* images = nullptr;  // --images root, or null
  const mvfit_offsets* offsets = nullptr;  // --offsets: applied to the reported joints and keypoints
  std::string offsets_path;
  const mvfit_marker_set* markers = nullptr;  // --markers
  std::string command = "fit";
  double read_seconds = 0;  // reading the keypoints, before the pipeline (in the speed)
  // Called on every final frame in frame order (the demo's accuracy).
  std::function<void(const FrameResult&)> observe;
};

// Per part of a whole-body layout (mvfit_keypoint_part): the median over the
// fitted frames of the mean keypoint error to the triangulation.
struct PartSummary {
  std::string name;
  size_t keypoints = 0, attached = 0;  // attached: attached to the model and triangulated in some frame
  double median_mm = kNaN;
};

struct Summary {
  long frames = 0, fitted = 0, skipped = 0;
  double median_reproj_px = kNaN, median_mpjpe_tri_mm = kNaN, fps = 0, seconds = 0;
  int threads = 1;
  std::vector<PartSummary> parts;  // empty unless the layout has hand or face keypoints
};

// Triangulates (and fits) every frame, writing all outputs into out. keep (may
// be null) receives every final frame in frame order, without its fit result
// (params, joints and keypoints stay): memory then grows with the take.
Summary run_pipeline(const Capture& cap, const mvfit_rig* rig, const mvfit_layout* layout,
                     const mvfit_model* model, const InputArgs& in, const OutputArgs& oa,
                     const RunOptions& ro, OutputDir& out, std::vector<FrameResult>* keep);

void print_summary(const Summary& s, bool fit, const std::string& out);


}  // namespace mvcli
