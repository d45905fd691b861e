// Internal to io/keypoints: the checks every keypoint reader shares
// (keypoint_json.cpp defines them), each failing with the codes of
// keypoint_json.hpp and a message naming `where`.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/layout/keypoint_sequence.hpp"

namespace mvfit::io::detail {

const char* type_name(const nlohmann::json& j);
// A finite number (Errc::shape if not a number, nonfinite if Inf).
double number(const nlohmann::json& v, const std::string& where);
// K of one person against the layout's (expected_k > 0) and the file's first person's.
void check_k(int k, int expected_k, int& file_k, const std::string& where);
void check_conf(double c, const std::string& where);  // negative -> Errc::format
// An integer id under `key` (a number or a one-element array), or -1.
int person_id(const nlohmann::json& p, const char* key);

}  // namespace mvfit::io::detail

namespace mvfit::io {

// keypoint_mmpose.cpp: whether a document is MMPose predictions, and its one
// frame's people (a document of several frames is Errc::format).
bool looks_like_mmpose(const nlohmann::json& doc);
std::vector<Person2D> mmpose_people(const nlohmann::json& doc, const std::string& source, int expected_k);

}  // namespace mvfit::io
