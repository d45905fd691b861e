// The hand-tuned pose prior (the default before the learned one, learned_prior.cpp):
// a Gaussian per joint axis around a relaxed pose.
//
// Why it keeps poses human: SMPL's axes at every joint are aligned with the
// bone in the T pose (x along the arms, y along the spine and legs), so each
// axis-angle component is one anatomical motion. Hinge joints (knees, elbows)
// get a wide deviation about their hinge axis and tight ones elsewhere, twists
// about the bone are tight everywhere (a twisted forearm or shin is invisible to
// keypoints but would look wrong on the mesh), and joints that keypoints cannot
// see (feet, hands, collars) are held near rest. The joint limits
// (joint_limits.cpp) bound the same components hard; this prior decides within
// the limits when the data do not.
#include <cmath>

#include "core/common/error.hpp"
#include "core/fit/pose_prior.hpp"

namespace mvfit::fit {
namespace {

struct JointPrior {
  int joint;               // SMPL joint index (1..23)
  double mean[3];          // relaxed pose, axis-angle components (rad)
  double sigma[3];         // standard deviations (rad)
};

// Axes: x = person's left, y = up, z = forward (SMPL rest frame).
const JointPrior kTable[] = {
    {1, {-0.05, 0.0, 0.05}, {0.8, 0.3, 0.4}},     // left hip: x flexion(-), z abduction(+)
    {2, {-0.05, 0.0, -0.05}, {0.8, 0.3, 0.4}},    // right hip
    {3, {0.05, 0.0, 0.0}, {0.35, 0.2, 0.2}},      // spine1: x forward bend(+)
    {4, {0.15, 0.0, 0.0}, {0.9, 0.08, 0.06}},     // left knee: x flexion(+), hinge
    {5, {0.15, 0.0, 0.0}, {0.9, 0.08, 0.06}},     // right knee
    {6, {0.05, 0.0, 0.0}, {0.35, 0.2, 0.2}},      // spine2
    {7, {0.0, 0.0, 0.0}, {0.35, 0.12, 0.2}},      // left ankle
    {8, {0.0, 0.0, 0.0}, {0.35, 0.12, 0.2}},      // right ankle
    {9, {0.05, 0.0, 0.0}, {0.35, 0.2, 0.2}},      // spine3
    {10, {0.0, 0.0, 0.0}, {0.15, 0.1, 0.1}},      // left foot (toes)
    {11, {0.0, 0.0, 0.0}, {0.15, 0.1, 0.1}},      // right foot
    {12, {0.0, 0.0, 0.0}, {0.35, 0.4, 0.25}},     // neck
    {13, {0.0, 0.0, 0.0}, {0.1, 0.15, 0.2}},      // left collar: x twist
    {14, {0.0, 0.0, 0.0}, {0.1, 0.15, 0.2}},      // right collar
    {15, {0.0, 0.0, 0.0}, {0.3, 0.4, 0.25}},      // head
    {16, {0.0, 0.0, -0.9}, {0.4, 0.8, 0.8}},      // left shoulder: z elevation, y forward(-)
    {17, {0.0, 0.0, 0.9}, {0.4, 0.8, 0.8}},       // right shoulder: y forward(+)
    {18, {0.0, -0.3, 0.0}, {0.3, 0.9, 0.08}},     // left elbow: y flexion(-), hinge
    {19, {0.0, 0.3, 0.0}, {0.3, 0.9, 0.08}},      // right elbow: y flexion(+)
    {20, {0.0, 0.0, 0.0}, {0.3, 0.3, 0.4}},       // left wrist
    {21, {0.0, 0.0, 0.0}, {0.3, 0.3, 0.4}},       // right wrist
    {22, {0.0, 0.0, 0.0}, {0.15, 0.15, 0.15}},    // left hand
    {23, {0.0, 0.0, 0.0}, {0.15, 0.15, 0.15}},    // right hand
};

}  // namespace

BuiltinPosePrior::BuiltinPosePrior() {
  mean_.setZero(kBodyPose);
  sigma_.setOnes(kBodyPose);
  inv_var_.setOnes(kBodyPose);
  for (const JointPrior& j : kTable) {
    for (int c = 0; c < 3; ++c) {
      const int i = 3 * (j.joint - 1) + c;
      mean_[i] = j.mean[c];
      sigma_[i] = j.sigma[c];
      inv_var_[i] = 1.0 / (j.sigma[c] * j.sigma[c]);
    }
  }
}

BuiltinPosePrior::BuiltinPosePrior(Eigen::VectorXd mean, Eigen::VectorXd sigma, std::string name)
    : mean_(std::move(mean)), sigma_(std::move(sigma)), name_(std::move(name)) {
  if (mean_.size() != sigma_.size() || mean_.size() < 1)
    fail(Errc::shape, "pose prior: means and deviations differ in size or are empty");
  for (int i = 0; i < sigma_.size(); ++i)
    if (!(sigma_[i] > 0.0) || !std::isfinite(sigma_[i]) || !std::isfinite(mean_[i]))
      fail(Errc::inval, "pose prior: deviation " + std::to_string(i) + " is not finite and > 0");
  inv_var_ = sigma_.array().square().inverse().matrix();
}

std::shared_ptr<const PosePrior> BuiltinPosePrior::marginal(const std::vector<int>& dims) const {
  if (dims.empty()) return nullptr;
  Eigen::VectorXd m(dims.size()), s(dims.size());
  for (size_t a = 0; a < dims.size(); ++a) {
    if (dims[a] < 0 || dims[a] >= dim()) fail(Errc::inval, "pose prior marginal: index out of range");
    m[a] = mean_[dims[a]];
    s[a] = sigma_[dims[a]];
  }
  return std::make_shared<const BuiltinPosePrior>(m, s, name_);
}

double BuiltinPosePrior::evaluate(const double* body, double* grad, double* hess) const {
  double e = 0.0;
  const int n = dim();
  for (int i = 0; i < n; ++i) {
    const double d = body[i] - mean_[i];
    e += 0.5 * inv_var_[i] * d * d;
    if (grad) grad[i] += inv_var_[i] * d;
    if (hess) hess[i * n + i] += inv_var_[i];
  }
  return e;
}

}  // namespace mvfit::fit
