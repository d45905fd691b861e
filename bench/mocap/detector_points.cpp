#include "detector_points.hpp"

#include <cmath>
#include <cstdio>

#include "core/common/error.hpp"

namespace bench {
namespace {

using Eigen::Vector3d;

Vector3d centroid(const mvfit::MatX3& v, const std::vector<int>& idx) {
  Vector3d c = Vector3d::Zero();
  for (int i : idx) c += v.row(i).transpose();
  return c / static_cast<double>(idx.size());
}

}  // namespace

DetectorPoints::DetectorPoints(const mvfit::Model& model, const mvfit::Layout& layout) {
  const mvfit::MatX3& V = model.v_template;
  const mvfit::MatX3& J = model.j_template;
  auto add = [&](const char* name, const std::vector<int>& idx, const Vector3d& ref, const char* ref_name) {
    const int k = layout.find(name);
    if (k < 0) mvfit::fail(mvfit::Errc::inval, std::string("detector points: layout has no ") + name);
    if (idx.size() < 8) mvfit::fail(mvfit::Errc::inval, std::string("detector points: too few vertices for ") + name);
    const Vector3d d = centroid(V, idx) - ref;
    char b[200];
    std::snprintf(b, sizeof b, "%s: %zu skin vertices, rest offset from the %s (x, y, z) = (%+.1f, %+.1f, %+.1f) cm",
                  name, idx.size(), ref_name, 100 * d.x(), 100 * d.y(), 100 * d.z());
    points_.push_back({k, idx, b});
    return k;
  };
  for (int side : {+1, -1}) {  // +x is the person's left
    const int j = side > 0 ? 1 : 2;
    std::vector<int> idx;
    for (int i = 0; i < V.rows(); ++i)
      if (std::abs(V(i, 1) - (J(j, 1) + 0.05)) < 0.02 && side * V(i, 0) > 0) idx.push_back(i);
    (side > 0 ? lhip_ : rhip_) = add(side > 0 ? "LHip" : "RHip", idx, J.row(j).transpose(),
                                     side > 0 ? "left hip joint" : "right hip joint");
  }
  const double sh_y = 0.5 * (J(16, 1) + J(17, 1));
  std::vector<int> idx;
  for (int i = 0; i < V.rows(); ++i)
    if (std::abs(V(i, 1) - sh_y) < 0.02 && std::abs(V(i, 0)) < 0.07) idx.push_back(i);
  add("Neck", idx, J.row(12).transpose(), "neck joint");
  mid_hip_ = layout.find("MidHip");
}

void DetectorPoints::apply(const mvfit::MatX3& v, mvfit::MatX3& kp) const {
  for (const Point& p : points_) kp.row(p.keypoint) = centroid(v, p.vertices).transpose();
  if (mid_hip_ >= 0) kp.row(mid_hip_) = 0.5 * (kp.row(lhip_) + kp.row(rhip_));
}

void DetectorPoints::attach(mvfit::fit::FitLayout& fl) const {
  auto mean_of = [](const std::vector<int>& idx, double scale, std::vector<mvfit::fit::KeypointSource>& out) {
    for (int i : idx) out.push_back({-1, i, scale / static_cast<double>(idx.size())});
  };
  for (const Point& p : points_) {
    auto& src = fl.keypoints[static_cast<size_t>(p.keypoint)].sources;
    src.clear();
    mean_of(p.vertices, 1.0, src);
  }
  if (mid_hip_ < 0) return;
  auto& src = fl.keypoints[static_cast<size_t>(mid_hip_)].sources;
  src.clear();
  for (const Point& p : points_)
    if (p.keypoint == lhip_ || p.keypoint == rhip_) mean_of(p.vertices, 0.5, src);
}

std::string DetectorPoints::describe() const {
  std::string s;
  for (const Point& p : points_) s += "- " + p.note + "\n";
  return s;
}

}  // namespace bench
