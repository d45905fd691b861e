#include "detector_points.hpp"

#include <cmath>
#include <cstdio>

#include "core/common/error.hpp"
#include "core/fit/model_keypoints.hpp"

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
  mid_hip_ = layout.find("MidHip");
  neck_ = layout.find("Neck");
  lsho_ = layout.find("LShoulder");
  rsho_ = layout.find("RShoulder");
  if (neck_ < 0 || lsho_ < 0 || rsho_ < 0) mvfit::fail(mvfit::Errc::inval, "detector points: layout has no neck or shoulders");
  // The rest offset of the neck from the neck joint: the layout's shoulder points at rest.
  mvfit::fit::ModelKeypoints mk(model, mvfit::fit::from_layout(layout, model), 1);
  mvfit::fit::KeypointEval rest = mk.make_eval();
  const std::vector<double> zero(static_cast<size_t>(model.num_pose_params()), 0.0);
  const double beta0 = 0, trans0[3] = {0, 0, 0};
  mk.evaluate(&beta0, zero.data(), trans0, false, rest);
  const Vector3d d = 0.5 * (rest.points.row(lsho_) + rest.points.row(rsho_)).transpose() - J.row(12).transpose();
  char b[200];
  std::snprintf(b, sizeof b, "Neck: the midpoint of the two shoulder points, rest offset from the neck joint (x, y, z) = "
                "(%+.1f, %+.1f, %+.1f) cm", 100 * d.x(), 100 * d.y(), 100 * d.z());
  neck_note_ = b;
}

void DetectorPoints::apply(const mvfit::MatX3& v, mvfit::MatX3& kp) const {
  for (const Point& p : points_) kp.row(p.keypoint) = centroid(v, p.vertices).transpose();
  if (mid_hip_ >= 0) kp.row(mid_hip_) = 0.5 * (kp.row(lhip_) + kp.row(rhip_));
  kp.row(neck_) = 0.5 * (kp.row(lsho_) + kp.row(rsho_));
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
  auto& neck = fl.keypoints[static_cast<size_t>(neck_)].sources;
  neck.clear();
  for (int k : {lsho_, rsho_})
    for (mvfit::fit::KeypointSource q : fl.keypoints[static_cast<size_t>(k)].sources) {
      q.weight *= 0.5;
      neck.push_back(q);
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
  s += "- " + neck_note_ + "\n";
  return s;
}

}  // namespace bench
