// Folders of per-frame keypoint files, one folder per camera:
//  - Pose2Sim:  pose/cam01_json/cam01.0000.json, Static_cam_01.00000.json
//  - OpenPose:  <name>_000000000012_keypoints.json
//  - EasyMocap: annots/01/000000.json
// A file's frame number is the last run of digits in its name (without the
// .json extension). Frames are matched across cameras by that number; a camera
// lacking a frame's file contributes no people for it (a missing observation).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "core/layout/keypoint_sequence.hpp"
#include "io/keypoints/keypoint_json.hpp"

namespace mvfit::io {

// Frame number of a file name, or -1 if it has no digits.
long frame_number_of(const std::string& file_name);

// The .json files of a folder as (frame number, path), ascending by number.
// Errc::io (not a readable folder), Errc::nodata (no .json file), Errc::format (a
// .json file without a number, or two files with the same number).
std::vector<std::pair<long, std::string>> discover_frames(const std::string& dir);

// The camera folders under a root: its sub-folders holding .json files, sorted by
// name (cam01_json, cam02_json, ...). Errc::io / Errc::nodata (none found).
std::vector<std::string> discover_camera_dirs(const std::string& root);

// The frames of camera folders without their contents: what reading a range of
// them needs (file names kept compactly: one pool of names per camera).
class KeypointIndex {
 public:
  // Lists the folders (discover_frames) and settles K: expected_k > 0 fixes it;
  // 0 reads files, camera by camera, until someone is found (Errc::nodata if
  // nobody is detected anywhere).
  KeypointIndex(const std::vector<std::string>& dirs, int expected_k, KeypointFormat format);
  size_t num_frames() const { return frame_numbers_.size(); }
  size_t num_views() const { return dirs_.size(); }
  int num_keypoints() const { return k_; }
  long frame_number(size_t f) const { return frame_numbers_[f]; }
  // Frames [first, first + count) read into a sequence (its frame i is frame
  // first + i); a file's errors as read_keypoint_file's. Thread-safe.
  KeypointSequence read(size_t first, size_t count) const;

 private:
  std::string path(size_t frame, size_t view) const;  // "" if the camera lacks it
  std::vector<std::string> dirs_, cameras_;
  std::vector<long> frame_numbers_;
  std::vector<std::string> names_;                 // per view: file names, '\0'-separated
  std::vector<std::vector<uint32_t>> offset_;       // [view][frame] into names_, kNone if missing
  int k_ = 0;
  KeypointFormat format_;
};

// Reads every frame of every camera folder. expected_k > 0 fixes K (a file with
// another K is Errc::shape); 0 takes K from the first person found (Errc::nodata if
// nobody is detected anywhere). Camera names are the folder names.
KeypointSequence read_keypoint_folders(const std::vector<std::string>& dirs, int expected_k,
                                       KeypointFormat format);

}  // namespace mvfit::io
