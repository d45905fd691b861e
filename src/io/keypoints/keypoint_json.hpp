// Readers for per-image 2D keypoint JSON files: OpenPose (`people[].pose_keypoints_2d`,
// a flat list of K x [x, y, confidence]; with expected_k = 137, the
// BODY_25_HANDS_FACE layout, the hand_left / hand_right / face arrays are
// appended, an absent or empty one reading as undetected), EasyMocap annots
// (`annots[].keypoints`, K x [x, y, c], with `personID` and `bbox`) and MMPose /
// RTMPose predictions (`instance_info` or a top-level list of instances, each
// `keypoints` K x [x, y] and `keypoint_scores` K; keypoint_mmpose.cpp). Every malformed input throws
// mvfit::Error with a precise code and a message naming the file and the spot:
//   io        - the file cannot be opened or read
//   format    - empty input, JSON syntax error, wrong document structure (top level,
//               `people`/`annots` not an array, a person not an object), negative
//               confidence
//   truncated - the JSON text ends early
//   missing   - `people` / `annots` / `pose_keypoints_2d` / `keypoints` absent
//   shape     - a keypoint array of the wrong type or size (not a multiple of 3, an
//               element not a number, or K different from expected_k)
//   nonfinite - an Inf value, or a NaN / Infinity token (Python's json writes them)
// An empty `people` list is valid: nobody was detected.
#pragma once

#include <string>
#include <vector>

#include "core/layout/keypoint_sequence.hpp"

namespace mvfit::io {

enum class KeypointFormat : int { automatic = 0, openpose = 1, easymocap = 2, mmpose = 3 };

// One frame of a multi-frame file (MMPose's video output).
struct KeypointFrame {
  long frame = 0;  // frame_id (0 for a single image's file)
  std::vector<Person2D> people;
};

// expected_k > 0: every person must have that many keypoints; 0: any K, but the
// same for every person of the file. `source` names the input in messages.
std::vector<Person2D> parse_openpose(const std::string& text, const std::string& source,
                                     int expected_k);
std::vector<Person2D> parse_easymocap(const std::string& text, const std::string& source,
                                      int expected_k);
// Detects the format from the document (`people` -> OpenPose; `instance_info`, or a
// top-level array whose first element has `keypoint_scores` or `instances` ->
// MMPose; `annots` or another top-level array -> EasyMocap) unless one is forced.
// An MMPose file of several frames is Errc::format here (one file is one frame).
std::vector<Person2D> parse_keypoint_json(const std::string& text, const std::string& source,
                                          int expected_k, KeypointFormat format);

// Every frame of MMPose predictions (a single image's file is one frame 0);
// frame_ids must increase.
std::vector<KeypointFrame> parse_mmpose_frames(const std::string& text, const std::string& source,
                                               int expected_k);
std::vector<KeypointFrame> read_mmpose_frames(const std::string& path, int expected_k);

// Whole file into memory; Errc::io with the reason on failure.
std::string read_text_file(const std::string& path);

std::vector<Person2D> read_keypoint_file(const std::string& path, int expected_k,
                                         KeypointFormat format);

}  // namespace mvfit::io
