// OpenCV FileStorage YAML as EasyMocap writes it: intri.yml (names, K_<cam>,
// dist_<cam> or D_<cam>, optional H_<cam>/W_<cam>) and extri.yml (R_<cam>
// Rodrigues or Rot_<cam> 3x3, T_<cam>), matrices as !!opencv-matrix maps with
// rows, cols, dt, data. yaml-cpp rejects OpenCV's "%YAML:1.0" directive, so it
// is blanked out (keeping line numbers) before parsing.
#include <yaml-cpp/yaml.h>

#include <cmath>

#include "core/camera/rotation.hpp"
#include "io/calib/detail.hpp"

namespace mvfit::calib::detail {
namespace {

std::string preprocess(const std::string& text) {
  std::string s = text;
  if (s.compare(0, 5, "%YAML") == 0) {
    const size_t eol = s.find('\n');
    s.replace(0, eol == std::string::npos ? s.size() : eol, "#");
  }
  for (size_t p; (p = s.find("!!opencv-matrix")) != std::string::npos;) s.replace(p, 15, "");
  return s;
}

YAML::Node load(const std::string& text, const std::string& origin) {
  size_t i = text.find_first_not_of(" \t\r\n");
  if (i == std::string::npos) fail(Errc::format, origin + ": file is empty");
  const std::string s = preprocess(text);
  try {
    YAML::Node n = YAML::Load(s);
    if (n.IsNull()) fail(Errc::format, origin + ": file is empty (no keys after the %YAML header)");
    if (!n.IsMap()) fail(Errc::format, origin + ": expected a YAML map of keys (names, K_<cam>, ...)");
    return n;
  } catch (const YAML::ParserException& e) {
    const std::string where = origin + ":" + std::to_string(e.mark.line + 1);
    // The parser ran out of input inside a construct: the file was cut short.
    const size_t tail = s.find_last_not_of(" \t\r\n");
    if (e.mark.pos < 0 || static_cast<size_t>(e.mark.pos) >= tail)
      fail(Errc::truncated, where + ": file ends early (" + e.msg + ")");
    fail(Errc::format, where + ": YAML syntax error: " + e.msg);
  }
}

double scalar(const YAML::Node& n, const std::string& what) {
  if (!n.IsScalar()) fail(Errc::shape, what + ": expected a number");
  double v;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    fail(Errc::shape, what + ": '" + n.Scalar() + "' is not a number");
  }
  if (!std::isfinite(v)) fail(Errc::nonfinite, what + ": value is not finite");
  return v;
}

// An !!opencv-matrix (rows, cols, data) or a plain sequence; returns the values
// row-major and checks rows * cols against one of the accepted shapes.
std::vector<double> matrix(const YAML::Node& n, const std::string& what, int* rows, int* cols) {
  YAML::Node data;
  if (n.IsMap()) {
    if (!n["rows"] || !n["cols"] || !n["data"])
      fail(Errc::missing, what + ": an opencv-matrix needs rows, cols and data");
    *rows = whole(scalar(n["rows"], what + ".rows"), what + ".rows");
    *cols = whole(scalar(n["cols"], what + ".cols"), what + ".cols");
    data = n["data"];
  } else if (n.IsSequence()) {
    data = n;
    *rows = static_cast<int>(n.size());
    *cols = 1;
  } else {
    fail(Errc::shape, what + ": expected an opencv-matrix, found a scalar");
  }
  if (!data.IsSequence()) fail(Errc::shape, what + ".data: expected a sequence of numbers");
  if (*rows < 0 || *cols < 0 || static_cast<size_t>(*rows) * static_cast<size_t>(*cols) != data.size())
    fail(Errc::shape, what + ": rows x cols = " + std::to_string(*rows) + " x " + std::to_string(*cols) +
                          " but data has " + std::to_string(data.size()) + " values");
  std::vector<double> out;
  for (size_t i = 0; i < data.size(); ++i) out.push_back(scalar(data[i], what + ".data[" + std::to_string(i) + "]"));
  return out;
}

std::vector<double> fixed(const YAML::Node& n, const std::string& what, size_t count) {
  int r, c;
  auto v = matrix(n, what, &r, &c);
  if (v.size() != count)
    fail(Errc::shape, what + ": expected " + std::to_string(count) + " values, found " + std::to_string(v.size()) +
                          " (" + std::to_string(r) + "x" + std::to_string(c) + ")");
  return v;
}

}  // namespace

bool yaml_has_extrinsics(const std::string& text, const std::string& origin) {
  const YAML::Node n = load(text, origin);
  for (auto it = n.begin(); it != n.end(); ++it) {
    const std::string k = it->first.as<std::string>("");
    if (k.rfind("R_", 0) == 0 || k.rfind("Rot_", 0) == 0 || k.rfind("T_", 0) == 0) return true;
  }
  return false;
}

std::vector<Camera> parse_yaml(const std::string& intri_text, const std::string& intri_origin,
                               const std::string& extri_text, const std::string& extri_origin,
                               double* unit_scale) {
  *unit_scale = 0;  // EasyMocap writes metres
  const YAML::Node in = load(intri_text, intri_origin);
  const YAML::Node ex = extri_text.empty() ? in : load(extri_text, extri_origin);
  const std::string& eo = extri_text.empty() ? intri_origin : extri_origin;
  const YAML::Node names = in["names"];
  if (!names) fail(Errc::missing, intri_origin + ": missing key 'names'");
  if (!names.IsSequence()) fail(Errc::shape, intri_origin + ": 'names' must be a sequence of camera names");
  std::vector<Camera> out;
  for (size_t i = 0; i < names.size(); ++i) {
    if (!names[i].IsScalar()) fail(Errc::shape, intri_origin + ": names[" + std::to_string(i) + "] is not a string");
    Camera c;
    c.name = names[i].Scalar();
    const std::string who = intri_origin + ": camera '" + c.name + "'";
    const std::string ewho = eo + ": camera '" + c.name + "'";
    const YAML::Node K = in["K_" + c.name];
    if (!K) fail(Errc::missing, who + ": missing key 'K_" + c.name + "'");
    auto k = fixed(K, who + ": K_" + c.name, 9);
    if (k[3] != 0 || k[6] != 0 || k[7] != 0 || k[8] != 1)
      fail(Errc::inval, who + ": K_" + c.name + " is not [fx s cx; 0 fy cy; 0 0 1]");
    c.fx = k[0]; c.skew = k[1]; c.cx = k[2]; c.fy = k[4]; c.cy = k[5];
    // (yaml-cpp's Node::operator= writes through instead of rebinding: pick, don't assign.)
    const YAML::Node D = in["dist_" + c.name] ? in["dist_" + c.name] : in["D_" + c.name];
    const YAML::Node fe = in["fisheye_" + c.name];
    const bool fisheye = fe && fe.IsScalar() && scalar(fe, who + ": fisheye_" + c.name) != 0;
    if (D) {
      int r, cc;
      set_distortion(c, matrix(D, who + ": dist_" + c.name, &r, &cc), fisheye, who + ": dist_" + c.name);
      (void)r;
      (void)cc;
    }
    if (in["H_" + c.name]) c.height = whole(scalar(in["H_" + c.name], who + ": H_" + c.name), who + ": H_" + c.name);
    if (in["W_" + c.name]) c.width = whole(scalar(in["W_" + c.name], who + ": W_" + c.name), who + ": W_" + c.name);
    if (const YAML::Node Rot = ex["Rot_" + c.name]) {
      auto r = fixed(Rot, ewho + ": Rot_" + c.name, 9);
      c.R << r[0], r[1], r[2], r[3], r[4], r[5], r[6], r[7], r[8];
    } else if (const YAML::Node Rv = ex["R_" + c.name]) {
      auto r = fixed(Rv, ewho + ": R_" + c.name, 3);
      c.R = rodrigues_to_matrix(Eigen::Vector3d(r[0], r[1], r[2]));
    } else {
      fail(Errc::missing, ewho + ": missing key 'R_" + c.name + "' (or 'Rot_" + c.name + "')");
    }
    const YAML::Node T = ex["T_" + c.name];
    if (!T) fail(Errc::missing, ewho + ": missing key 'T_" + c.name + "'");
    auto t = fixed(T, ewho + ": T_" + c.name, 3);
    c.t = Eigen::Vector3d(t[0], t[1], t[2]);
    out.push_back(std::move(c));
  }
  if (out.empty()) fail(Errc::missing, intri_origin + ": 'names' is empty");
  return out;
}

}  // namespace mvfit::calib::detail
