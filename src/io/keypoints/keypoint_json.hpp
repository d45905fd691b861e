// Readers for per-image 2D keypoint JSON files: OpenPose (`people[].pose_keypoints_2d`,
// a flat list of K x [x, y, confidence]) and EasyMocap annots (`annots[].keypoints`,
// K x [x, y, c], with `personID` and `bbox`). Every malformed input throws
// mvfit::Error with a precise code and a message naming the file and the spot:
//   io        - the file cannot be opened or read
//   format    - empty input, JSON syntax error, wrong document structure (top level,
//               `people`/`annots` not an array, a person not an object), negative
//               confidence
//   truncated - the JSON text ends early
//   missing   - `people` / `annots` / `pose_keypoints_2d` / `keypoints` absent
//   shape     - a keypoint array of the wrong type or size (not a multiple of 3, an
//               element not a number, or K different from expected_k)
//   nonfinite - an Inf value
// An empty `people` list is valid: nobody was detected.
#pragma once

#include <string>
#include <vector>

#include "core/layout/keypoint_sequence.hpp"

namespace mvfit::io {

enum class KeypointFormat : int { automatic = 0, openpose = 1, easymocap = 2 };

// expected_k > 0: every person must have that many keypoints; 0: any K, but the
// same for every person of the file. `source` names the input in messages.
std::vector<Person2D> parse_openpose(const std::string& text, const std::string& source,
                                     int expected_k);
std::vector<Person2D> parse_easymocap(const std::string& text, const std::string& source,
                                      int expected_k);
// Detects the format from the document (`people` -> OpenPose; `annots` or a top-level
// array -> EasyMocap) unless one is forced.
std::vector<Person2D> parse_keypoint_json(const std::string& text, const std::string& source,
                                          int expected_k, KeypointFormat format);

// Whole file into memory; Errc::io with the reason on failure.
std::string read_text_file(const std::string& path);

std::vector<Person2D> read_keypoint_file(const std::string& path, int expected_k,
                                         KeypointFormat format);

}  // namespace mvfit::io
