// TOML (Pose2Sim layout) and OpenCV FileStorage YAML (EasyMocap layout) writers.
// Written by hand rather than through the libraries so the cameras keep rig
// order and numbers keep 17 significant digits.
#include <cctype>
#include <cstdio>
#include <sstream>

#include "core/camera/rotation.hpp"
#include "io/calib/detail.hpp"

namespace mvfit::calib {
namespace {
using detail::num;

std::string toml_string(const std::string& s) {
  std::string out = "\"";
  for (char ch : s) {
    const unsigned char c = static_cast<unsigned char>(ch);
    if (c == '"' || c == '\\') { out += '\\'; out += ch; }
    else if (c < 0x20) { char b[8]; std::snprintf(b, sizeof b, "\\u%04x", c); out += b; }
    else out += ch;
  }
  return out + "\"";
}

bool bare_key(const std::string& s) {
  if (s.empty()) return false;
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-')) return false;
  return true;
}

std::vector<double> coeffs(const Camera& c) {
  if (c.model == Distortion::fisheye) return {c.dist[0], c.dist[1], c.dist[2], c.dist[3]};
  size_t n = (c.dist[5] != 0 || c.dist[6] != 0 || c.dist[7] != 0) ? 8 : c.dist[4] != 0 ? 5 : 4;
  return std::vector<double>(c.dist.begin(), c.dist.begin() + static_cast<long>(n));
}

template <class It>
std::string list(It b, It e) {
  std::string s = "[";
  for (It i = b; i != e; ++i) s += (i == b ? " " : ", ") + num(*i);
  return s + "]";
}

std::string cv_matrix(const std::string& key, int rows, int cols, const std::vector<double>& v) {
  std::ostringstream o;
  o << key << ": !!opencv-matrix\n   rows: " << rows << "\n   cols: " << cols << "\n   dt: d\n   data: [";
  for (size_t i = 0; i < v.size(); ++i) o << (i ? ", " : " ") << num(v[i]);
  o << " ]\n";
  return o.str();
}

}  // namespace

std::string write_toml(const Rig& rig) {
  std::ostringstream o;
  for (const Camera& c : rig.cameras()) {
    o << "[" << (bare_key(c.name) ? c.name : toml_string(c.name)) << "]\n";
    o << "name = " << toml_string(c.name) << "\n";
    o << "size = [ " << num(c.width) << ", " << num(c.height) << "]\n";
    o << "matrix = [ [ " << num(c.fx) << ", " << num(c.skew) << ", " << num(c.cx) << "], [ 0.0, "
      << num(c.fy) << ", " << num(c.cy) << "], [ 0.0, 0.0, 1.0]]\n";
    auto d = coeffs(c);
    o << "distortions = " << list(d.begin(), d.end()) << "\n";
    const Eigen::Vector3d r = matrix_to_rodrigues(c.R);
    o << "rotation = [ " << num(r.x()) << ", " << num(r.y()) << ", " << num(r.z()) << "]\n";
    o << "translation = [ " << num(c.t.x()) << ", " << num(c.t.y()) << ", " << num(c.t.z()) << "]\n";
    o << "fisheye = " << (c.model == Distortion::fisheye ? "true" : "false") << "\n\n";
  }
  o << "[metadata]\nadjusted = false\nerror = 0.0\n";
  return o.str();
}

std::string write_yaml(const Rig& rig, YamlPart part) {
  std::ostringstream o;
  o << "%YAML:1.0\n---\nnames:\n";
  for (const Camera& c : rig.cameras()) {
    for (char ch : c.name)
      if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-' || ch == '.'))
        fail(Errc::inval, "camera name '" + c.name + "' cannot be an OpenCV YAML key (use letters, digits, _ - .)");
    o << "   - \"" << c.name << "\"\n";
  }
  for (const Camera& c : rig.cameras()) {
    const std::string& n = c.name;
    if (part != YamlPart::extrinsics) {
      o << cv_matrix("K_" + n, 3, 3, {c.fx, c.skew, c.cx, 0, c.fy, c.cy, 0, 0, 1});
      auto d = coeffs(c);
      if (c.model != Distortion::fisheye && d.size() < 5) d.resize(5, 0.0);  // EasyMocap writes 1x5
      o << cv_matrix("dist_" + n, 1, static_cast<int>(d.size()), d);
      if (c.model == Distortion::fisheye) o << "fisheye_" << n << ": 1\n";
      o << "H_" << n << ": " << c.height << "\nW_" << n << ": " << c.width << "\n";
    }
    if (part != YamlPart::intrinsics) {
      const Eigen::Vector3d r = matrix_to_rodrigues(c.R);
      o << cv_matrix("R_" + n, 3, 1, {r.x(), r.y(), r.z()});
      o << cv_matrix("Rot_" + n, 3, 3,
                     {c.R(0, 0), c.R(0, 1), c.R(0, 2), c.R(1, 0), c.R(1, 1), c.R(1, 2), c.R(2, 0), c.R(2, 1), c.R(2, 2)});
      o << cv_matrix("T_" + n, 3, 1, {c.t.x(), c.t.y(), c.t.z()});
    }
  }
  return o.str();
}

}  // namespace mvfit::calib
