// Format detection, dispatch, units and file helpers of the calibration io.
#include "io/calib/calib.hpp"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "io/calib/detail.hpp"

namespace mvfit::calib {
namespace detail {

std::string read_text(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) fail(Errc::io, "cannot open '" + path + "'");
  std::ostringstream ss;
  ss << f.rdbuf();
  if (f.bad()) fail(Errc::io, "cannot read '" + path + "'");
  return ss.str();
}

void write_text(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  if (!f) fail(Errc::io, "cannot open '" + path + "' for writing");
  f << text;
  f.close();
  if (!f) fail(Errc::io, "cannot write '" + path + "'");
}

int whole(double v, const std::string& what) {
  if (!(v >= 0 && v <= 1e6) || v != std::floor(v))
    fail(Errc::inval, what + ": expected a whole number between 0 and 1000000");
  return static_cast<int>(v);
}

std::string num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  std::string s(buf);
  // Keep a decimal point so TOML reads a float, not an integer.
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

void set_distortion(Camera& cam, const std::vector<double>& c, bool fisheye,
                    const std::string& what) {
  cam.dist.fill(0);
  if (fisheye) {
    if (c.size() != 4)
      fail(Errc::shape, what + ": a fisheye camera needs 4 coefficients (k1..k4), found " +
                            std::to_string(c.size()));
    cam.model = Distortion::fisheye;
  } else {
    const size_t n = c.size();
    if (n != 4 && n != 5 && n != 8 && n != 12 && n != 14)
      fail(Errc::shape, what + ": expected 4, 5 or 8 OpenCV coefficients (k1 k2 p1 p2 [k3 [k4 k5 k6]]), found " +
                            std::to_string(n));
    for (size_t i = 8; i < n; ++i)
      if (c[i] != 0)
        fail(Errc::inval, what + ": thin-prism/tilt coefficients (beyond the 8th) are not supported");
    cam.model = Distortion::opencv;
  }
  for (size_t i = 0; i < c.size() && i < 8; ++i) cam.dist[i] = c[i];
  for (double v : cam.dist)
    if (!std::isfinite(v)) fail(Errc::nonfinite, what + ": coefficient is not finite");
  bool any = false;
  for (double v : cam.dist) any = any || v != 0;
  if (!any) cam.model = Distortion::none;
}

Rig finish(std::vector<Camera> cams, double format_scale, const LoadOptions& options,
           const std::string& origin) {
  if (cams.empty()) fail(Errc::missing, origin + ": no cameras found");
  const double scale = options.units_to_metres > 0 ? options.units_to_metres
                       : format_scale > 0          ? format_scale
                                                   : 1.0;
  const bool check = !(options.units_to_metres > 0) && !(format_scale > 0);
  Rig rig;
  for (auto& c : cams) {
    c.t *= scale;
    if (check && c.t.allFinite() && c.centre().norm() > 100.0)
      fail(Errc::units, origin + ": camera '" + c.name + "' is " +
                            std::to_string(c.centre().norm()) +
                            " from the origin; the file is taken to be in metres, so this looks like "
                            "millimetres or centimetres: give units_to_metres (e.g. 0.001)");
    try {
      rig.add(std::move(c));
    } catch (const Error& e) {
      fail(e.code(), origin + ": " + e.what());
    }
  }
  return rig;
}

}  // namespace detail

namespace {
bool starts_with_at(const std::string& s, size_t i, const char* p) {
  return s.compare(i, std::char_traits<char>::length(p), p) == 0;
}
}  // namespace

Format detect(const std::string& text, const std::string& origin) {
  size_t i = 0;
  if (text.size() >= 3 && static_cast<unsigned char>(text[0]) == 0xEF &&
      static_cast<unsigned char>(text[1]) == 0xBB && static_cast<unsigned char>(text[2]) == 0xBF)
    i = 3;  // UTF-8 byte-order mark
  while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
  if (i >= text.size()) fail(Errc::format, origin + ": file is empty");
  if (text[i] == '<') return Format::qualisys;
  if (text[i] == '{') return Format::json;
  if (starts_with_at(text, i, "%YAML") || text.find("!!opencv-matrix") != std::string::npos)
    return Format::yaml;
  // TOML: a [table] header or key = value at the start of some line.
  std::istringstream ss(text.substr(i));
  std::string line;
  int yaml_like = 0;
  while (std::getline(ss, line)) {
    size_t j = line.find_first_not_of(" \t");
    if (j == std::string::npos || line[j] == '#') continue;
    if (line[j] == '[') return Format::toml;
    const size_t eq = line.find('='), colon = line.find(':');
    if (eq != std::string::npos && (colon == std::string::npos || eq < colon)) return Format::toml;
    if (colon != std::string::npos || line[j] == '-') ++yaml_like;
    if (yaml_like > 0) return Format::yaml;
  }
  fail(Errc::format, origin + ": not a calibration file mvfit knows (TOML, YAML, Qualisys XML or JSON)");
}

Rig parse(const std::string& text, const std::string& origin, const LoadOptions& options) {
  const Format f = options.format == Format::autodetect ? detect(text, origin) : options.format;
  double scale = 0;
  std::vector<Camera> cams;
  switch (f) {
    case Format::toml: cams = detail::parse_toml(text, origin, &scale); break;
    case Format::json: cams = detail::parse_json(text, origin, &scale); break;
    case Format::qualisys: cams = detail::parse_qualisys(text, origin, &scale); break;
    case Format::yaml: cams = detail::parse_yaml(text, origin, "", "", &scale); break;
    default: fail(Errc::inval, "unknown calibration format");
  }
  return detail::finish(std::move(cams), scale, options, origin);
}

Rig load(const std::string& path, const LoadOptions& options) {
  const std::string text = detail::read_text(path);
  const Format f = options.format == Format::autodetect ? detect(text, path) : options.format;
  if (f == Format::yaml && !detail::yaml_has_extrinsics(text, path)) {
    // An intri.yml alone: its extri.yml sits beside it (EasyMocap's layout).
    const size_t slash = path.find_last_of('/');
    const std::string dir = slash == std::string::npos ? "" : path.substr(0, slash + 1);
    for (const char* name : {"extri.yml", "extri.yaml"}) {
      std::ifstream probe(dir + name);
      if (probe) return load_yaml_pair(path, dir + name, options);
    }
    fail(Errc::missing, path + ": YAML holds no extrinsics (R_/Rot_, T_) and there is no extri.yml beside it");
  }
  LoadOptions o = options;
  o.format = f;
  return parse(text, path, o);
}

Rig load_yaml_pair(const std::string& intri_path, const std::string& extri_path,
                   const LoadOptions& options) {
  const std::string intri = detail::read_text(intri_path);
  const std::string extri = detail::read_text(extri_path);
  double scale = 0;
  auto cams = detail::parse_yaml(intri, intri_path, extri, extri_path, &scale);
  return detail::finish(std::move(cams), scale, options, intri_path);
}

void save(const Rig& rig, const std::string& path, Format format) {
  if (format == Format::autodetect) {
    auto ends = [&](const char* e) {
      const std::string s(e);
      return path.size() >= s.size() && path.compare(path.size() - s.size(), s.size(), s) == 0;
    };
    if (ends(".toml")) format = Format::toml;
    else if (ends(".yml") || ends(".yaml")) format = Format::yaml;
    else if (ends(".json")) format = Format::json;
    else fail(Errc::inval, "cannot tell the format of '" + path + "' from its extension (.toml, .yml, .yaml, .json)");
  }
  switch (format) {
    case Format::toml: detail::write_text(path, write_toml(rig)); return;
    case Format::yaml: detail::write_text(path, write_yaml(rig)); return;
    case Format::json: detail::write_text(path, write_json(rig)); return;
    case Format::qualisys: fail(Errc::inval, "writing Qualisys .qca files is not supported");
    default: fail(Errc::inval, "unknown calibration format");
  }
}

void save_yaml_pair(const Rig& rig, const std::string& intri_path, const std::string& extri_path) {
  detail::write_text(intri_path, write_yaml(rig, YamlPart::intrinsics));
  detail::write_text(extri_path, write_yaml(rig, YamlPart::extrinsics));
}

}  // namespace mvfit::calib
