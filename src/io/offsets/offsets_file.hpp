// Offsets files ("mvfit-offsets-1") and joint-map files ("mvfit-joint-map-1"),
// JSON, described in docs/offsets.md. Readers throw mvfit::Error naming the
// file and the spot: io, format (syntax, structure, another format), truncated,
// missing (a required key), shape (a vector of the wrong size), nonfinite,
// units, notfound (an unknown SMPL joint name), inval (validate()).
#pragma once

#include <string>

#include "core/offsets/joint_map.hpp"
#include "core/offsets/offsets.hpp"

namespace mvfit::io {

offsets::Offsets parse_offsets(const std::string& text, const std::string& source);
std::string format_offsets(const offsets::Offsets& offsets);  // JSON text
offsets::Offsets read_offsets(const std::string& path);
void write_offsets(const std::string& path, const offsets::Offsets& offsets);  // Errc::io

offsets::JointMap parse_joint_map(const std::string& text, const std::string& source);
offsets::JointMap read_joint_map(const std::string& path);

}  // namespace mvfit::io
