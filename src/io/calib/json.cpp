// mvfit's own calibration JSON (docs/calibration.md):
// {"format": "mvfit-calibration", "version": 1, "units": "m",
//  "cameras": [{"name", "size": [w, h], "K": 3x3, "distortion": {"model":
//  "none"|"opencv"|"fisheye", "coefficients": [...]}, "rotation": 3x3 or
//  "rodrigues": [3], "translation": [3]}]}
#include <nlohmann/json.hpp>

#include <cmath>

#include "core/camera/rotation.hpp"
#include "io/calib/detail.hpp"
#include "io/json_document.hpp"

namespace mvfit::calib::detail {
namespace {
using nlohmann::json;

const json& need(const json& o, const char* key, const std::string& who) {
  auto it = o.find(key);
  if (it == o.end()) fail(Errc::missing, who + ": missing key '" + key + "'");
  return *it;
}

double number(const json& n, const std::string& what) {
  if (!n.is_number()) fail(Errc::shape, what + ": expected a number, found " + std::string(n.type_name()));
  const double v = n.get<double>();
  if (!std::isfinite(v)) fail(Errc::nonfinite, what + ": value is not finite");
  return v;
}

std::vector<double> numbers(const json& n, const std::string& what, long size = -1) {
  if (!n.is_array()) fail(Errc::shape, what + ": expected an array of numbers, found " + std::string(n.type_name()));
  if (size >= 0 && static_cast<long>(n.size()) != size)
    fail(Errc::shape, what + ": expected " + std::to_string(size) + " numbers, found " + std::to_string(n.size()));
  std::vector<double> out;
  for (size_t i = 0; i < n.size(); ++i) out.push_back(number(n[i], what + "[" + std::to_string(i) + "]"));
  return out;
}

Eigen::Matrix3d mat3(const json& n, const std::string& what) {
  if (!n.is_array()) fail(Errc::shape, what + ": expected a 3x3 array, found " + std::string(n.type_name()));
  if (n.size() != 3) fail(Errc::shape, what + ": expected 3 rows, found " + std::to_string(n.size()));
  Eigen::Matrix3d M;
  for (int r = 0; r < 3; ++r) {
    auto row = numbers(n[static_cast<size_t>(r)], what + "[" + std::to_string(r) + "]", 3);
    for (int c = 0; c < 3; ++c) M(r, c) = row[static_cast<size_t>(c)];
  }
  return M;
}

Camera camera(const json& o, size_t index, const std::string& origin) {
  std::string who = origin + ": cameras[" + std::to_string(index) + "]";
  if (!o.is_object()) fail(Errc::shape, who + ": expected an object, found " + std::string(o.type_name()));
  Camera c;
  const json& name = need(o, "name", who);
  if (!name.is_string()) fail(Errc::shape, who + ".name: expected a string, found " + std::string(name.type_name()));
  c.name = name.get<std::string>();
  who += " ('" + c.name + "')";
  if (o.contains("size")) {
    auto s = numbers(o["size"], who + ".size", 2);
    if (s[0] < 0 || s[1] < 0 || s[0] != std::floor(s[0]) || s[1] != std::floor(s[1]) || s[0] > 1e6 || s[1] > 1e6)
      fail(Errc::inval, who + ".size: expected two non-negative whole numbers [width, height]");
    c.width = static_cast<int>(s[0]);
    c.height = static_cast<int>(s[1]);
  }
  const Eigen::Matrix3d K = mat3(need(o, "K", who), who + ".K");
  if (K(1, 0) != 0 || K(2, 0) != 0 || K(2, 1) != 0 || K(2, 2) != 1)
    fail(Errc::inval, who + ".K: expected [[fx, s, cx], [0, fy, cy], [0, 0, 1]]");
  c.fx = K(0, 0); c.skew = K(0, 1); c.cx = K(0, 2); c.fy = K(1, 1); c.cy = K(1, 2);
  if (o.contains("distortion")) {
    const json& d = o["distortion"];
    if (!d.is_object()) fail(Errc::shape, who + ".distortion: expected an object, found " + std::string(d.type_name()));
    const json& m = need(d, "model", who + ".distortion");
    if (!m.is_string()) fail(Errc::shape, who + ".distortion.model: expected a string");
    const std::string model = m.get<std::string>();
    if (model != "none") {
      if (model != "opencv" && model != "fisheye")
        fail(Errc::inval, who + ".distortion.model: '" + model + "' is not none, opencv or fisheye");
      set_distortion(c, numbers(need(d, "coefficients", who + ".distortion"), who + ".distortion.coefficients"),
                     model == "fisheye", who + ".distortion.coefficients");
    }
  }
  if (o.contains("rotation")) c.R = mat3(o["rotation"], who + ".rotation");
  else if (o.contains("rodrigues")) {
    auto r = numbers(o["rodrigues"], who + ".rodrigues", 3);
    c.R = rodrigues_to_matrix(Eigen::Vector3d(r[0], r[1], r[2]));
  } else fail(Errc::missing, who + ": missing key 'rotation' (or 'rodrigues')");
  auto t = numbers(need(o, "translation", who), who + ".translation", 3);
  c.t = Eigen::Vector3d(t[0], t[1], t[2]);
  return c;
}

}  // namespace

std::vector<Camera> parse_json(const std::string& text, const std::string& origin, double* unit_scale) {
  io::check_json_nesting(text, origin);
  json root;
  try {
    root = json::parse(text);
  } catch (const json::parse_error& e) {
    if (e.byte >= text.size() || std::string(e.what()).find("end of input") != std::string::npos)
      fail(Errc::truncated, origin + ": file ends early (" + e.what() + ")");
    fail(Errc::format, origin + ": JSON syntax error at byte " + std::to_string(e.byte) + ": " + e.what());
  } catch (const json::out_of_range&) {  // 1e400: nlohmann's number overflow
    fail(Errc::nonfinite, origin + ": a number overflows a double (not finite)");
  }
  if (!root.is_object()) fail(Errc::format, origin + ": expected a JSON object at the top level");
  if (root.contains("format") && root["format"] != "mvfit-calibration")
    fail(Errc::format, origin + ": \"format\" is not \"mvfit-calibration\"");
  if (root.contains("version") && root["version"] != 1)
    fail(Errc::format, origin + ": unsupported calibration JSON version (this mvfit reads version 1)");
  *unit_scale = 0;
  if (root.contains("units")) {
    const json& u = root["units"];
    if (!u.is_string()) fail(Errc::shape, origin + ": \"units\" must be a string (m, cm or mm)");
    const std::string s = u.get<std::string>();
    if (s == "m") *unit_scale = 1.0;
    else if (s == "cm") *unit_scale = 0.01;
    else if (s == "mm") *unit_scale = 0.001;
    else fail(Errc::units, origin + ": unknown units '" + s + "' (m, cm or mm)");
  }
  const json& cams = need(root, "cameras", origin);
  if (!cams.is_array()) fail(Errc::shape, origin + ": \"cameras\" must be an array, found " + std::string(cams.type_name()));
  std::vector<Camera> out;
  for (size_t i = 0; i < cams.size(); ++i) out.push_back(camera(cams[i], i, origin));
  if (out.empty()) fail(Errc::missing, origin + ": \"cameras\" is empty");
  return out;
}

std::string write_json(const Rig& rig) {
  json cams = json::array();
  for (const Camera& c : rig.cameras()) {
    json o;
    o["name"] = c.name;
    o["size"] = {c.width, c.height};
    o["K"] = {{c.fx, c.skew, c.cx}, {0.0, c.fy, c.cy}, {0.0, 0.0, 1.0}};
    json d;
    d["model"] = c.model == Distortion::none ? "none" : c.model == Distortion::opencv ? "opencv" : "fisheye";
    if (c.model == Distortion::opencv) d["coefficients"] = std::vector<double>(c.dist.begin(), c.dist.end());
    if (c.model == Distortion::fisheye) d["coefficients"] = std::vector<double>(c.dist.begin(), c.dist.begin() + 4);
    o["distortion"] = d;
    o["rotation"] = {{c.R(0, 0), c.R(0, 1), c.R(0, 2)}, {c.R(1, 0), c.R(1, 1), c.R(1, 2)}, {c.R(2, 0), c.R(2, 1), c.R(2, 2)}};
    o["translation"] = {c.t.x(), c.t.y(), c.t.z()};
    cams.push_back(o);
  }
  json root;
  root["format"] = "mvfit-calibration";
  root["version"] = 1;
  root["units"] = "m";
  root["cameras"] = cams;
  return root.dump(2) + "\n";
}

}  // namespace mvfit::calib::detail

namespace mvfit::calib {
std::string write_json(const Rig& rig) { return detail::write_json(rig); }
}  // namespace mvfit::calib
