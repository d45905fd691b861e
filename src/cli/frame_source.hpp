// A capture's frames as the pipeline consumes them: each fit-pool worker reads
// its own ranges of frames from the keypoint index (mvfit_keypoint_index_read)
// and chooses the person in them with its own selector, which also hands over
// the chosen views' triangulation (the pool does not triangulate again). A
// capture read whole (Capture::kp2d) or served by Capture::source (the
// multi-person path: one tracked person's detections) is taken as is.
//
// The person: a frame where every view holds one detection at most is chosen
// on its own (no one to tell apart); a frame with several people in a view is
// tracked from the last frame where someone was found. That state crosses
// range boundaries (Track): a range that needs it waits for the range before.
#pragma once

#include <functional>
#include <memory>
#include <vector>

#include "pipeline.hpp"

namespace mvcli {

// One frame's input.
struct FrameInput {
  std::vector<double> kp2d;  // [view][keypoint][x, y, c]
  bool triangulated = false;  // points3d / tri hold the pool's triangulation already
  std::vector<double> points3d;
  std::vector<mvfit_triangulated_info> tri;
};

// The person where one was last found (tracking across ranges).
struct Track {
  bool found = false;
  std::vector<double> points;  // K x 3, NaN where missing
};

class FrameReader {
 public:
  FrameReader(const Capture& cap, const mvfit_rig* rig, const InputArgs& in);
  ~FrameReader();
  // Reads capture frames [first, first + count) and chooses the person where
  // no earlier frame is needed.
  void load(size_t first, size_t count);
  // Chooses the rest in frame order; start() gives the state before `first`
  // and is called only if needed (it may block). Returns the state after.
  Track select(const std::function<Track()>& start);
  FrameInput take(size_t i);  // frame first + i (once)

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Opens --keypoints for streaming: folders matched to the rig's cameras, the
// frames of --frames listed (exit kInput naming what is wrong).
Capture open_capture(const InputArgs& in, const mvfit_rig* rig, const mvfit_layout* layout);

}  // namespace mvcli
