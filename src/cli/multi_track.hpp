// The multi-person path's people (multi.cpp): every detection of the capture
// through mvfit_tracker (association across views, tracking with ids), read a
// range of frames at a time, the tracker's frames released as each range is
// done; what is kept per tracked person is which detection it was in every
// view of every frame (4 bytes per view and frame), so memory does not grow
// with the keypoints of the take. Each person's frames are then served to the
// pipeline from the files, range by range (Capture::source).
#pragma once

#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "pipeline.hpp"

namespace mvcli {

struct Person {
  int32_t id = -1;
  size_t observed = 0;       // frames it was observed in
  size_t first = 0;          // its first frame, in the take's frames
  std::vector<int32_t> det;  // [frame - first][view]: its detection in that view, -1: none
  Capture cap;               // frame_numbers: first .. last seen; frames served from det (serve())
  std::string folder;        // "" for the main person (top level), else people/<id>
  Summary summary;
  std::vector<uint8_t> flags;  // per frame of cap, once fitted: kTriangulated | kFitted
  // With --overlays: every fitted frame's body (betas, pose, trans, model
  // keypoints, exact doubles) spooled to an unlinked temporary file, for the
  // overlays drawn once every person is done.
  std::shared_ptr<std::FILE> bodies;
  size_t body_sizes[4] = {0, 0, 0, 0};  // each record's betas, pose, trans, keypoints (values)
};
constexpr uint8_t kTriangulated = 1, kFitted = 2;

// Tracks every person in the take (streamed: the capture from open_capture).
// Sorted with the main person (observed in the most frames) first; --person ID
// keeps that one (exit kInput naming the ids when there is none); empty when
// nobody was tracked long enough for an id.
std::vector<Person> track_people(const FitArgs& a, const mvfit_rig* rig, const Capture& streamed, double fps);

// Sets p.cap.source: p's detections of frames [first, first + count) of its
// capture, read from streamed's index (thread-safe). p must not move after.
void serve(Person& p, const Capture& streamed, const InputArgs& in);

// Person p's detections in `seq` frame i (p's frame f): [view][keypoint][x, y, c].
std::vector<double> person_frame(const Person& p, mvfit_keypoint_sequence* seq, size_t i, size_t f);

}  // namespace mvcli
