// A library of extreme but human poses (SMPL axis-angle, 72 values) for the
// skinning-quality test and the pictures: arms overhead, behind the back, hands on
// hips with the collars pulled back, a shrug, a hug, a deep squat, a twisted
// torso, full elbow and knee flexion, a high kick. Axes are SMPL's rest axes: x the person's left, y up, z
// forward; each joint's rotation is built from elementary rotations applied in
// order (the first one listed acts first on the segment below the joint).
#pragma once

#include <Eigen/Geometry>
#include <initializer_list>
#include <string>
#include <utility>
#include <vector>

namespace mvfit::testing {

struct NamedPose {
  std::string name;
  std::vector<double> pose;  // 72
};

struct Turn {
  char axis;     // 'x', 'y' or 'z'
  double angle;  // radians
};

// The rotation turns[n-1] * ... * turns[0] as axis-angle into p[3j..3j+2].
template <class Turns>
void set_joint(std::vector<double>& p, int j, const Turns& turns) {
  Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
  for (const Turn& t : turns) {
    const Eigen::Vector3d ax = t.axis == 'x' ? Eigen::Vector3d::UnitX()
                               : t.axis == 'y' ? Eigen::Vector3d::UnitY()
                                               : Eigen::Vector3d::UnitZ();
    r = Eigen::AngleAxisd(t.angle, ax).toRotationMatrix() * r;
  }
  const Eigen::AngleAxisd aa(r);
  for (int c = 0; c < 3; ++c) p[3 * j + c] = aa.angle() * aa.axis()[c];
}
inline void set_joint(std::vector<double>& p, int j, std::initializer_list<Turn> turns) {
  set_joint<std::initializer_list<Turn>>(p, j, turns);
}

// The left joint gets turns, the right joint their mirror image (x -> -x: the
// y and z angles change sign).
inline void set_both(std::vector<double>& p, int left, int right, std::initializer_list<Turn> turns) {
  set_joint(p, left, turns);
  std::vector<Turn> m;
  for (const Turn& t : turns) m.push_back({t.axis, t.axis == 'x' ? t.angle : -t.angle});
  set_joint(p, right, m);
}

// SMPL joint indices used below.
enum : int {
  kPelvis = 0, kLHip = 1, kRHip = 2, kSpine1 = 3, kLKnee = 4, kRKnee = 5, kSpine2 = 6,
  kLAnkle = 7, kRAnkle = 8, kSpine3 = 9, kNeck = 12, kLCollar = 13, kRCollar = 14, kHead = 15,
  kLShoulder = 16, kRShoulder = 17, kLElbow = 18, kRElbow = 19, kLWrist = 20, kRWrist = 21
};

inline std::vector<NamedPose> extreme_poses() {
  std::vector<NamedPose> out;
  auto add = [&](const char* name, auto&& build) {
    std::vector<double> p(72, 0.0);
    build(p);
    out.push_back({name, std::move(p)});
  };
  add("arms overhead", [](std::vector<double>& p) {
    // From the T-pose's horizontal arms to vertical: 90 degrees, a sixth of it at
    // the collar (the shoulder blade's share).
    set_both(p, kLCollar, kRCollar, {{'z', 0.3}});
    set_both(p, kLShoulder, kRShoulder, {{'z', 1.25}});
  });
  add("hands behind back", [](std::vector<double>& p) {
    // Arm turned inwards about itself (86 degrees, about the most a shoulder
    // does), lowered to the side and swung back 40 degrees; the bent elbow then
    // brings the forearm behind the back to the other hand.
    set_both(p, kLShoulder, kRShoulder, {{'x', 1.5}, {'z', -1.35}, {'x', 0.7}});
    set_both(p, kLElbow, kRElbow, {{'y', -1.6}});
  });
  add("hands on hips, collar back", [](std::vector<double>& p) {
    // Arm turned inwards about itself (70 degrees) and lowered half-way: the bent
    // elbow points out and the forearm runs down and in to the hip. The collars
    // pull the shoulders back 17 degrees (the shoulder blades' retraction).
    set_both(p, kLCollar, kRCollar, {{'y', 0.3}});
    set_both(p, kLShoulder, kRShoulder, {{'x', 1.2}, {'z', -0.85}, {'x', 0.3}});
    set_both(p, kLElbow, kRElbow, {{'y', -1.75}});
  });
  add("shrug, arms down", [](std::vector<double>& p) {
    set_both(p, kLCollar, kRCollar, {{'z', 0.4}});
    set_both(p, kLShoulder, kRShoulder, {{'z', -1.3}});
  });
  add("hug", [](std::vector<double>& p) {
    // Shoulders drawn forward (the collars), arms forward, elbows bent.
    set_both(p, kLCollar, kRCollar, {{'y', -0.4}});
    set_both(p, kLShoulder, kRShoulder, {{'y', -1.2}});
    set_both(p, kLElbow, kRElbow, {{'y', -1.0}});
  });
  add("deep squat", [](std::vector<double>& p) {
    set_both(p, kLHip, kRHip, {{'x', -2.1}, {'z', 0.3}});
    set_both(p, kLKnee, kRKnee, {{'x', 2.35}});
    set_both(p, kLAnkle, kRAnkle, {{'x', -0.45}});
    set_joint(p, kSpine1, {{'x', 0.35}});
    set_joint(p, kSpine2, {{'x', 0.2}});
    set_both(p, kLShoulder, kRShoulder, {{'y', -1.2}, {'z', -0.3}});
  });
  add("twisted torso", [](std::vector<double>& p) {
    set_joint(p, kSpine1, {{'y', 0.35}});
    set_joint(p, kSpine2, {{'y', 0.35}});
    set_joint(p, kSpine3, {{'y', 0.35}});
    set_joint(p, kNeck, {{'y', 0.3}});
    set_both(p, kLShoulder, kRShoulder, {{'z', -1.2}});
  });
  add("full flexion", [](std::vector<double>& p) {
    set_both(p, kLShoulder, kRShoulder, {{'z', -1.0}, {'y', -0.6}});
    set_both(p, kLElbow, kRElbow, {{'y', -2.45}});
    set_both(p, kLHip, kRHip, {{'x', -1.6}});
    set_both(p, kLKnee, kRKnee, {{'x', 2.45}});
  });
  add("high kick", [](std::vector<double>& p) {
    set_joint(p, kLHip, {{'x', -1.75}});
    set_joint(p, kRHip, {{'x', 0.3}});
    set_joint(p, kSpine1, {{'x', -0.15}});
    set_both(p, kLShoulder, kRShoulder, {{'z', 0.6}});
  });
  return out;
}

}  // namespace mvfit::testing
