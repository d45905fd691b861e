#include "core/fit/init.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

#include <Eigen/LU>
#include <Eigen/SVD>

#include "core/common/error.hpp"
#include "core/fit/rotation.hpp"

namespace mvfit::fit {

void a_pose(const Model& model, double* pose) {
  std::fill(pose, pose + model.num_pose_params(), 0.0);
  const double down = 0.785;  // 45 degrees
  const struct {
    const char* joint;
    int axis;
    double angle;
  } kA[] = {{"left_shoulder", 2, -down},  // arm (+x) rotates down about z
            {"right_shoulder", 2, down},
            {"left_elbow", 1, -0.15},  // elbows slightly bent (forward)
            {"right_elbow", 1, 0.15},
            {"left_knee", 0, 0.05},
            {"right_knee", 0, 0.05}};
  for (const auto& a : kA) {
    const int j = model.find_joint(a.joint);
    if (j > 0) pose[3 * j + a.axis] = a.angle;
  }
}

bool is_torso_keypoint(const FitKeypoint& k, const Model& model) {
  // SMPL's pelvis, hips, spine, neck, collars and shoulders.
  static const bool kTorso[kSmplJoints] = {1, 1, 1, 1, 0, 0, 1, 0, 0, 1, 0, 0,
                                           1, 1, 1, 0, 1, 1, 0, 0, 0, 0, 0, 0};
  if (k.sources.empty()) return false;
  for (const KeypointSource& s : k.sources) {
    if (s.joint < 0 || s.joint >= model.num_joints()) return false;
    const std::string& name = model.joint_names[static_cast<size_t>(s.joint)];
    bool torso = false;
    for (int j = 0; j < kSmplJoints && !torso; ++j) torso = kTorso[j] && name == joint_name(j);
    if (!torso) return false;
  }
  return true;
}

namespace {

// Weighted Kabsch: R, t minimising sum w |R m + t - y|^2 (det R = +1).
bool kabsch(const std::vector<Eigen::Vector3d>& m, const std::vector<Eigen::Vector3d>& y,
            const std::vector<double>& w, Eigen::Matrix3d& r, Eigen::Vector3d& t) {
  double ws = 0;
  Eigen::Vector3d cm = Eigen::Vector3d::Zero(), cy = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < m.size(); ++i) {
    ws += w[i];
    cm += w[i] * m[i];
    cy += w[i] * y[i];
  }
  if (!(ws > 0)) return false;
  cm /= ws;
  cy /= ws;
  Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
  for (size_t i = 0; i < m.size(); ++i) h += w[i] * (m[i] - cm) * (y[i] - cy).transpose();
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Vector3d sv = svd.singularValues();
  if (!(sv[1] > 1e-9 * std::max(sv[0], 1e-30))) return false;  // collinear points
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  d(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0 ? -1.0 : 1.0;
  r = svd.matrixV() * d * svd.matrixU().transpose();
  t = cy - r * cm;
  return true;
}

}  // namespace

TorsoAlignment align_torso(ModelKeypoints& kp, const double* betas, const double* pose,
                           const MatX3& target, const std::vector<double>& conf) {
  std::vector<double> p(pose, pose + kp.model().num_pose_params());
  p[0] = p[1] = p[2] = 0.0;
  const double zero[3] = {0, 0, 0};
  KeypointEval ev = kp.make_eval();
  kp.evaluate(betas, p.data(), zero, false, ev);
  const Eigen::Vector3d root = kp.joints().row(0).transpose();
  TorsoAlignment out;
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<Eigen::Vector3d> m, y;
    std::vector<double> w;
    for (int k = 0; k < kp.layout().size(); ++k) {
      const FitKeypoint& key = kp.layout().keypoints[k];
      if (!(conf[k] > 0.0) || !key.attached()) continue;
      if (pass == 0 && !is_torso_keypoint(key, kp.model())) continue;
      m.push_back(ev.points.row(k).transpose());
      y.push_back(target.row(k).transpose());
      w.push_back(conf[k]);
    }
    Eigen::Matrix3d r;
    Eigen::Vector3d t;
    if (m.size() >= 3 && kabsch(m, y, w, r, t)) {
      // The model rotates about its root joint: posed = R (x - root) + root + gamma.
      const Eigen::Vector3d aa = rotation_log(r);
      const Eigen::Vector3d gamma = t + r * root - root;
      for (int c = 0; c < 3; ++c) {
        out.global_orient[c] = aa[c];
        out.trans[c] = gamma[c];
      }
      out.points_used = static_cast<int>(m.size());
      out.from_torso = pass == 0;
      return out;
    }
  }
  fail(Errc::nodata, "fewer than three non-collinear keypoints were triangulated: "
                     "the body's orientation cannot be initialized");
}

bool best_translation(ModelKeypoints& kp, const double* betas, const double* pose,
                      const MatX3& target, const std::vector<double>& conf, double trans[3]) {
  const double zero[3] = {0, 0, 0};
  KeypointEval ev = kp.make_eval();
  kp.evaluate(betas, pose, zero, false, ev);
  double ws = 0;
  Eigen::Vector3d acc = Eigen::Vector3d::Zero();
  for (int k = 0; k < kp.layout().size(); ++k) {
    if (!(conf[k] > 0.0) || !kp.layout().keypoints[k].attached()) continue;
    ws += conf[k];
    acc += conf[k] * (target.row(k) - ev.points.row(k)).transpose();
  }
  if (!(ws > 0)) return false;
  for (int c = 0; c < 3; ++c) trans[c] = acc[c] / ws;
  return true;
}

}  // namespace mvfit::fit
