// Skinning quality of the default body under extreme but human poses
// (tests/common/extreme_poses.hpp), three properties a user sees:
//
//  trunk:    when only the collars and arms move, the skin over the rib cage and
//            the back - vertices of the torso column (between spine1's and 2 cm
//            above the neck's height, inside the shoulder joints) at least 18 cm
//            from both shoulder joints - moves at most 10 mm. Nothing there is
//            carried by an arm or a clavicle. The retired mannequin's collar joints
//            owned its chest (weights up to 0.8) and swung it 13-22 mm in these
//            poses: the chest "ball" of its demo, which the fit's collar turns
//            grew to centimetres.
//  balloon:  no vertex moves more than 30 mm farther from the bone that carries
//            it - its dominant joint's (a bone is the segment from the joint to
//            each child joint; a leaf joint's ends at a point along its parent
//            bone) - than it was at rest. A vertex one bone carries keeps that
//            distance exactly, and that bone moves with the vertex's dominant
//            rigid image, so other bones coming close (a thigh to the belly) or
//            going away (an arm from the armpit) do not count.
//  collapse: nor does that distance fall more than 30 mm below sigma^2 times its
//            rest value, sigma the smallest singular value of the vertex's
//            blended rotation sum_k w_k Q_k. A 50/50 vertex on the inner side of a
//            hinge bent by phi ends at cos^2(phi / 2) = sigma^2 of its rest
//            distance under any linear blend skinning (the candy-wrapper loss of
//            every LBS model, SMPL's without its pose correctives included).
//  Where bones that do not share a pivot blend - the shoulder girdle, skin shared
//  by the chest, the clavicle and the upper arm, in this body as in SMPL's
//  weights - LBS departs from both by itself; this body reaches 26 mm there when
//  the arms go overhead, the mannequin 19 mm. 30 mm is where a bulge or a fold of
//  the shoulder reads at a glance on a body 80-150 mm thick (the mannequin's chest
//  ball was 50-60 mm on its demo's fits); the margin is 15 % of the worst case.
//
// Run with a model path (.npz, or "-" for the default) to measure another model,
// and a text file of poses (72 numbers per line, e.g. a fit's output) to also print
// the worst of those: `test_skinning [MODEL|- [POSES.txt]]`.
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "common/extreme_poses.hpp"
#include "core/model/kinematics.hpp"
#include "io/npz/default_model.hpp"
#include "io/npz/npz.hpp"

// cmocka last: it defines a fail() macro that clashes with mvfit::fail.
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
extern "C" {
#include <cmocka.h>
}

namespace {

using mvfit::Model;
using mvfit::kSmplJoints;
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

constexpr double kMinWeight = 0.05;       // weights listed in the report
constexpr double kTrunkMax = 0.010;
constexpr double kTrunkShoulderDist = 0.18;
constexpr double kBalloonMax = 0.030;
constexpr double kCollapseTol = 0.030;

const char* g_model_path = nullptr;
const char* g_poses_path = nullptr;

const Model& model() {
  static const Model m =
      g_model_path ? mvfit::io::load_model_npz(g_model_path) : mvfit::io::default_model();
  return m;
}

int joint(const char* name) {
  for (int j = 0; j < kSmplJoints; ++j)
    if (std::string(mvfit::joint_name(j)) == name) return j;
  return -1;
}

// Leaf joints' bones end this far beyond the joint, in units of the parent bone:
// head top (skull height ~2 neck lengths), finger tips (~ the palm), toe tips.
double leaf_extension(int j) {
  const std::string n = mvfit::joint_name(j);
  if (n == "head") return 2.0;
  if (n.find("hand") != std::string::npos) return 1.0;
  return 0.5;  // feet
}

struct Skeleton {
  std::array<Vec3, kSmplJoints> joint;
  std::array<Mat3, kSmplJoints> rot;  // world rotation of each joint
  std::array<std::vector<std::pair<Vec3, Vec3>>, kSmplJoints> seg;
};

Skeleton skeleton(const Model& m, const std::vector<double>& pose) {
  Skeleton s;
  std::vector<double> jp(3 * kSmplJoints);
  mvfit::forward(m, nullptr, 0, pose.data(), nullptr, nullptr, jp.data());
  for (int j = 0; j < kSmplJoints; ++j) s.joint[j] = Vec3(jp[3 * j], jp[3 * j + 1], jp[3 * j + 2]);
  for (int j : m.order) {
    const Vec3 aa(pose[3 * j], pose[3 * j + 1], pose[3 * j + 2]);
    const Mat3 r = aa.norm() > 0 ? Eigen::AngleAxisd(aa.norm(), aa.normalized()).toRotationMatrix()
                                 : Mat3::Identity();
    s.rot[j] = m.parents[j] < 0 ? r : Mat3(s.rot[m.parents[j]] * r);
  }
  for (int j = 0; j < kSmplJoints; ++j) {
    for (int c = 1; c < kSmplJoints; ++c)
      if (m.parents[c] == j) s.seg[j].push_back({s.joint[j], s.joint[c]});
    if (s.seg[j].empty()) {
      const Vec3 rest = m.j_template.row(j).transpose();
      const Vec3 along = rest - m.j_template.row(m.parents[j]).transpose();
      s.seg[j].push_back({s.joint[j], s.joint[j] + s.rot[j] * (leaf_extension(j) * along)});
    }
  }
  return s;
}

double seg_dist(const Vec3& p, const std::pair<Vec3, Vec3>& s) {
  const Vec3 d = s.second - s.first;
  const double t = std::clamp((p - s.first).dot(d) / std::max(d.squaredNorm(), 1e-12), 0.0, 1.0);
  return (p - (s.first + t * d)).norm();
}

double joint_dist(const Skeleton& s, int j, const Vec3& p) {
  double best = 1e9;
  for (const auto& sg : s.seg[j]) best = std::min(best, seg_dist(p, sg));
  return best;
}

Vec3 vtx(const double* v, int i) { return Vec3(v[3 * i], v[3 * i + 1], v[3 * i + 2]); }

struct Worst {
  double value = -1e9;
  int vertex = -1;
  void update(double x, int i) {
    if (x > value) value = x, vertex = i;
  }
};

struct PoseScore {
  Worst trunk, balloon, collapse;
};

// Torso-column vertices far from both shoulders (see the file comment).
std::vector<int> rib_cage_vertices(const Model& m) {
  const int ls = joint("left_shoulder"), rs = joint("right_shoulder");
  const double lo = m.j_template(joint("spine1"), 1), hi = m.j_template(joint("neck"), 1) + 0.02;
  const double half_width = std::min(m.j_template(ls, 0), -m.j_template(rs, 0));
  std::vector<int> out;
  for (int i = 0; i < m.num_vertices(); ++i) {
    const Vec3 p = m.v_template.row(i).transpose();
    const double d = std::min((p - m.j_template.row(ls).transpose()).norm(),
                              (p - m.j_template.row(rs).transpose()).norm());
    if (d >= kTrunkShoulderDist && p.y() > lo && p.y() < hi && std::abs(p.x()) < half_width)
      out.push_back(i);
  }
  return out;
}

// Whether only collars and arm joints turn in this pose.
bool arms_only(const std::vector<double>& pose) {
  for (int j = 0; j < kSmplJoints; ++j) {
    const std::string n = mvfit::joint_name(j);
    const bool arm = n.find("collar") != std::string::npos || n.find("shoulder") != std::string::npos ||
                     n.find("elbow") != std::string::npos || n.find("wrist") != std::string::npos ||
                     n.find("hand") != std::string::npos;
    if (!arm && (pose[3 * j] != 0 || pose[3 * j + 1] != 0 || pose[3 * j + 2] != 0)) return false;
  }
  return true;
}

PoseScore score(const Model& m, const std::vector<double>& pose) {
  const int n = m.num_vertices();
  const Skeleton s0 = skeleton(m, std::vector<double>(72, 0.0)), s1 = skeleton(m, pose);
  std::vector<double> v1(3 * n);
  mvfit::forward(m, nullptr, 0, pose.data(), nullptr, v1.data(), nullptr);
  const double* v0 = m.v_template.data();
  PoseScore out;
  if (arms_only(pose))
    for (int i : rib_cage_vertices(m)) out.trunk.update((vtx(v1.data(), i) - vtx(v0, i)).norm(), i);
  for (int i = 0; i < n; ++i) {
    // The bone that carries the vertex: its dominant joint's. It moves rigidly
    // with the vertex's dominant rigid image, so other bones coming close (a thigh
    // to the belly in a squat) or going away (an arm from the armpit) do not count.
    int k = 0;
    Mat3 M = Mat3::Zero();
    for (int j = 0; j < kSmplJoints; ++j) {
      M += m.weights(i, j) * s1.rot[j];
      if (m.weights(i, j) > m.weights(i, k)) k = j;
    }
    const double r0 = joint_dist(s0, k, vtx(v0, i)), r1 = joint_dist(s1, k, vtx(v1.data(), i));
    out.balloon.update(r1 - r0, i);
    // Linear blend skinning's own shrink here: sigma^2 = the smallest eigenvalue
    // of M^T M (1 when the vertex's bones turn together).
    const double sigma2 = Eigen::SelfAdjointEigenSolver<Mat3>(M.transpose() * M).eigenvalues()[0];
    out.collapse.update(sigma2 * r0 - r1, i);
  }
  return out;
}

std::string weights_of(const Model& m, int i) {
  std::string s;
  for (int j = 0; i >= 0 && j < kSmplJoints; ++j)
    if (m.weights(i, j) >= kMinWeight) {
      char buf[64];
      std::snprintf(buf, sizeof buf, "%s%s %.2f", s.empty() ? "" : ", ", mvfit::joint_name(j),
                    m.weights(i, j));
      s += buf;
    }
  return s;
}

void print_row(const Model& m, const std::string& name, const PoseScore& sc) {
  char trunk[32] = "-";
  if (sc.trunk.vertex >= 0) std::snprintf(trunk, sizeof trunk, "%.1f", 1000 * sc.trunk.value);
  std::printf("%-28s %9s %9.1f %9.1f   balloon at %d [%s], collapse at %d [%s]\n", name.c_str(),
              trunk, 1000 * sc.balloon.value, 1000 * sc.collapse.value, sc.balloon.vertex,
              weights_of(m, sc.balloon.vertex).c_str(), sc.collapse.vertex,
              weights_of(m, sc.collapse.vertex).c_str());
}

void test_extreme_poses(void**) {
  const Model& m = model();
  std::printf("model '%s': %d vertices, %zu rib-cage vertices for the trunk check\n",
              m.name.c_str(), m.num_vertices(), rib_cage_vertices(m).size());
  std::printf("%-28s %9s %9s %9s   (mm; limits %.0f, %.0f, %.0f)\n", "pose", "trunk", "balloon",
              "collapse", 1000 * kTrunkMax, 1000 * kBalloonMax, 1000 * kCollapseTol);
  Worst trunk, balloon, collapse;
  int arm_poses = 0;
  for (const auto& np : mvfit::testing::extreme_poses()) {
    const PoseScore sc = score(m, np.pose);
    print_row(m, np.name, sc);
    if (sc.trunk.vertex >= 0) ++arm_poses, trunk.update(sc.trunk.value, sc.trunk.vertex);
    balloon.update(sc.balloon.value, sc.balloon.vertex);
    collapse.update(sc.collapse.value, sc.collapse.vertex);
  }
  std::printf("worst: trunk %.1f mm, balloon %.1f mm, collapse below sigma^2 r %.1f mm\n",
              1000 * trunk.value, 1000 * balloon.value, 1000 * collapse.value);
  if (g_poses_path) {  // diagnostics only: printed, not asserted
    std::FILE* f = std::fopen(g_poses_path, "r");
    assert_non_null(f);
    std::vector<double> p(72);
    PoseScore all;
    int count = 0;
    for (;; ++count) {
      int got = 0;
      for (double& x : p) got += std::fscanf(f, "%lf", &x) == 1;
      if (got != 72) break;
      const PoseScore sc = score(m, p);
      all.balloon.update(sc.balloon.value, sc.balloon.vertex);
      all.collapse.update(sc.collapse.value, sc.collapse.vertex);
    }
    std::fclose(f);
    print_row(m, std::to_string(count) + " poses of the file", all);
  }
  assert_true(arm_poses >= 3);  // the library has arm-only poses for the trunk check
  assert_true(trunk.value <= kTrunkMax);
  assert_true(balloon.value <= kBalloonMax);
  assert_true(collapse.value <= kCollapseTol);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 1 && std::string(argv[1]) != "-") g_model_path = argv[1];
  if (argc > 2) g_poses_path = argv[2];
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_extreme_poses)};
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
