// What the C shims of mvfit/keypoints.h share: the sequence handle and the
// argument checks (keypoints.cpp: files, sequences, selection; keypoint_index.cpp:
// indexes and selectors).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "core/layout/keypoint_sequence.hpp"
#include "core/triangulate/select_person.hpp"
#include "io/keypoints/keypoint_json.hpp"
#include "mvfit/keypoints.h"

struct mvfit_keypoint_sequence {
  mvfit::KeypointSequence seq;
};

namespace mvfit::capi {

struct ReadOpts {
  mvfit::io::KeypointFormat format = mvfit::io::KeypointFormat::automatic;
  int k = 0;
};

ReadOpts read_opts(const mvfit_keypoint_read_options* o);             // Errc::version / inval
// The camera folders of a read: Errc::inval on a NULL list, no cameras or a NULL entry.
std::vector<std::string> camera_dir_list(const char* const* camera_dirs, size_t num_cameras);
mvfit::SelectOptions select_opts(const mvfit_select_options* o);       // Errc::version / inval
const mvfit::KeypointSequence& seq_of(const mvfit_keypoint_sequence* s);  // Errc::inval on NULL
void check_frame(const mvfit::KeypointSequence& s, size_t frame);      // Errc::inval out of range
size_t frame_size(const mvfit::KeypointSequence& s);                   // views x K x 3
void check_capacity(size_t capacity, size_t need, const char* what);   // Errc::bufsize

}  // namespace mvfit::capi
