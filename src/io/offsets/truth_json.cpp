// Ground truth as JSON (truth_io.hpp), and the format dispatch.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <limits>
#include <set>

#include "core/common/error.hpp"
#include "io/json_document.hpp"
#include "io/keypoints/keypoint_json.hpp"
#include "io/offsets/truth_io.hpp"

namespace mvfit::io {

namespace {

using nlohmann::json;
using offsets::Truth;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

const json& require(const json& doc, const char* key, const std::string& source) {
  auto it = doc.find(key);
  if (it == doc.end()) fail(Errc::missing, source + ": no \"" + key + "\" key");
  return *it;
}

std::vector<std::string> joint_names(const json& j, const std::string& source) {
  if (!j.is_array()) fail(Errc::format, source + ": \"joints\" is a " + std::string(j.type_name()) + ", expected a list of names");
  if (j.empty()) fail(Errc::shape, source + ": \"joints\" is empty");
  std::vector<std::string> names;
  std::set<std::string> seen;
  for (size_t i = 0; i < j.size(); ++i) {
    if (!j[i].is_string() || j[i].get<std::string>().empty())
      fail(Errc::format, source + ": joints[" + std::to_string(i) + "] is not a non-empty string");
    names.push_back(j[i].get<std::string>());
    check_name(names.back(), source + ": joints[" + std::to_string(i) + "]");
    if (!seen.insert(names.back()).second) fail(Errc::format, source + ": joint '" + names.back() + "' is listed twice");
  }
  return names;
}

// One person's joints: J rows of [x, y, z] (a null row: not annotated).
MatX3 person_points(const json& rows, size_t num_joints, double scale, const std::string& where) {
  if (!rows.is_array() || rows.size() != num_joints)
    fail(Errc::shape, where + " is " + (rows.is_array() ? "a list of " + std::to_string(rows.size()) : std::string("a ") + rows.type_name()) +
                          ", expected a list of " + std::to_string(num_joints) + " [x, y, z] rows (one per joint)");
  MatX3 p(static_cast<Eigen::Index>(num_joints), 3);
  for (size_t j = 0; j < num_joints; ++j) {
    const json& r = rows[j];
    const std::string at = where + " joint " + std::to_string(j);
    if (r.is_null()) {
      p.row(static_cast<Eigen::Index>(j)).setConstant(kNaN);
      continue;
    }
    if (!r.is_array() || r.size() != 3) fail(Errc::shape, at + " is not an [x, y, z] row");
    for (int c = 0; c < 3; ++c) {
      if (!r[c].is_number()) fail(Errc::shape, at + ": coordinate " + std::to_string(c) + " is a " + r[c].type_name() + ", expected a number");
      const double v = r[c].get<double>();
      if (!std::isfinite(v)) fail(Errc::nonfinite, at + ": coordinate " + std::to_string(c) + " is not finite");
      p(static_cast<Eigen::Index>(j), c) = v * scale;
    }
  }
  return p;
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

}  // namespace

double units_scale(const std::string& units, const std::string& where) {
  if (units == "m") return 1.0;
  if (units == "cm") return 0.01;
  if (units == "mm") return 0.001;
  fail(Errc::units, where + ": units '" + units + "' (expected m, cm or mm)");
}

void check_up(const std::string& up, const std::string& where) {
  static const std::set<std::string> ok = {"", "x", "y", "z", "+x", "+y", "+z", "-x", "-y", "-z"};
  if (!ok.count(up)) fail(Errc::format, where + ": up axis '" + up + "' (expected x, y or z, optionally signed)");
}

void check_name(const std::string& name, const std::string& where) {
  if (name.find('\0') != std::string::npos) fail(Errc::format, where + " holds a NUL character");
}

void check_truth_has_data(const Truth& t, const std::string& source) {
  for (const auto& f : t.frames)
    for (const auto& p : f)
      if (p.rows() > 0) return;
  fail(Errc::nodata, source + ": nobody is annotated in any of its " + std::to_string(t.frames.size()) + " frames");
}

Truth parse_truth_json(const std::string& text, const std::string& source) {
  const json doc = parse_json_document(text, source);
  if (!doc.is_object()) fail(Errc::format, source + ": top level is a " + std::string(doc.type_name()) + ", expected an object");
  Truth t;
  t.joints = joint_names(require(doc, "joints", source), source);
  const json& units = require(doc, "units", source);
  if (!units.is_string()) fail(Errc::units, source + ": \"units\" is not a string (m, cm or mm)");
  const double scale = units_scale(units.get<std::string>(), source);
  if (auto it = doc.find("up"); it != doc.end()) {
    if (!it->is_string()) fail(Errc::format, source + ": \"up\" is not a string");
    t.up = it->get<std::string>();
    check_up(t.up, source);
  }
  if (auto it = doc.find("first_frame"); it != doc.end()) {
    if (!it->is_number_integer()) fail(Errc::format, source + ": \"first_frame\" is not an integer");
    t.first_frame = it->get<int64_t>();
  }
  const json& frames = require(doc, "frames", source);
  if (!frames.is_array()) fail(Errc::format, source + ": \"frames\" is a " + std::string(frames.type_name()) + ", expected a list");
  if (frames.empty()) fail(Errc::nodata, source + ": \"frames\" is empty");
  // The last frame's number (first_frame + the count) must be an int64 too.
  if (t.first_frame > std::numeric_limits<int64_t>::max() - static_cast<int64_t>(frames.size()))
    fail(Errc::format, source + ": \"first_frame\" " + std::to_string(t.first_frame) + " is too large");
  t.frames.resize(frames.size());
  for (size_t f = 0; f < frames.size(); ++f) {
    const json& fr = frames[f];
    if (!fr.is_object()) fail(Errc::format, source + ": frames[" + std::to_string(f) + "] is a " + fr.type_name() + ", expected an object {person id: joints}");
    for (auto it = fr.begin(); it != fr.end(); ++it) {
      int p = t.find_person(it.key());
      if (p < 0) {
        check_name(it.key(), source + ": frames[" + std::to_string(f) + "]: a person id");
        t.people.push_back(it.key());
        p = static_cast<int>(t.people.size()) - 1;
      }
      auto& slot = t.frames[f];
      if (slot.size() <= static_cast<size_t>(p)) slot.resize(static_cast<size_t>(p) + 1);
      slot[static_cast<size_t>(p)] = person_points(it.value(), t.joints.size(), scale,
                                                   source + ": frames[" + std::to_string(f) + "][\"" + it.key() + "\"]");
    }
  }
  check_truth_has_data(t, source);
  return t;
}

Truth read_truth(const std::string& path, TruthFormat format) {
  if (format == TruthFormat::automatic) {
    const std::string l = lower(path);
    auto ends = [&](const char* e) { return l.size() >= std::strlen(e) && l.compare(l.size() - std::strlen(e), std::string::npos, e) == 0; };
    if (ends(".json")) format = TruthFormat::json;
    else if (ends(".csv")) format = TruthFormat::csv;
    else fail(Errc::format, path + ": cannot tell the ground-truth format from the name (expected .json or .csv)");
  }
  const std::string text = read_text_file(path);
  return format == TruthFormat::json ? parse_truth_json(text, path) : parse_truth_csv(text, path);
}

}  // namespace mvfit::io
