#include "core/offsets/offsets.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include "core/common/error.hpp"
#include "core/layout/layout.hpp"
#include "core/model/so3.hpp"

namespace mvfit::offsets {

namespace {

using Vec3 = Eigen::Vector3d;

bool finite3(const double* p) { return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]); }
bool has_inf(const double* p, size_t n) {
  for (size_t i = 0; i < n; ++i)
    if (std::isinf(p[i])) return true;
  return false;
}

int expected_points(const Model& model, const Layout* layout) {
  return model.num_joints() + (layout ? layout->size() : 0);
}

void check_points(int num_points, const Model& model, const Layout* layout) {
  if (num_points != expected_points(model, layout))
    fail(Errc::inval, std::to_string(num_points) + " points per frame, expected " +
                          std::to_string(expected_points(model, layout)) + " (" +
                          std::to_string(model.num_joints()) + " joints + " +
                          (layout ? std::to_string(layout->size()) + " keypoints of " + layout->name
                                  : std::string("no layout")) + ")");
}

// Offsets name their frame joints as SMPL's: the model must have that joint at that index.
void check_frame_joint(const Model& model, int j, size_t entry) {
  if (j >= model.num_joints() || model.joint_names[j] != joint_name(j))
    fail(Errc::inval, "offset " + std::to_string(entry) + ": frame joint " + std::to_string(j) + " (SMPL's " +
                          joint_name(j) + ") is not joint " + std::to_string(j) + " of model '" + model.name + "'");
}

double median(std::vector<double> v) {
  const size_t m = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + m, v.end());
  const double hi = v[m];
  if (v.size() % 2) return hi;
  return 0.5 * (hi + *std::max_element(v.begin(), v.begin() + m));
}

}  // namespace

void validate(const Offsets& o) {
  std::set<std::string> seen;
  for (size_t i = 0; i < o.entries.size(); ++i) {
    const Offset& e = o.entries[i];
    const std::string where = "offset " + std::to_string(i) + " (" + format_point(e.point) + ")";
    if (e.point.name.empty()) fail(Errc::inval, "offset " + std::to_string(i) + ": point without a name");
    if (!seen.insert(format_point(e.point)).second) fail(Errc::inval, where + ": the point has two offsets");
    if (e.frame_joint < 0 || e.frame_joint >= kSmplJoints)
      fail(Errc::inval, where + ": frame joint " + std::to_string(e.frame_joint) + " outside 0..23");
    if (!e.offset.allFinite() || !std::isfinite(e.rms_before) || !std::isfinite(e.rms_after))
      fail(Errc::nonfinite, where + ": offset or statistics not finite");
    if (e.samples < 0) fail(Errc::inval, where + ": negative sample count");
    if (e.point.kind == PointRef::Kind::keypoint && o.layout.empty())
      fail(Errc::inval, where + ": names a keypoint but the offsets name no layout");
  }
}

void joint_frames(const Model& model, const double* pose, std::vector<Eigen::Matrix3d>& out) {
  out.resize(static_cast<size_t>(model.num_joints()));
  for (int i = 0; i < model.num_pose_params(); ++i)
    if (!std::isfinite(pose[i])) fail(Errc::nonfinite, "pose value " + std::to_string(i) + " is not finite");
  for (int j : model.order) {
    const Eigen::Matrix3d r = so3::rodrigues(Vec3(pose[3 * j], pose[3 * j + 1], pose[3 * j + 2]));
    out[j] = model.parents[j] < 0 ? r : Eigen::Matrix3d(out[model.parents[j]] * r);
  }
}

Offsets learn(const Model& model, const Layout* layout, const JointMap& map,
              const std::vector<std::string>& truth_joints, const Samples& s, const LearnOptions& opt) {
  if (opt.min_samples < 1) fail(Errc::inval, "min_samples must be >= 1");
  if (s.num_frames < 0 || s.num_truth != static_cast<int>(truth_joints.size()))
    fail(Errc::inval, "samples: " + std::to_string(s.num_truth) + " truth joints per frame but " +
                          std::to_string(truth_joints.size()) + " names");
  check_points(s.num_points, model, layout);
  if (s.num_frames > 0 && (!s.poses || !s.points || !s.truth)) fail(Errc::inval, "samples: NULL array");
  const BoundMap bound = bind_map(map, truth_joints, layout, &model);

  Offsets out;
  out.layout = layout ? layout->name : "";
  out.model = model.name;
  out.note = opt.note;
  std::vector<size_t> single;
  for (size_t i = 0; i < bound.size(); ++i)
    if (bound[i].b < 0) single.push_back(i);
  if (single.empty()) fail(Errc::inval, "joint map '" + map.name + "' has no single-point entry: nothing to learn");

  const size_t P = static_cast<size_t>(s.num_points), J = static_cast<size_t>(s.num_truth);
  if (has_inf(s.points, s.num_frames * P * 3) || has_inf(s.truth, s.num_frames * J * 3))
    fail(Errc::nonfinite, "samples: an infinite coordinate (NaN marks a missing point; Inf is an error)");
  std::vector<int> carrier(single.size());
  std::vector<std::vector<Vec3>> local(single.size());
  for (size_t e = 0; e < single.size(); ++e)
    carrier[e] = carrier_joint(map.entries[single[e]].points[0], model, layout);

  std::vector<Eigen::Matrix3d> frames;
  const int64_t np = model.num_pose_params();
  int64_t paired = 0;
  for (int64_t f = 0; f < s.num_frames; ++f) {
    const double* pts = s.points + f * P * 3;
    const double* tru = s.truth + f * J * 3;
    bool any = false;
    for (size_t e = 0; e < single.size(); ++e) {
      const BoundEntry& b = bound[single[e]];
      any = any || (finite3(pts + 3 * b.a) && finite3(tru + 3 * b.truth));
    }
    if (!any) continue;
    try {
      joint_frames(model, s.poses + f * np, frames);
    } catch (const Error& err) {
      fail(err.code(), "samples frame " + std::to_string(f) + ": " + err.what());
    }
    ++paired;
    for (size_t e = 0; e < single.size(); ++e) {
      const BoundEntry& b = bound[single[e]];
      if (!finite3(pts + 3 * b.a) || !finite3(tru + 3 * b.truth)) continue;
      const Vec3 d = Vec3(tru[3 * b.truth], tru[3 * b.truth + 1], tru[3 * b.truth + 2]) -
                     Vec3(pts[3 * b.a], pts[3 * b.a + 1], pts[3 * b.a + 2]);
      local[e].push_back(frames[carrier[e]].transpose() * d);
    }
  }
  if (paired == 0)
    fail(Errc::nodata, "no frame has a fitted point together with its ground truth (" +
                           std::to_string(s.num_frames) + " frames given)");

  for (size_t e = 0; e < single.size(); ++e) {
    Offset o;
    o.point = map.entries[single[e]].points[0];
    o.frame_joint = carrier[e];
    const std::vector<Vec3>& d = local[e];
    o.samples = static_cast<int64_t>(d.size());
    if (o.samples >= opt.min_samples) {
      if (opt.median) {
        for (int c = 0; c < 3; ++c) {
          std::vector<double> v;
          for (const Vec3& x : d) v.push_back(x[c]);
          o.offset[c] = median(std::move(v));
        }
      } else {
        for (const Vec3& x : d) o.offset += x;
        o.offset /= static_cast<double>(d.size());
      }
    }
    double before = 0, after = 0;
    for (const Vec3& x : d) {
      before += x.squaredNorm();
      after += (x - o.offset).squaredNorm();
    }
    if (!d.empty()) {
      o.rms_before = std::sqrt(before / d.size());
      o.rms_after = std::sqrt(after / d.size());
    }
    out.entries.push_back(o);
  }
  return out;
}

void apply(const Offsets& o, const Model& model, const Layout* layout, const double* pose, const double* in,
           double* out, int num_points) {
  check_points(num_points, model, layout);
  bool keypoints = false;
  for (const Offset& e : o.entries) keypoints = keypoints || e.point.kind == PointRef::Kind::keypoint;
  if (keypoints && (!layout || layout->name != o.layout))
    fail(Errc::inval, "the offsets were learned for layout " + o.layout + ", the points are of " +
                          (layout ? "layout " + layout->name : std::string("no layout")));
  std::vector<int> rows;
  for (size_t i = 0; i < o.entries.size(); ++i) {
    rows.push_back(point_row(o.entries[i].point, layout, "offset " + std::to_string(i), &model));
    check_frame_joint(model, o.entries[i].frame_joint, i);
  }
  std::vector<Eigen::Matrix3d> frames;
  joint_frames(model, pose, frames);
  if (out != in) std::copy(in, in + 3 * static_cast<size_t>(num_points), out);
  for (size_t i = 0; i < o.entries.size(); ++i) {
    const Vec3 w = frames[o.entries[i].frame_joint] * o.entries[i].offset;
    double* p = out + 3 * rows[i];
    for (int c = 0; c < 3; ++c) p[c] += w[c];  // NaN + w stays NaN
  }
}

}  // namespace mvfit::offsets
