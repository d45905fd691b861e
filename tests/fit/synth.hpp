// Synthetic ground truth for the fitting tests and benchmark: hand-designed
// poses (not drawn from any prior) with perturbations, varied shapes, yaw and
// position, 4 cameras around the person, and projected layout keypoints.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "common/random_model.hpp"
#include "core/camera/rig.hpp"
#include "core/fit/joint_limits.hpp"
#include "core/fit/model_keypoints.hpp"

namespace mvfit::synth {

struct Truth {
  std::string name;
  bool hard = false;
  std::vector<double> betas;  // 10
  double pose[72] = {0};
  double trans[3] = {0};
};

inline void set(double* p, int j, double x, double y, double z) {
  p[3 * j] = x;
  p[3 * j + 1] = y;
  p[3 * j + 2] = z;
}

// The base poses: SMPL axes (x left, y up, z forward); see joint_limits.cpp.
struct Base {
  const char* name;
  bool hard;
  void (*make)(double* p);
};

inline const std::vector<Base>& bases() {
  static const std::vector<Base> b = {
      {"relaxed", false, [](double* p) { set(p, 16, 0, 0, -1.2); set(p, 17, 0, 0, 1.2);
                                          set(p, 18, 0, -0.2, 0); set(p, 19, 0, 0.2, 0); }},
      {"t_pose", false, [](double* p) { set(p, 16, 0, 0, -0.1); set(p, 17, 0, 0, 0.1); }},
      {"walk_a", false, [](double* p) { set(p, 1, -0.45, 0, 0.05); set(p, 2, 0.3, 0, -0.05);
                                         set(p, 4, 0.2, 0, 0); set(p, 5, 0.6, 0, 0);
                                         set(p, 16, 0, 0.35, -1.25); set(p, 17, 0, 0.35, 1.25);
                                         set(p, 18, 0, -0.4, 0); set(p, 19, 0, 0.3, 0); }},
      {"walk_b", false, [](double* p) { set(p, 1, 0.3, 0, 0.05); set(p, 2, -0.45, 0, -0.05);
                                         set(p, 4, 0.6, 0, 0); set(p, 5, 0.2, 0, 0);
                                         set(p, 16, 0, -0.35, -1.25); set(p, 17, 0, -0.35, 1.25);
                                         set(p, 18, 0, -0.3, 0); set(p, 19, 0, 0.4, 0); }},
      {"walk_c", false, [](double* p) { set(p, 1, -0.1, 0, 0.05); set(p, 2, -0.1, 0, -0.05);
                                         set(p, 4, 1.0, 0, 0); set(p, 5, 0.1, 0, 0);
                                         set(p, 7, 0.4, 0, 0);
                                         set(p, 16, 0, 0.1, -1.3); set(p, 17, 0, 0.1, 1.3); }},
      {"arms_overhead", true, [](double* p) { set(p, 16, 0, 0, 1.45); set(p, 17, 0, 0, -1.45);
                                              set(p, 13, 0, 0, 0.3); set(p, 14, 0, 0, -0.3);
                                              set(p, 18, 0, -0.2, 0); set(p, 19, 0, 0.2, 0); }},
      {"crossed_arms", true, [](double* p) { set(p, 16, 0, -1.0, -0.9); set(p, 17, 0, 1.0, 0.9);
                                             set(p, 18, 0, -2.1, 0); set(p, 19, 0, 2.1, 0); }},
      {"deep_squat", true, [](double* p) { set(p, 1, -2.0, 0, 0.3); set(p, 2, -2.0, 0, -0.3);
                                           set(p, 4, 2.3, 0, 0); set(p, 5, 2.3, 0, 0);
                                           set(p, 7, -0.5, 0, 0); set(p, 8, -0.5, 0, 0);
                                           set(p, 3, 0.3, 0, 0);
                                           set(p, 16, 0, -1.2, -0.4); set(p, 17, 0, 1.2, 0.4); }},
      {"bending_over", true, [](double* p) { set(p, 1, -0.7, 0, 0); set(p, 2, -0.7, 0, 0);
                                             set(p, 3, 0.5, 0, 0); set(p, 6, 0.4, 0, 0);
                                             set(p, 9, 0.3, 0, 0); set(p, 12, -0.3, 0, 0);
                                             set(p, 16, 0, -0.4, -1.4); set(p, 17, 0, 0.4, 1.4); }},
      {"left_leg_raised", true, [](double* p) { set(p, 1, -1.5, 0, 0.1); set(p, 4, 1.6, 0, 0);
                                                set(p, 16, 0, 0, -0.5); set(p, 17, 0, 0, 0.5); }},
      {"right_kick", true, [](double* p) { set(p, 2, -1.3, 0, -0.1); set(p, 5, 0.15, 0, 0);
                                           set(p, 8, 0.5, 0, 0); set(p, 3, -0.2, 0, 0);
                                           set(p, 16, 0, 0.3, -0.6); set(p, 17, 0, 0.3, 0.6); }},
      {"lunge", false, [](double* p) { set(p, 1, -1.2, 0, 0); set(p, 4, 1.3, 0, 0);
                                       set(p, 2, 0.4, 0, 0); set(p, 5, 0.9, 0, 0);
                                       set(p, 16, 0, 0, -1.3); set(p, 17, 0, 0, 1.3); }},
      {"boxing_guard", true, [](double* p) { set(p, 16, 0, -0.8, -1.1); set(p, 17, 0, 0.8, 1.1);
                                             set(p, 18, 0, -2.3, 0); set(p, 19, 0, 2.3, 0);
                                             set(p, 1, -0.3, 0, 0.1); set(p, 2, 0.1, 0, -0.1);
                                             set(p, 4, 0.4, 0, 0); set(p, 5, 0.3, 0, 0); }},
      {"torso_twist", false, [](double* p) { set(p, 3, 0, 0.3, 0); set(p, 6, 0, 0.3, 0);
                                             set(p, 9, 0, 0.3, 0); set(p, 12, 0, 0.4, 0);
                                             set(p, 16, 0, -0.5, -0.8); set(p, 17, 0, -0.5, 0.8); }},
      {"side_bend", false, [](double* p) { set(p, 3, 0, 0, 0.3); set(p, 6, 0, 0, 0.25);
                                           set(p, 9, 0, 0, 0.2); set(p, 16, 0, 0, 1.2);
                                           set(p, 17, 0, 0, 1.1); }},
      {"star_jump", false, [](double* p) { set(p, 1, 0, 0, 0.5); set(p, 2, 0, 0, -0.5);
                                           set(p, 16, 0, 0, 0.7); set(p, 17, 0, 0, -0.7); }},
      {"sitting", true, [](double* p) { set(p, 1, -1.5, 0, 0.15); set(p, 2, -1.5, 0, -0.15);
                                        set(p, 4, 1.55, 0, 0); set(p, 5, 1.55, 0, 0);
                                        set(p, 16, 0, -0.6, -1.2); set(p, 17, 0, 0.6, 1.2);
                                        set(p, 18, 0, -1.0, 0); set(p, 19, 0, 1.0, 0); }},
      {"reach_up_right", false, [](double* p) { set(p, 17, 0, 0.6, -1.3); set(p, 19, 0, 0.3, 0);
                                                set(p, 16, 0, 0, -1.2); set(p, 9, 0, 0, -0.15); }},
  };
  return b;
}

// n frames: each base pose, perturbed, with a shape, a yaw and a position.
inline std::vector<Truth> make_truths(int n, uint64_t seed) {
  testing::TestRng rng(seed);
  const fit::JointLimits& lim = fit::default_joint_limits();
  std::vector<Truth> out;
  const auto& b = bases();
  for (int i = 0; i < n; ++i) {
    const Base& base = b[static_cast<size_t>(i) % b.size()];
    Truth t;
    t.name = base.name;
    t.hard = base.hard;
    base.make(t.pose);
    const bool perturb = i >= static_cast<int>(b.size());
    for (int k = 3; k < 72; ++k) {
      if (perturb) t.pose[k] += rng.uniform(-0.12, 0.12);
      const double lo = lim.lower[k], hi = lim.upper[k];
      t.pose[k] = std::min(std::max(t.pose[k], lo + 0.05), hi - 0.05);  // strictly inside
    }
    // Global orientation: yaw anywhere, slight tilt; bending over tilts forward.
    const double yaw = rng.uniform(-M_PI, M_PI);
    Eigen::Matrix3d r = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitY()) *
                         Eigen::AngleAxisd(rng.uniform(-0.1, 0.1), Eigen::Vector3d::UnitX()))
                            .toRotationMatrix();
    const Eigen::AngleAxisd aa(r);
    for (int c = 0; c < 3; ++c) t.pose[c] = aa.angle() * aa.axis()[c];
    t.betas.resize(10);
    for (double& v : t.betas) v = rng.uniform(-1.5, 1.5);  // uniform, not the shape prior
    t.trans[0] = rng.uniform(-0.5, 0.5);
    t.trans[1] = rng.uniform(-0.05, 0.05);
    t.trans[2] = rng.uniform(-0.5, 0.5);
    if (std::string(base.name) == "deep_squat" || std::string(base.name) == "sitting") t.trans[1] -= 0.4;
    out.push_back(t);
  }
  return out;
}

// Four cameras on a 4 m circle, 1.4 m high, looking at (0, 0.9, 0).
inline Rig make_rig(int views = 4) {
  std::vector<Camera> cams;
  for (int v = 0; v < views; ++v) {
    const double a = 2.0 * M_PI * v / views + 0.3;
    const Eigen::Vector3d c(4.0 * std::sin(a), 1.4, 4.0 * std::cos(a));
    const Eigen::Vector3d z = (Eigen::Vector3d(0, 0.9, 0) - c).normalized();
    const Eigen::Vector3d x = Eigen::Vector3d(0, -1, 0).cross(z).normalized();
    const Eigen::Vector3d y = z.cross(x);
    Camera cam;
    cam.name = "cam" + std::to_string(v);
    cam.width = 1920;
    cam.height = 1080;
    cam.fx = cam.fy = 1400;
    cam.cx = 960;
    cam.cy = 540;
    cam.R.row(0) = x.transpose();
    cam.R.row(1) = y.transpose();
    cam.R.row(2) = z.transpose();
    cam.t = -cam.R * c;
    cams.push_back(cam);
  }
  return Rig(cams);
}

// Gaussian noise from the tests' portable generator (Box-Muller).
inline double gauss(testing::TestRng& rng) {
  const double u1 = std::max(rng.uniform(), 1e-300), u2 = rng.uniform();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

// The layout keypoints of a truth (3D, K x 3) and their projections
// [view][keypoint][x, y, c] with noise_px Gaussian noise and confidence 0.9.
inline MatX3 truth_keypoints(fit::ModelKeypoints& kp, const Truth& t) {
  fit::KeypointEval ev = kp.make_eval();
  kp.evaluate(t.betas.data(), t.pose, t.trans, false, ev);
  return ev.points;
}

inline std::vector<double> project(const Rig& rig, const MatX3& pts, double noise_px,
                                   testing::TestRng& rng) {
  const int k = static_cast<int>(pts.rows());
  std::vector<double> obs(static_cast<size_t>(rig.size()) * k * 3, 0.0);
  for (int v = 0; v < rig.size(); ++v)
    for (int i = 0; i < k; ++i) {
      Eigen::Vector2d px;
      double* o = &obs[(static_cast<size_t>(v) * k + i) * 3];
      if (!rig[v].project(pts.row(i).transpose(), &px)) continue;  // behind: c = 0
      o[0] = px.x() + noise_px * gauss(rng);
      o[1] = px.y() + noise_px * gauss(rng);
      o[2] = 0.9;
    }
  return obs;
}

}  // namespace mvfit::synth
