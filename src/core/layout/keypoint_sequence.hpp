// Multi-view 2D keypoint observations as read from detector output: per frame,
// per camera, the candidate people (each K x [x, y, confidence], pixels).
// The readers in io/keypoints fill it; select_person (core/triangulate) turns a
// frame into one [view][keypoint][x, y, c] buffer for triangulation.
#pragma once

#include <string>
#include <vector>

namespace mvfit {

struct Person2D {
  std::vector<double> keypoints;  // K * 3, row-major [x, y, confidence]
  int id = -1;                    // detector's person id (-1 if none)
};

using ViewPeople = std::vector<Person2D>;  // candidates in one view of one frame

struct KeypointSequence {
  std::vector<std::string> cameras;   // one name per view (folder names)
  int num_keypoints = 0;              // K, the same for every person
  std::vector<long> frame_numbers;    // the number in the file names, ascending
  // people[f][v]: candidates of frame f in view v. An empty list is a missing
  // observation (no file, or nobody detected), never an error.
  std::vector<std::vector<ViewPeople>> people;

  int num_frames() const { return static_cast<int>(frame_numbers.size()); }
  int num_views() const { return static_cast<int>(cameras.size()); }
};

}  // namespace mvfit
