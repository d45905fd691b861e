// White-box tests of core/offsets: offsets learned from synthetic truth with a
// planted offset (in the carrier joint's frame, under varying poses) are
// recovered to ~1e-12; applying them moves points with the bones under any
// rotation; the carrier rules; median and min_samples; binding errors.
// The project headers come before cmocka.h, whose fail() macro would clash
// with mvfit::fail.
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "common/random_model.hpp"
#include "core/common/error.hpp"
#include "core/layout/layout.hpp"
#include "core/layout/resolve.hpp"
#include "core/model/kinematics.hpp"
#include "io/npz/default_model.hpp"
#include "core/model/so3.hpp"
#include "core/offsets/offsets.hpp"

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
extern "C" {
#include <cmocka.h>
}

using namespace mvfit;
using namespace mvfit::offsets;
using Vec3 = Eigen::Vector3d;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

template <class F>
Errc code_of(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.code();
  }
  return Errc::ok;
}

// A random pose: every joint rotated by up to ~0.9 rad, the global one freely.
std::vector<double> random_pose(testing::TestRng& rng) {
  std::vector<double> p(72);
  for (int i = 0; i < 72; ++i) p[i] = (i < 3 ? 3.0 : 0.9) * (2 * rng.uniform() - 1) / std::sqrt(3.0);
  return p;
}

// The reported points of a pose (24 joints + the layout's keypoints, offsets included).
std::vector<double> reported(const Model& m, const Layout& l, const std::vector<double>& pose, const double* trans) {
  const ResolvedLayout r = resolve(l, m);
  Kinematics kin(m, r.vertex_ids, 0);
  PoseEval ev = kin.make_eval();
  kin.evaluate(nullptr, pose.data(), trans, false, ev);
  std::vector<double> rot(9 * kSmplJoints);
  for (int j = 0; j < kSmplJoints; ++j)
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) rot[static_cast<size_t>(9 * j + 3 * a + b)] = ev.rotations[static_cast<size_t>(j)](a, b);
  std::vector<double> pts(ev.joints.data(), ev.joints.data() + 3 * kSmplJoints);
  for (const auto& t : r.targets) {
    double out[3];
    eval_target(t, ev.joints.data(), ev.points.data(), rot.data(), out);
    pts.insert(pts.end(), out, out + 3);
  }
  return pts;
}

struct Planted {
  const char* truth;
  const char* point;
  int carrier;
  Vec3 d;
};

// Joints, a landmark keypoint, a blend keypoint and a joint keypoint, with
// their expected carriers on the mannequin.
std::vector<Planted> planted() {
  return {{"t_pelvis", "joint:pelvis", 0, {0.01, 0.09, -0.02}},
          {"t_lknee", "joint:left_knee", 1, {-0.03, 0.02, 0.04}},
          {"t_rwrist", "joint:right_wrist", 19, {0.05, -0.01, 0.0}},
          {"t_head", "joint:head", 12, {0.0, 0.18, 0.02}},
          {"t_nose", "keypoint:Nose", -1, {0.0, -0.02, 0.03}},
          {"t_neck", "keypoint:Neck", 9, {0.0, 0.06, -0.01}},
          {"t_rknee", "keypoint:RKnee", 2, {0.02, 0.0, 0.03}}};
}

JointMap planted_map(const std::vector<Planted>& p) {
  JointMap m{"planted", {}};
  for (const auto& x : p) m.entries.push_back({x.truth, {parse_point(x.point, "test")}});
  m.entries.push_back({"t_mid", {parse_point("joint:left_hip", "t"), parse_point("joint:right_hip", "t")}});
  return m;
}

// Learns from F random poses whose truth is fitted + R_carrier d: the offsets
// come back to 1e-12 (a mean of exact samples; 1e-12 covers rounding over
// 40 frames of rotations composed along 5 joints).
void test_planted_offsets_recovered(void**) {
  const Model& m = io::default_model();
  const Layout l = builtin_layout("BODY_25");
  const std::vector<Planted> p = planted();
  const JointMap map = planted_map(p);
  std::vector<std::string> truth_names;
  for (const auto& e : map.entries) truth_names.push_back(e.truth);
  const int F = 40, P = 24 + l.size(), J = static_cast<int>(truth_names.size());
  testing::TestRng rng(7);
  std::vector<double> poses, points, truth;
  const double trans[3] = {0.3, -0.2, 1.1};
  const int nose_carrier = carrier_joint(parse_point("keypoint:Nose", "t"), m, &l);
  for (int f = 0; f < F; ++f) {
    const std::vector<double> pose = random_pose(rng);
    const std::vector<double> pts = reported(m, l, pose, trans);
    std::vector<Eigen::Matrix3d> G;
    joint_frames(m, pose.data(), G);
    poses.insert(poses.end(), pose.begin(), pose.end());
    points.insert(points.end(), pts.begin(), pts.end());
    for (int j = 0; j < J; ++j) {
      Vec3 t = Vec3::Constant(kNaN);
      if (j < static_cast<int>(p.size())) {
        const int row = point_row(map.entries[j].points[0], &l, "t");
        const int c = p[j].carrier < 0 ? nose_carrier : p[j].carrier;
        t = Vec3(pts[3 * row], pts[3 * row + 1], pts[3 * row + 2]) + G[c] * p[j].d;
      }
      if (f % 10 == 3 && j == 1) t.setConstant(kNaN);  // not annotated in 4 frames
      truth.insert(truth.end(), t.data(), t.data() + 3);
    }
  }
  Samples s{F, P, poses.data(), points.data(), J, truth.data()};
  const Offsets o = learn(m, &l, map, truth_names, s, LearnOptions{});
  assert_int_equal(o.entries.size(), p.size());  // the midpoint entry learns nothing
  assert_string_equal(o.layout.c_str(), "BODY_25");
  for (size_t i = 0; i < p.size(); ++i) {
    const Offset& e = o.entries[i];
    assert_string_equal(format_point(e.point).c_str(), p[i].point);
    assert_int_equal(e.frame_joint, p[i].carrier < 0 ? nose_carrier : p[i].carrier);
    assert_true((e.offset - p[i].d).norm() < 1e-12);
    assert_int_equal(e.samples, i == 1 ? F - 4 : F);
    assert_true(std::abs(e.rms_before - p[i].d.norm()) < 1e-12);  // |R d| = |d| every frame
    assert_true(e.rms_after < 1e-12);
  }
  // Applying them reproduces the truth.
  for (int f = 0; f < F; ++f) {
    std::vector<double> out(3 * P);
    apply(o, m, &l, &poses[72 * f], &points[3 * P * f], out.data(), P);
    for (size_t j = 0; j < p.size(); ++j) {
      if (f % 10 == 3 && j == 1) continue;
      const int row = point_row(map.entries[j].points[0], &l, "t");
      for (int c = 0; c < 3; ++c) assert_true(std::abs(out[3 * row + c] - truth[3 * (J * f + j) + c]) < 1e-12);
    }
  }
}

// The carrier rules: a joint rides on its parent (the pelvis on itself), a
// joint keypoint like its joint, a landmark on its vertex's heaviest joint, a
// blend on its largest term.
void test_carriers(void**) {
  const Model& m = io::default_model();
  const Layout l = builtin_layout("BODY_25");
  auto c = [&](const char* p) { return carrier_joint(parse_point(p, "t"), m, &l); };
  assert_int_equal(c("joint:pelvis"), 0);
  assert_int_equal(c("joint:left_hip"), 0);
  assert_int_equal(c("joint:left_ankle"), 4);
  assert_int_equal(c("joint:neck"), 9);
  assert_int_equal(c("keypoint:LWrist"), 18);
  assert_int_equal(c("keypoint:MidHip"), 0);
  assert_int_equal(c("keypoint:Neck"), 9);  // the shoulders' midpoint: the collars' common ancestor
  const int nose = c("keypoint:Nose");
  int arg = -1;
  m.weights.row(m.landmark_vertices[m.find_landmark("nose")]).maxCoeff(&arg);
  assert_int_equal(nose, arg);
  assert_int_equal(nose, 15);  // the mannequin's nose is skinned to the head
}

// Applying follows the bones: a 90 degree global turn about z carries a pelvis
// offset (0.1, 0, 0) to (0, 0.1, 0); a left-hip rotation carries the knee's.
// Rotating the whole body rotates the displacement the same way.
void test_apply_rotates_with_bones(void**) {
  const Model& m = io::default_model();
  Offsets o;
  o.entries.push_back({parse_point("joint:pelvis", "t"), 0, {0.1, 0, 0}, 1, 0, 0});
  o.entries.push_back({parse_point("joint:left_knee", "t"), 1, {0, -0.1, 0}, 1, 0, 0});
  std::vector<double> pose(72, 0.0), pts(72, 0.0), out(72);
  pose[2] = M_PI / 2;  // global: about z
  apply(o, m, nullptr, pose.data(), pts.data(), out.data(), 24);
  assert_true(std::abs(out[0]) < 1e-15 && std::abs(out[1] - 0.1) < 1e-15 && std::abs(out[2]) < 1e-15);
  // knee: G_1 = R_z(90) R_x(90) maps (0, -0.1, 0) -> R_z (0, 0, -0.1) = (0, 0, -0.1)
  pose[3] = M_PI / 2;
  apply(o, m, nullptr, pose.data(), pts.data(), out.data(), 24);
  assert_true(std::abs(out[12]) < 1e-15 && std::abs(out[13]) < 1e-15 && std::abs(out[14] + 0.1) < 1e-15);
  for (int r = 0; r < 24; ++r)
    if (r != 0 && r != 4)
      for (int k = 0; k < 3; ++k) assert_true(out[3 * r + k] == 0.0);  // rows without an offset are copied

  // Any pose, then the same body turned by Q about the origin.
  testing::TestRng rng(3);
  const std::vector<double> p0 = random_pose(rng);
  std::vector<double> in(72);
  for (double& x : in) x = rng.uniform();
  std::vector<double> a(72), b(72), in_q(72), p1 = p0;
  const Eigen::Matrix3d Q = so3::rodrigues(Vec3(0.4, -1.1, 0.7));
  const Eigen::AngleAxisd g(Q * so3::rodrigues(Vec3(p0[0], p0[1], p0[2])));
  for (int c = 0; c < 3; ++c) p1[c] = g.angle() * g.axis()[c];
  for (int r = 0; r < 24; ++r) {
    Eigen::Map<Vec3> q(&in_q[3 * r]);
    q = Q * Eigen::Map<const Vec3>(&in[3 * r]);
  }
  apply(o, m, nullptr, p0.data(), in.data(), a.data(), 24);
  apply(o, m, nullptr, p1.data(), in_q.data(), b.data(), 24);
  for (int r = 0; r < 24; ++r) {
    const Vec3 qa = Q * Eigen::Map<const Vec3>(&a[3 * r]);
    assert_true((qa - Eigen::Map<const Vec3>(&b[3 * r])).norm() < 1e-14);
  }
  // In place, and a NaN row stays NaN.
  in[3 * 23] = kNaN;
  apply(o, m, nullptr, p0.data(), in.data(), in.data(), 24);
  assert_true(std::isnan(in[3 * 23]));
  for (int r = 0; r < 23; ++r) assert_true((Eigen::Map<const Vec3>(&in[3 * r]) - Eigen::Map<const Vec3>(&a[3 * r])).norm() == 0);
}

// Median: 25 exact samples and 14 gross outliers (3 m off) give the planted
// offset exactly; the mean does not. min_samples leaves a sparse entry zero.
void test_median_and_min_samples(void**) {
  const Model& m = io::default_model();
  JointMap map{"m", {{"a", {parse_point("joint:left_hip", "t")}}, {"b", {parse_point("joint:right_hip", "t")}}}};
  const Vec3 d(0.02, -0.05, 0.01);
  const int F = 39;
  testing::TestRng rng(11);
  std::vector<double> poses, points, truth;
  for (int f = 0; f < F; ++f) {
    const std::vector<double> pose = random_pose(rng);
    std::vector<double> pts(72);
    for (double& x : pts) x = rng.uniform();
    std::vector<Eigen::Matrix3d> G;
    joint_frames(m, pose.data(), G);
    const Vec3 a = Eigen::Map<const Vec3>(&pts[3]) + G[0] * (d + (f % 3 == 0 ? Vec3(3, 3, 3) : Vec3::Zero()));
    const Vec3 b = f < 5 ? Vec3(Eigen::Map<const Vec3>(&pts[6]) + G[0] * d) : Vec3::Constant(kNaN);
    poses.insert(poses.end(), pose.begin(), pose.end());
    points.insert(points.end(), pts.begin(), pts.end());
    truth.insert(truth.end(), a.data(), a.data() + 3);
    truth.insert(truth.end(), b.data(), b.data() + 3);
  }
  Samples s{F, 24, poses.data(), points.data(), 2, truth.data()};
  LearnOptions med;
  med.median = true;
  med.min_samples = 6;
  const Offsets o = learn(m, nullptr, map, {"a", "b"}, s, med);
  assert_true((o.entries[0].offset - d).norm() < 1e-12);
  assert_int_equal(o.entries[1].samples, 5);
  assert_true(o.entries[1].offset.norm() == 0.0);  // 5 < min_samples
  const Offsets mean = learn(m, nullptr, map, {"a", "b"}, s, LearnOptions{});
  assert_true((mean.entries[0].offset - d).norm() > 1.0);
  assert_true((mean.entries[1].offset - d).norm() < 1e-12);
}

// Errors name what is wrong.
void test_errors(void**) {
  const Model& m = io::default_model();
  const Layout l = builtin_layout("BODY_25");
  const Layout l25b = builtin_layout("BODY_25B");
  assert_int_equal(static_cast<int>(code_of([] { parse_point("bone:x", "t"); })), static_cast<int>(Errc::inval));
  assert_int_equal(static_cast<int>(code_of([] { parse_point("joint:", "t"); })), static_cast<int>(Errc::inval));
  assert_int_equal(static_cast<int>(code_of([] { parse_point("joint:left_hipp", "t"); })), static_cast<int>(Errc::notfound));
  JointMap map = builtin_joint_map("shelf_body25");
  std::vector<std::string> shelf = {"right_ankle", "right_knee", "right_hip", "left_hip", "left_knee",
                                    "left_ankle", "right_wrist", "right_elbow", "right_shoulder", "left_shoulder",
                                    "left_elbow", "left_wrist", "bottom_head", "top_head", "pelvis"};
  assert_int_equal(bind_map(map, shelf, &l).size(), 15);
  try {
    bind_map(map, shelf, &l25b);  // BODY_25B has no Neck (nor MidHip)
    assert_true(false);
  } catch (const Error& e) {
    assert_int_equal(static_cast<int>(e.code()), static_cast<int>(Errc::notfound));
    assert_non_null(std::strstr(e.what(), "no keypoint 'Neck'"));
  }
  std::vector<std::string> missing = shelf;
  missing[14] = "hips";
  assert_int_equal(static_cast<int>(code_of([&] { bind_map(map, missing, &l); })), static_cast<int>(Errc::notfound));
  assert_int_equal(static_cast<int>(code_of([&] { bind_map(map, shelf, nullptr); })), static_cast<int>(Errc::inval));
  assert_int_equal(static_cast<int>(code_of([] { builtin_joint_map("shelves"); })), static_cast<int>(Errc::notfound));
  JointMap twice{"x", {{"a", {parse_point("joint:neck", "t")}}, {"b", {parse_point("joint:neck", "t")}}}};
  assert_int_equal(static_cast<int>(code_of([&] { validate(twice); })), static_cast<int>(Errc::inval));

  // learn: nothing paired, a NaN pose, an Inf point, a wrong point count.
  JointMap one{"one", {{"a", {parse_point("joint:pelvis", "t")}}}};
  std::vector<double> pose(72, 0.0), pts(72, 0.0), truth(3, kNaN);
  Samples s{1, 24, pose.data(), pts.data(), 1, truth.data()};
  assert_int_equal(static_cast<int>(code_of([&] { learn(m, nullptr, one, {"a"}, s, {}); })), static_cast<int>(Errc::nodata));
  truth.assign(3, 0.0);
  pose[5] = kNaN;
  assert_int_equal(static_cast<int>(code_of([&] { learn(m, nullptr, one, {"a"}, s, {}); })), static_cast<int>(Errc::nonfinite));
  pose[5] = 0;
  pts[7] = std::numeric_limits<double>::infinity();
  assert_int_equal(static_cast<int>(code_of([&] { learn(m, nullptr, one, {"a"}, s, {}); })), static_cast<int>(Errc::nonfinite));
  pts[7] = 0;
  s.num_points = 25;
  assert_int_equal(static_cast<int>(code_of([&] { learn(m, nullptr, one, {"a"}, s, {}); })), static_cast<int>(Errc::inval));
  JointMap mids{"mid", {{"a", {parse_point("joint:left_hip", "t"), parse_point("joint:right_hip", "t")}}}};
  s.num_points = 24;
  assert_int_equal(static_cast<int>(code_of([&] { learn(m, nullptr, mids, {"a"}, s, {}); })), static_cast<int>(Errc::inval));

  // apply: keypoint offsets need their layout.
  Offsets o;
  o.layout = "BODY_25";
  o.entries.push_back({parse_point("keypoint:MidHip", "t"), 0, {0, 0.1, 0}, 1, 0, 0});
  std::vector<double> in(3 * (24 + 25), 0.0), out(in.size());
  assert_int_equal(static_cast<int>(code_of([&] { apply(o, m, &l25b, pose.data(), in.data(), out.data(), 49); })),
                   static_cast<int>(Errc::inval));
  assert_int_equal(static_cast<int>(code_of([&] { apply(o, m, nullptr, pose.data(), in.data(), out.data(), 24); })),
                   static_cast<int>(Errc::inval));
  assert_int_equal(static_cast<int>(code_of([&] { apply(o, m, &l, pose.data(), in.data(), out.data(), 48); })),
                   static_cast<int>(Errc::inval));
  apply(o, m, &l, pose.data(), in.data(), out.data(), 49);
  assert_true(std::abs(out[3 * (24 + 8) + 1] - 0.1) < 1e-15);
}

}  // namespace

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_planted_offsets_recovered), cmocka_unit_test(test_carriers),
      cmocka_unit_test(test_apply_rotates_with_bones), cmocka_unit_test(test_median_and_min_samples),
      cmocka_unit_test(test_errors),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
