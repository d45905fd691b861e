#include "io/offsets/offsets_file.hpp"

#include <cmath>
#include <fstream>

#include "core/common/error.hpp"
#include "io/json_document.hpp"
#include "io/keypoints/keypoint_json.hpp"

namespace mvfit::io {

namespace {

using nlohmann::json;
using nlohmann::ordered_json;
using offsets::JointMap;
using offsets::Offset;
using offsets::Offsets;

constexpr const char* kOffsetsFormat = "mvfit-offsets-1";
constexpr const char* kMapFormat = "mvfit-joint-map-1";

const json& require(const json& o, const char* key, const std::string& where) {
  auto it = o.find(key);
  if (it == o.end()) fail(Errc::missing, where + ": no \"" + key + "\" key");
  return *it;
}

std::string string_at(const json& o, const char* key, const std::string& where, bool required) {
  auto it = o.find(key);
  if (it == o.end()) {
    if (required) fail(Errc::missing, where + ": no \"" + key + "\" key");
    return "";
  }
  if (!it->is_string()) fail(Errc::format, where + ": \"" + key + "\" is a " + it->type_name() + ", expected a string");
  return it->get<std::string>();
}

double finite_at(const json& o, const char* key, const std::string& where) {
  auto it = o.find(key);
  if (it == o.end()) return 0.0;
  if (!it->is_number()) fail(Errc::format, where + ": \"" + key + "\" is not a number");
  const double v = it->get<double>();
  if (!std::isfinite(v)) fail(Errc::nonfinite, where + ": \"" + key + "\" is not finite");
  return v;
}

void check_format(const json& doc, const char* expected, const std::string& source) {
  if (!doc.is_object()) fail(Errc::format, source + ": top level is a " + std::string(doc.type_name()) + ", expected an object");
  const std::string f = string_at(doc, "format", source, true);
  if (f != expected) fail(Errc::format, source + ": format '" + f + "', expected '" + expected + "'");
}

// Runs validate(x), its message prefixed with the file.
template <class T>
T validated(T x, const std::string& source) {
  try {
    offsets::validate(x);
  } catch (const Error& err) {
    fail(err.code(), source + ": " + err.what());
  }
  return x;
}

int smpl_joint(const std::string& name, const std::string& where) {
  return offsets::point_row(offsets::parse_point("joint:" + name, where), nullptr, where);
}

const json& list_at(const json& doc, const char* key, const std::string& source) {
  const json& l = require(doc, key, source);
  if (!l.is_array()) fail(Errc::format, source + ": \"" + key + "\" is a " + l.type_name() + ", expected a list");
  return l;
}

}  // namespace

Offsets parse_offsets(const std::string& text, const std::string& source) {
  const json doc = parse_json_document(text, source);
  check_format(doc, kOffsetsFormat, source);
  Offsets o;
  o.layout = string_at(doc, "layout", source, false);
  o.model = string_at(doc, "model", source, false);
  o.note = string_at(doc, "note", source, false);
  const std::string units = string_at(doc, "units", source, true);
  if (units != "m") fail(Errc::units, source + ": units '" + units + "' (offsets files are in metres, \"m\")");
  const json& list = list_at(doc, "offsets", source);
  for (size_t i = 0; i < list.size(); ++i) {
    const std::string where = source + ": offsets[" + std::to_string(i) + "]";
    const json& e = list[i];
    if (!e.is_object()) fail(Errc::format, where + " is not an object");
    Offset x;
    x.point = offsets::parse_point(string_at(e, "point", where, true), where);
    x.frame_joint = smpl_joint(string_at(e, "frame_joint", where, true), where + " frame_joint");
    const json& v = require(e, "offset", where);
    if (!v.is_array() || v.size() != 3) fail(Errc::shape, where + ": \"offset\" is not an [x, y, z] list");
    for (int c = 0; c < 3; ++c) {
      if (!v[c].is_number()) fail(Errc::shape, where + ": offset coordinate " + std::to_string(c) + " is not a number");
      x.offset[c] = v[c].get<double>();
    }
    if (auto it = e.find("samples"); it != e.end()) {
      if (!it->is_number_integer() || it->get<int64_t>() < 0)
        fail(Errc::format, where + ": \"samples\" is not a whole number >= 0");
      x.samples = it->get<int64_t>();
    }
    x.rms_before = finite_at(e, "rms_before", where);
    x.rms_after = finite_at(e, "rms_after", where);
    o.entries.push_back(x);
  }
  return validated(std::move(o), source);
}

std::string format_offsets(const Offsets& o) {
  offsets::validate(o);
  ordered_json doc{{"format", kOffsetsFormat}, {"units", "m"}, {"layout", o.layout}, {"model", o.model}, {"note", o.note}};
  ordered_json list = ordered_json::array();
  for (const Offset& e : o.entries)
    list.push_back({{"point", offsets::format_point(e.point)},
                    {"frame_joint", joint_name(e.frame_joint)},
                    {"offset", {e.offset.x(), e.offset.y(), e.offset.z()}},
                    {"samples", e.samples},
                    {"rms_before", e.rms_before},
                    {"rms_after", e.rms_after}});
  doc["offsets"] = list;
  return doc.dump(2) + "\n";
}

Offsets read_offsets(const std::string& path) { return parse_offsets(read_text_file(path), path); }

void write_offsets(const std::string& path, const Offsets& o) {
  const std::string text = format_offsets(o);
  std::ofstream out(path, std::ios::binary);
  out << text;
  out.close();
  if (!out) fail(Errc::io, path + ": cannot write the offsets file");
}

JointMap parse_joint_map(const std::string& text, const std::string& source) {
  const json doc = parse_json_document(text, source);
  check_format(doc, kMapFormat, source);
  JointMap m;
  m.name = string_at(doc, "name", source, false);
  if (m.name.empty()) m.name = source;
  const json& list = list_at(doc, "joints", source);
  for (size_t i = 0; i < list.size(); ++i) {
    const std::string where = source + ": joints[" + std::to_string(i) + "]";
    const json& e = list[i];
    if (!e.is_object()) fail(Errc::format, where + " is not an object");
    offsets::MapEntry x;
    x.truth = string_at(e, "truth", where, true);
    const bool single = e.contains("point"), midpoint = e.contains("midpoint");
    if (single == midpoint) fail(Errc::format, where + ": needs exactly one of \"point\" or \"midpoint\"");
    if (single) {
      x.points.push_back(offsets::parse_point(string_at(e, "point", where, true), where));
    } else {
      const json& pts = e["midpoint"];
      if (!pts.is_array() || pts.size() != 2 || !pts[0].is_string() || !pts[1].is_string())
        fail(Errc::shape, where + ": \"midpoint\" is not a list of two point names");
      for (int k = 0; k < 2; ++k) x.points.push_back(offsets::parse_point(pts[k].get<std::string>(), where));
    }
    m.entries.push_back(x);
  }
  return validated(std::move(m), source);
}

JointMap read_joint_map(const std::string& path) { return parse_joint_map(read_text_file(path), path); }

}  // namespace mvfit::io
