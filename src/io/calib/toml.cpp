// Pose2Sim / aniposelib TOML: one table per camera ([cam_01] ...), [metadata]
// ignored. Keys: name, size [w, h], matrix (3x3), distortions, rotation
// (Rodrigues, world -> camera), translation (metres), fisheye (bool).
#include <toml++/toml.h>

#include <algorithm>
#include <cmath>

#include "core/camera/rotation.hpp"
#include "io/calib/detail.hpp"

namespace mvfit::calib::detail {
namespace {

const char* type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::table: return "a table";
    case toml::node_type::array: return "an array";
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a float";
    case toml::node_type::boolean: return "a boolean";
    default: return "a date/time";
  }
}

double number(const toml::node& n, const std::string& what) {
  if (!n.is_number()) fail(Errc::shape, what + ": expected a number, found " + type_name(n));
  const double v = n.value<double>().value_or(NAN);
  if (!std::isfinite(v)) fail(Errc::nonfinite, what + ": value is not finite");
  return v;
}

std::vector<double> numbers(const toml::node& n, const std::string& what) {
  const toml::array* a = n.as_array();
  if (!a) fail(Errc::shape, what + ": expected an array of numbers, found " + type_name(n));
  std::vector<double> out;
  for (size_t i = 0; i < a->size(); ++i)
    out.push_back(number(*a->get(i), what + "[" + std::to_string(i) + "]"));
  return out;
}

std::vector<double> vec(const toml::node& n, size_t size, const std::string& what) {
  auto v = numbers(n, what);
  if (v.size() != size)
    fail(Errc::shape, what + ": expected " + std::to_string(size) + " numbers, found " + std::to_string(v.size()));
  return v;
}

Eigen::Matrix3d mat3(const toml::node& n, const std::string& what) {
  const toml::array* a = n.as_array();
  if (!a) fail(Errc::shape, what + ": expected a 3x3 array of numbers, found " + type_name(n));
  if (a->size() != 3) fail(Errc::shape, what + ": expected 3 rows, found " + std::to_string(a->size()));
  Eigen::Matrix3d M;
  for (int r = 0; r < 3; ++r) {
    auto row = vec(*a->get(static_cast<size_t>(r)), 3, what + "[" + std::to_string(r) + "]");
    for (int c = 0; c < 3; ++c) M(r, c) = row[static_cast<size_t>(c)];
  }
  return M;
}

const toml::node& need(const toml::table& t, const char* key, const std::string& who) {
  const toml::node* n = t.get(key);
  if (!n) fail(Errc::missing, who + ": missing key '" + key + "'");
  return *n;
}

Camera camera(const toml::table& t, const std::string& key, const std::string& who) {
  Camera c;
  c.name = key;
  if (const toml::node* n = t.get("name")) {
    if (!n->is_string()) fail(Errc::shape, who + ".name: expected a string, found " + type_name(*n));
    c.name = n->value<std::string>().value_or(key);
  }
  if (const toml::node* n = t.get("size")) {
    auto s = vec(*n, 2, who + ".size");
    if (s[0] < 0 || s[1] < 0 || s[0] != std::floor(s[0]) || s[1] != std::floor(s[1]) || s[0] > 1e6 || s[1] > 1e6)
      fail(Errc::inval, who + ".size: expected two non-negative whole numbers [width, height]");
    c.width = static_cast<int>(s[0]);
    c.height = static_cast<int>(s[1]);
  }
  const Eigen::Matrix3d K = mat3(need(t, "matrix", who), who + ".matrix");
  if (K(1, 0) != 0 || K(2, 0) != 0 || K(2, 1) != 0 || K(2, 2) != 1)
    fail(Errc::inval, who + ".matrix: expected [[fx, s, cx], [0, fy, cy], [0, 0, 1]]");
  c.fx = K(0, 0);
  c.skew = K(0, 1);
  c.cx = K(0, 2);
  c.fy = K(1, 1);
  c.cy = K(1, 2);
  bool fisheye = false;
  if (const toml::node* n = t.get("fisheye")) {
    if (!n->is_boolean()) fail(Errc::shape, who + ".fisheye: expected a boolean, found " + type_name(*n));
    fisheye = n->value<bool>().value_or(false);
  }
  set_distortion(c, numbers(need(t, "distortions", who), who + ".distortions"), fisheye,
                 who + ".distortions");
  const toml::node& rot = need(t, "rotation", who);
  const toml::array* ra = rot.as_array();
  if (ra && ra->size() == 3 && ra->get(0)->is_array())
    c.R = mat3(rot, who + ".rotation");  // a 3x3 matrix is accepted too
  else {
    auto r = vec(rot, 3, who + ".rotation");
    c.R = rodrigues_to_matrix(Eigen::Vector3d(r[0], r[1], r[2]));
  }
  auto tr = vec(need(t, "translation", who), 3, who + ".translation");
  c.t = Eigen::Vector3d(tr[0], tr[1], tr[2]);
  return c;
}

}  // namespace

std::vector<Camera> parse_toml(const std::string& text, const std::string& origin, double* unit_scale) {
  *unit_scale = 0;  // Pose2Sim writes metres
  toml::table root;
  try {
    root = toml::parse(text, origin);
  } catch (const toml::parse_error& e) {
    const auto& b = e.source().begin;
    const std::string where = origin + ":" + std::to_string(b.line) + ":" + std::to_string(b.column);
    const std::string desc(e.description());
    // toml++ reports running out of input as end-of-file.
    if (desc.find("end-of-file") != std::string::npos || desc.find("EOF") != std::string::npos)
      fail(Errc::truncated, where + ": file ends early (" + desc + ")");
    fail(Errc::format, where + ": TOML syntax error: " + desc);
  }
  // toml++ tables are sorted by key; restore file order from the source lines.
  std::vector<std::pair<uint32_t, std::string>> order;
  for (auto&& [k, v] : root) {
    const std::string key(k.str());
    if (key == "metadata") continue;
    if (!v.is_table()) continue;  // stray top-level keys are not cameras
    order.emplace_back(k.source().begin.line, key);
  }
  std::sort(order.begin(), order.end());
  std::vector<Camera> cams;
  for (auto& [line, key] : order)
    cams.push_back(camera(*root.get_as<toml::table>(key), key, origin + ": [" + key + "]"));
  if (cams.empty()) fail(Errc::missing, origin + ": no camera tables ([cam_01] ...) found");
  return cams;
}

}  // namespace mvfit::calib::detail
