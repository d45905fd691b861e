// The report of a take, written next to its outputs: report.html (one
// self-contained page: inline SVG charts, no scripts, no network) with the
// per-frame reprojection error of every camera, the error of every keypoint,
// fitted against triangulated keypoints, and the frames skipped and why; and
// the same numbers as report_frames.csv and report_keypoints.csv.
//
// Memory does not grow with the take: report_frames.csv is written a row per
// frame as the frames come, the charts keep at most kChartPoints buckets per
// line (ChartBuckets), the tables are sums per keypoint, medians per camera
// are bounded (RunningMedian) and the skipped frames are counted per reason.
#pragma once

#include <memory>
#include <string>

#include "pipeline.hpp"

namespace mvcli {

struct ReportInputs {
  std::string command, calib, keypoints, layout, model, offsets, markers;
  bool refine = false;
};

class Report {
 public:
  // Opens report_frames.csv in out (exit kOutput).
  Report(const Capture& cap, const mvfit_layout* layout, const ReportInputs& inputs, const OutputDir& out);
  ~Report();
  void add(const FrameResult& r);  // every frame, in frame order
  // up: the world's up axis ('y' or 'z') for the trajectories.
  // Once, after the last frame.
  void write(const OutputDir& out, const Summary& s, char up);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mvcli
