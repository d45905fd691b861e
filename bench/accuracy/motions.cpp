#include "motions.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "core/fit/joint_limits.hpp"
#include "core/model/kinematics.hpp"

namespace bench {
namespace {

// SMPL joints (model frame: x = the person's left, y = up, z = front).
// Signs: hip flexion (thigh forward) is -x, knee flexion +x, a forward bend of
// the spine or pelvis +x; the left arm hangs at shoulder z < 0, the right at z > 0;
// shoulder y moves the arm forward (left -y, right +y); elbows bend about y.
enum J { kLHip = 1, kRHip = 2, kSpine1 = 3, kLKnee = 4, kRKnee = 5, kSpine2 = 6, kLAnkle = 7,
         kRAnkle = 8, kSpine3 = 9, kNeck = 12, kLCollar = 13, kRCollar = 14, kHead = 15,
         kLShoulder = 16, kRShoulder = 17, kLElbow = 18, kRElbow = 19 };

struct Pose {
  double p[72] = {0};
  double yaw = 0, pitch = 0;  // global heading about y, forward tilt of the pelvis
  double fwd = 0;             // displacement along the heading (m)
  void set(int j, double x, double y, double z) {
    p[3 * j] = x;
    p[3 * j + 1] = y;
    p[3 * j + 2] = z;
  }
};

double lerp(double a, double b, double s) { return a + (b - a) * s; }
double ramp(double t, double t0, double t1) {  // smooth 0 -> 1 between t0 and t1
  const double x = std::clamp((t - t0) / (t1 - t0), 0.0, 1.0);
  return x * x * (3 - 2 * x);
}
double bump(double t) { return 0.5 - 0.5 * std::cos(M_PI * t); }  // 0 -> 1 -> 0 over 2 s

void relaxed_arms(Pose& q, double swing_l = 0, double swing_r = 0) {
  q.set(kLShoulder, 0, swing_l, -1.2);
  q.set(kRShoulder, 0, swing_r, 1.2);
  q.set(kLElbow, 0, -0.25, 0);
  q.set(kRElbow, 0, 0.25, 0);
}

Pose walk(double t) {
  Pose q;
  const double ph = 2 * M_PI * 0.9 * t;  // 0.9 gait cycles per second, a brisk 1.5 m/s
  q.set(kLHip, -0.45 * std::sin(ph), 0, 0.03);
  q.set(kRHip, 0.45 * std::sin(ph), 0, -0.03);
  q.set(kLKnee, 0.1 + 0.6 * std::max(0.0, std::sin(ph + 1.2)), 0, 0);
  q.set(kRKnee, 0.1 + 0.6 * std::max(0.0, -std::sin(ph + 1.2)), 0, 0);
  q.set(kLAnkle, -0.1 * std::sin(ph), 0, 0);
  q.set(kRAnkle, 0.1 * std::sin(ph), 0, 0);
  q.set(kSpine2, 0.05, 0.08 * std::sin(ph), 0);
  relaxed_arms(q, 0.35 * std::sin(ph), 0.35 * std::sin(ph));
  q.yaw = 0.9;
  q.fwd = -1.5 + 1.5 * t;  // crosses the room: 3 m in 2 s, to the edges of some views
  return q;
}

Pose boxing(double t) {
  Pose q;
  const double w = std::sin(2 * M_PI * 1.0 * t);  // one right and one left punch per second
  const double pr = std::pow(std::max(0.0, w), 1.5), pl = std::pow(std::max(0.0, -w), 1.5);
  q.set(kLShoulder, 0, lerp(-0.8, -1.45, pl), lerp(-1.1, -0.15, pl));
  q.set(kRShoulder, 0, lerp(0.8, 1.45, pr), lerp(1.1, 0.15, pr));
  q.set(kLElbow, 0, lerp(-2.3, -0.15, pl), 0);
  q.set(kRElbow, 0, lerp(2.3, 0.15, pr), 0);
  q.set(kSpine2, 0.05, 0.25 * (pr - pl), 0);
  q.set(kSpine3, 0.05, 0.15 * (pr - pl), 0);
  q.set(kLHip, -0.35, 0, 0.12);
  q.set(kRHip, -0.2, 0, -0.12);
  q.set(kLKnee, 0.45, 0, 0);
  q.set(kRKnee, 0.35, 0, 0);
  q.set(kLAnkle, -0.1, 0, 0);
  q.set(kRAnkle, -0.1, 0, 0);
  q.pitch = 0.1;
  q.yaw = -0.4;
  return q;
}

Pose squat(double t) {
  Pose q;
  const double s = bump(t);
  q.pitch = 0.35 * s;
  q.set(kLHip, -1.6 * s, 0, 0.12 * s);
  q.set(kRHip, -1.6 * s, 0, -0.12 * s);
  q.set(kLKnee, 1.9 * s, 0, 0);
  q.set(kRKnee, 1.9 * s, 0, 0);
  q.set(kLAnkle, -0.6 * s, 0, 0);
  q.set(kRAnkle, -0.6 * s, 0, 0);
  q.set(kSpine1, 0.15 * s, 0, 0);
  q.set(kNeck, -0.2 * s, 0, 0);
  // Arms forward for balance.
  q.set(kLShoulder, 0, -1.2 * s, -1.2 * (1 - s));
  q.set(kRShoulder, 0, 1.2 * s, 1.2 * (1 - s));
  q.set(kLElbow, 0, -0.2, 0);
  q.set(kRElbow, 0, 0.2, 0);
  q.yaw = 2.3;
  return q;
}

Pose bend_over(double t) {
  Pose q;
  const double s = bump(t);
  q.pitch = 0.9 * s;  // the pelvis tips forward, the thighs stay vertical
  q.set(kLHip, -0.85 * s, 0, 0.03);
  q.set(kRHip, -0.85 * s, 0, -0.03);
  q.set(kLKnee, 0.1 * s, 0, 0);
  q.set(kRKnee, 0.1 * s, 0, 0);
  q.set(kSpine1, 0.3 * s, 0, 0);
  q.set(kSpine2, 0.25 * s, 0, 0);
  q.set(kSpine3, 0.2 * s, 0, 0);
  q.set(kNeck, -0.35 * s, 0, 0);
  q.set(kLShoulder, 0, -0.5 * s, -1.3);
  q.set(kRShoulder, 0, 0.5 * s, 1.3);
  q.set(kLElbow, 0, -0.2, 0);
  q.set(kRElbow, 0, 0.2, 0);
  q.yaw = -2.0;
  return q;
}

Pose crossed_arms(double t) {
  Pose q;
  const double s = ramp(t, 0.1, 0.9);
  q.set(kLShoulder, 0, lerp(0, -1.0, s), lerp(-1.2, -0.9, s));
  q.set(kRShoulder, 0, lerp(0, 1.0, s), lerp(1.2, 0.9, s));
  q.set(kLElbow, 0, lerp(-0.2, -2.1, s), 0);
  q.set(kRElbow, 0, lerp(0.2, 2.1, s), 0);
  q.set(kSpine2, 0.04 * std::sin(2 * M_PI * 0.5 * t), 0.1 * std::sin(M_PI * t), 0);
  q.set(kHead, 0.1, 0.3 * std::sin(M_PI * t), 0);
  q.yaw = 0.2;
  return q;
}

Pose sitting(double t) {
  Pose q;
  const double s = ramp(t, 0.0, 1.3);  // sits down, then stays
  q.set(kLHip, -1.5 * s, 0, 0.15 * s);
  q.set(kRHip, -1.5 * s, 0, -0.15 * s);
  q.set(kLKnee, 1.55 * s, 0, 0);
  q.set(kRKnee, 1.55 * s, 0, 0);
  q.set(kSpine1, 0.25 * s * (1 - s) * 4 * 0.5, 0, 0);  // leans forward while sitting down
  q.set(kLShoulder, 0, -0.6 * s, -1.2);
  q.set(kRShoulder, 0, 0.6 * s, 1.2);
  q.set(kLElbow, 0, lerp(-0.2, -1.0, s), 0);
  q.set(kRElbow, 0, lerp(0.2, 1.0, s), 0);
  q.yaw = 3.0;
  return q;
}

Pose leg_raised(double t) {
  Pose q;
  const double s = bump(t);
  q.set(kLHip, -1.5 * s, 0, 0.1 * s);
  q.set(kLKnee, 1.6 * s, 0, 0);
  q.set(kRKnee, 0.1 * s, 0, 0);
  q.set(kLAnkle, 0.3 * s, 0, 0);
  // Arms out for balance.
  q.set(kLShoulder, 0, 0, lerp(-1.2, -0.45, s));
  q.set(kRShoulder, 0, 0, lerp(1.2, 0.45, s));
  q.set(kLElbow, 0, -0.2, 0);
  q.set(kRElbow, 0, 0.2, 0);
  q.set(kSpine2, 0, 0, -0.1 * s);
  q.yaw = 1.6;
  return q;
}

Pose turning(double t) {
  Pose q;
  const double ph = 2 * M_PI * 1.5 * t;  // small steps while turning
  q.set(kLHip, -0.3 * std::max(0.0, std::sin(ph)), 0, 0.05);
  q.set(kRHip, -0.3 * std::max(0.0, -std::sin(ph)), 0, -0.05);
  q.set(kLKnee, 0.1 + 0.45 * std::max(0.0, std::sin(ph)), 0, 0);
  q.set(kRKnee, 0.1 + 0.45 * std::max(0.0, -std::sin(ph)), 0, 0);
  q.set(kLShoulder, 0, 0.2, -1.0);
  q.set(kRShoulder, 0, -0.2, 1.0);
  q.set(kLElbow, 0, -0.5, 0);
  q.set(kRElbow, 0, 0.5, 0);
  q.set(kLCollar, 0, 0, 0.05);
  q.set(kRCollar, 0, 0, -0.05);
  q.yaw = -1.0 + 1.5 * M_PI * t / 2.0;  // 270 degrees in 2 s
  return q;
}

using MotionFn = Pose (*)(double);
const MotionFn kMotions[] = {walk, boxing, squat, bend_over, crossed_arms, sitting, leg_raised, turning};

// Deterministic, portable uniform numbers (splitmix64).
double uniform(uint64_t& s, double lo, double hi) {
  uint64_t z = (s += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return lo + (hi - lo) * static_cast<double>(z >> 11) * 0x1.0p-53;
}

}  // namespace

const std::vector<std::string>& motion_names() {
  static const std::vector<std::string> n = {"walk",    "boxing",  "squat",      "bend over",
                                             "crossed arms", "sitting", "leg raised", "turning"};
  return n;
}

std::vector<double> subject_betas(int s) {
  // Four people: tall and slim, short and broad, and two in between; the rest
  // of the coefficients small random values (not the mean shape).
  static const double first[4][3] = {{1.2, -0.8, 0.4}, {-1.3, 1.1, -0.5}, {0.4, 0.6, 1.0}, {-0.5, -0.6, -1.1}};
  uint64_t seed = 1234 + static_cast<uint64_t>(s);
  std::vector<double> b(10);
  for (int i = 0; i < 10; ++i) b[i] = i < 3 ? first[s % 4][i] : uniform(seed, -0.8, 0.8);
  return b;
}

Motion make_motion(const mvfit::Model& model, int m, int frames) {
  Motion out;
  out.name = motion_names()[static_cast<size_t>(m)];
  const mvfit::fit::JointLimits& lim = mvfit::fit::default_joint_limits();
  const std::vector<double> betas = subject_betas(m % 4);
  std::vector<double> joints(24 * 3);
  for (int f = 0; f < frames; ++f) {
    const double t = 2.0 * f / frames;
    Pose q = kMotions[m](t);
    BodyParams b;
    b.betas = betas;
    for (int k = 3; k < 72; ++k) {
      const double lo = lim.lower[k] + 0.05, hi = lim.upper[k] - 0.05;
      b.pose[k] = lo < hi ? std::clamp(q.p[k], lo, hi) : 0.5 * (lim.lower[k] + lim.upper[k]);
    }
    const Eigen::Matrix3d R = (Eigen::AngleAxisd(q.yaw, Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(q.pitch, Eigen::Vector3d::UnitX())).toRotationMatrix();
    const Eigen::AngleAxisd aa(R);
    for (int c = 0; c < 3; ++c) b.pose[c] = aa.angle() * aa.axis()[c];
    b.trans[0] = q.fwd * std::sin(q.yaw) + 0.1;
    b.trans[2] = q.fwd * std::cos(q.yaw) - 0.1;
    mvfit::forward(model, b.betas.data(), 10, b.pose, b.trans, nullptr, joints.data());
    b.trans[1] = 0.08 - std::min(joints[3 * kLAnkle + 1], joints[3 * kRAnkle + 1]);
    out.frames.push_back(b);
  }
  return out;
}

}  // namespace bench
