#include "io/results/bvh_writer.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "core/common/error.hpp"
#include "io/results/stream_file.hpp"

namespace mvfit::io {
namespace {

constexpr double kPi = 3.14159265358979323846;

double nearest(double a, double ref) { return a + 2 * kPi * std::round((ref - a) / (2 * kPi)); }

void check_finite3(const std::array<double, 3>& v, const std::string& what) {
  for (double x : v)
    if (!std::isfinite(x)) fail(Errc::nonfinite, what + " is not finite");
}

}  // namespace

std::array<double, 3> euler_zxy(const double R[9], const std::array<double, 3>& prev) {
  // R = Rz Rx Ry: R21 = sin x, R01 = -sin z cos x, R11 = cos z cos x,
  // R20 = -cos x sin y, R22 = cos x cos y.
  const double sx = std::max(-1.0, std::min(1.0, R[7]));
  const double cx = std::hypot(R[1], R[4]);
  std::array<double, 3> a;  // z, x, y
  if (cx < 1e-9) {
    // Gimbal lock: only z + y (x = +90) or z - y (x = -90) is defined; keep y.
    const double y = prev[2], s = std::atan2(R[3], R[0]);
    a = {sx > 0 ? s - y : s + y, sx > 0 ? kPi / 2 : -kPi / 2, y};
    a[0] = nearest(a[0], prev[0]);
    return a;
  }
  const double x = std::atan2(sx, cx), z = std::atan2(-R[1], R[4]), y = std::atan2(-R[6], R[8]);
  // The other triple for the same rotation: (z + pi, pi - x, y + pi).
  const std::array<double, 3> c1{nearest(z, prev[0]), nearest(x, prev[1]), nearest(y, prev[2])};
  const std::array<double, 3> c2{nearest(z + kPi, prev[0]), nearest(kPi - x, prev[1]), nearest(y + kPi, prev[2])};
  auto dist = [&](const std::array<double, 3>& c) {
    return (c[0] - prev[0]) * (c[0] - prev[0]) + (c[1] - prev[1]) * (c[1] - prev[1]) + (c[2] - prev[2]) * (c[2] - prev[2]);
  };
  return dist(c1) <= dist(c2) ? c1 : c2;
}

BvhWriter::BvhWriter(const std::string& path, BvhSkeleton skeleton, const BvhOptions& options)
    : sk_(std::move(skeleton)), opt_(options) {
  const size_t nj = sk_.names.size();
  if (nj == 0) fail(Errc::inval, "bvh: the skeleton has no joints");
  if (sk_.parents.size() != nj || sk_.offsets.size() != nj || sk_.end_sites.size() != nj)
    fail(Errc::shape, "bvh: names, parents, offsets and end sites differ in length");
  if (!(opt_.fps > 0) || !std::isfinite(opt_.fps)) fail(Errc::inval, "bvh: fps must be finite and > 0");
  if (!(opt_.scale > 0) || !std::isfinite(opt_.scale)) fail(Errc::inval, "bvh: scale must be finite and > 0");
  if (sk_.parents[0] != -1) fail(Errc::tree, "bvh: parents[0] must be -1");
  std::vector<std::vector<int>> children(nj);
  for (size_t k = 1; k < nj; ++k) {
    const int p = sk_.parents[k];
    if (p < 0 || p >= static_cast<int>(nj) || p == static_cast<int>(k))
      fail(Errc::tree, "bvh: parents[" + std::to_string(k) + "] is not a joint");
    children[static_cast<size_t>(p)].push_back(static_cast<int>(k));
  }
  for (size_t k = 0; k < nj; ++k) {
    const std::string& n = sk_.names[k];
    if (n.empty() || n.find_first_of(" \t\r\n{}") != std::string::npos)
      fail(Errc::inval, "bvh: joint name '" + n + "' is empty or has whitespace or braces");
    check_finite3(sk_.offsets[k], "bvh: offset of joint " + n);
    check_finite3(sk_.end_sites[k], "bvh: end site of joint " + n);
  }
  // Depth-first from the root, children in index order: the order of the
  // hierarchy and of every motion line.
  std::vector<int> stack{0};
  while (!stack.empty()) {
    const int k = stack.back();
    stack.pop_back();
    order_.push_back(k);
    for (auto it = children[static_cast<size_t>(k)].rbegin(); it != children[static_cast<size_t>(k)].rend(); ++it)
      stack.push_back(*it);
  }
  if (order_.size() != nj) fail(Errc::tree, "bvh: parents do not form a tree rooted at joint 0");
  prev_.assign(nj, {0, 0, 0});
  // Lengths to 1e-8 m whatever the unit: 6 decimals in centimetres, 8 in metres.
  decimals_ = std::max(6, std::min(12, 8 - static_cast<int>(std::floor(std::log10(opt_.scale)))));
  file_ = std::make_unique<StreamFile>(path);
}

BvhWriter::~BvhWriter() = default;

void BvhWriter::add(const double* pose, const double* root) {
  const size_t nj = sk_.names.size();
  for (size_t i = 0; i < 3 * nj; ++i)
    if (!std::isfinite(pose[i])) fail(Errc::nonfinite, "bvh: pose value " + std::to_string(i) + " of frame " +
                                                           std::to_string(frames_) + " is not finite");
  for (int c = 0; c < 3; ++c)
    if (!std::isfinite(root[c])) fail(Errc::nonfinite, "bvh: root position of frame " + std::to_string(frames_) + " is not finite");
  // World Z-up -> BVH Y-up: (x, y, z) -> (x, z, -y), a -90 degree turn about X.
  Eigen::Matrix3d C = Eigen::Matrix3d::Identity();
  if (opt_.z_up) C << 1, 0, 0, 0, 0, 1, 0, -1, 0;
  const Eigen::Vector3d p = C * Eigen::Vector3d(root[0], root[1], root[2]) * opt_.scale;
  std::string line = strprintf("%.*f %.*f %.*f", decimals_, p[0], decimals_, p[1], decimals_, p[2]);
  for (int k : order_) {
    const Eigen::Vector3d aa(pose[3 * k], pose[3 * k + 1], pose[3 * k + 2]);
    const double angle = aa.norm();
    Eigen::Matrix3d R =
        angle > 0 ? Eigen::AngleAxisd(angle, aa / angle).toRotationMatrix() : Eigen::Matrix3d::Identity();
    if (k == 0) R = C * R;
    double Rr[9];
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) Rr[3 * r + c] = R(r, c);
    const std::array<double, 3> e = euler_zxy(Rr, prev_[static_cast<size_t>(k)]);
    prev_[static_cast<size_t>(k)] = e;
    line += strprintf(" %.6f %.6f %.6f", e[0] * 180 / kPi, e[1] * 180 / kPi, e[2] * 180 / kPi);
  }
  line += '\n';
  file_->write(line);
  ++frames_;
}

void BvhWriter::finish() {
  if (frames_ == 0) fail(Errc::inval, "bvh: no frame was added");
  const size_t nj = sk_.names.size();
  std::vector<int> nchild(nj, 0);
  for (size_t k = 1; k < nj; ++k) nchild[static_cast<size_t>(sk_.parents[k])]++;
  std::string h = "HIERARCHY\n";
  auto tabs = [](int n) { return std::string(static_cast<size_t>(n), '\t'); };
  auto vec = [&](const std::array<double, 3>& v) {
    const int d = decimals_;
    return strprintf("%.*f %.*f %.*f", d, v[0] * opt_.scale, d, v[1] * opt_.scale, d, v[2] * opt_.scale);
  };
  // Depth-first: close the braces of every joint whose subtree is complete.
  std::vector<int> open;  // joints whose brace is open, root first
  for (int k : order_) {
    while (!open.empty() && open.back() != sk_.parents[static_cast<size_t>(k)]) {
      open.pop_back();
      h += tabs(static_cast<int>(open.size())) + "}\n";
    }
    const int d = static_cast<int>(open.size());
    const std::string& n = sk_.names[static_cast<size_t>(k)];
    if (k == 0) {
      h += "ROOT " + n + "\n{\n\tOFFSET 0.000000 0.000000 0.000000\n";
      h += "\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n";
    } else {
      h += tabs(d) + "JOINT " + n + "\n" + tabs(d) + "{\n";
      h += tabs(d + 1) + "OFFSET " + vec(sk_.offsets[static_cast<size_t>(k)]) + "\n";
      h += tabs(d + 1) + "CHANNELS 3 Zrotation Xrotation Yrotation\n";
    }
    if (nchild[static_cast<size_t>(k)] == 0) {
      h += tabs(d + 1) + "End Site\n" + tabs(d + 1) + "{\n";
      h += tabs(d + 2) + "OFFSET " + vec(sk_.end_sites[static_cast<size_t>(k)]) + "\n" + tabs(d + 1) + "}\n";
    }
    open.push_back(k);
  }
  while (!open.empty()) {
    open.pop_back();
    h += tabs(static_cast<int>(open.size())) + "}\n";
  }
  h += "MOTION\n" + strprintf("Frames: %lld\nFrame Time: %.8f\n", static_cast<long long>(frames_), 1.0 / opt_.fps);
  file_->finish(h);
}

}  // namespace mvfit::io
