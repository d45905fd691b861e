#include "core/fit/model_prior.hpp"

#include <cmath>
#include <string>
#include <vector>

#include "core/common/error.hpp"
#include "core/fit/joint_roles.hpp"
#include "core/model/model.hpp"

namespace mvfit::fit {
namespace {

struct AxisPrior {
  double mean[3], sigma[3];
};

// Left-hand values (x twist, y spread, z flexion, negative towards the palm);
// the right hand mirrors y and z. Knuckles 1, middle joints 2, last joints 3.
const AxisPrior kFinger[3] = {{{0.0, 0.0, -0.15}, {0.1, 0.15, 0.5}},
                              {{0.0, 0.0, -0.2}, {0.08, 0.08, 0.6}},
                              {{0.0, 0.0, -0.1}, {0.08, 0.08, 0.5}}};
const AxisPrior kThumb[3] = {{{0.0, 0.0, 0.0}, {0.35, 0.35, 0.35}},
                             {{0.0, 0.0, 0.0}, {0.25, 0.25, 0.4}},
                             {{0.0, 0.0, 0.0}, {0.25, 0.25, 0.45}}};
const AxisPrior kJaw = {{0.05, 0.0, 0.0}, {0.2, 0.05, 0.05}};
const AxisPrior kEye = {{0.0, 0.0, 0.0}, {0.3, 0.3, 0.05}};
const AxisPrior kOther = {{0.0, 0.0, 0.0}, {1.0, 1.0, 1.0}};

class ModelPosePrior final : public PosePrior {
 public:
  ModelPosePrior(std::shared_ptr<const PosePrior> body, std::vector<int> body_index, Eigen::VectorXd mean,
                 Eigen::VectorXd inv_var, std::vector<int> extra_index, int dim)
      : body_(std::move(body)), body_index_(std::move(body_index)), mean_(std::move(mean)),
        inv_var_(std::move(inv_var)), extra_index_(std::move(extra_index)), dim_(dim) {
    contiguous_ = true;
    for (size_t a = 0; a < body_index_.size(); ++a) contiguous_ = contiguous_ && body_index_[a] == int(a);
    const double* bh = body_ ? body_->constant_hessian() : nullptr;
    if (body_ && !bh) return;
    constant_.assign(static_cast<size_t>(dim_) * dim_, 0.0);
    const int m = static_cast<int>(body_index_.size());
    for (int a = 0; a < m; ++a)
      for (int b = 0; b < m; ++b)
        constant_[static_cast<size_t>(body_index_[a]) * dim_ + body_index_[b]] = bh[a * m + b];
    for (size_t e = 0; e < extra_index_.size(); ++e)
      constant_[static_cast<size_t>(extra_index_[e]) * dim_ + extra_index_[e]] += inv_var_[e];
  }
  std::string name() const override { return body_ ? body_->name() + "+joints" : "joints"; }
  int dim() const override { return dim_; }
  bool hessian_is_diagonal() const override { return !body_ || body_->hessian_is_diagonal(); }
  const double* constant_hessian() const override { return constant_.size() ? constant_.data() : nullptr; }
  // The body prior's values keep its groups; the extra joints' are independent.
  std::vector<int> coupling_groups() const override {
    std::vector<int> g(static_cast<size_t>(dim_), -1);
    if (!body_) return g;
    const std::vector<int> bg = body_->coupling_groups();
    for (size_t a = 0; a < body_index_.size(); ++a) g[body_index_[a]] = bg[a];
    return g;
  }

  double evaluate(const double* x, double* grad, double* hess) const override {
    double e = 0.0;
    const int m = static_cast<int>(body_index_.size());
    if (body_) {
      std::vector<double> bx, bg, bh;
      const double* px = x;
      if (!contiguous_) {
        bx.resize(m);
        for (int a = 0; a < m; ++a) bx[a] = x[body_index_[a]];
        px = bx.data();
      }
      double* pg = grad;
      if (grad && !contiguous_) {
        bg.assign(m, 0.0);
        pg = bg.data();
      }
      if (hess) bh.assign(static_cast<size_t>(m) * m, 0.0);
      e += body_->evaluate(px, pg, hess ? bh.data() : nullptr);
      if (grad && !contiguous_)
        for (int a = 0; a < m; ++a) grad[body_index_[a]] += bg[a];
      if (hess)
        for (int a = 0; a < m; ++a)
          for (int b = 0; b < m; ++b)
            hess[static_cast<size_t>(body_index_[a]) * dim_ + body_index_[b]] += bh[static_cast<size_t>(a) * m + b];
    }
    for (size_t k = 0; k < extra_index_.size(); ++k) {
      const int i = extra_index_[k];
      const double d = x[i] - mean_[k];
      e += 0.5 * inv_var_[k] * d * d;
      if (grad) grad[i] += inv_var_[k] * d;
      if (hess) hess[static_cast<size_t>(i) * dim_ + i] += inv_var_[k];
    }
    return e;
  }

 private:
  std::shared_ptr<const PosePrior> body_;  // may be null: no SMPL body joint
  std::vector<int> body_index_;            // values (into x) the body prior sees, in its order
  Eigen::VectorXd mean_, inv_var_;         // per extra value
  std::vector<int> extra_index_;
  int dim_ = 0;
  bool contiguous_ = true;
  std::vector<double> constant_;
};

}  // namespace

std::shared_ptr<const PosePrior> prior_for_model(const Model& model, std::shared_ptr<const PosePrior> body) {
  if (!body) body = learned_pose_prior();
  if (body->dim() != kBodyPose)
    fail(Errc::shape, "pose prior '" + body->name() + "' has " + std::to_string(body->dim()) +
                          " values, not SMPL's 69 body-pose values");
  const int nj = model.num_joints();
  bool smpl = nj == kSmplJoints;
  for (int j = 0; smpl && j < nj; ++j) smpl = model.joint_names[j] == joint_name(j);
  if (smpl) return body;

  std::vector<int> dims, body_index, extra_index;
  std::vector<double> mean, inv_var;
  for (int j = 1; j < nj; ++j) {
    const JointRole r = joint_role(model.joint_names[j]);
    if (r.smpl > 0) {
      for (int c = 0; c < 3; ++c) {
        dims.push_back(3 * (r.smpl - 1) + c);
        body_index.push_back(3 * (j - 1) + c);
      }
      continue;
    }
    const AxisPrior* p = &kOther;
    bool mirror = false;
    if (r.kind == JointKind::finger) {
      p = &(r.thumb ? kThumb : kFinger)[r.segment - 1];
      mirror = finger_mirrored(model, j);
    } else if (r.kind == JointKind::jaw) {
      p = &kJaw;
    } else if (r.kind == JointKind::eye) {
      p = &kEye;
    }
    for (int c = 0; c < 3; ++c) {
      extra_index.push_back(3 * (j - 1) + c);
      mean.push_back((mirror && c > 0 ? -1.0 : 1.0) * p->mean[c]);
      inv_var.push_back(1.0 / (p->sigma[c] * p->sigma[c]));
    }
  }
  std::shared_ptr<const PosePrior> marginal;
  if (!dims.empty()) {
    marginal = body->marginal(dims);
    if (!marginal) marginal = BuiltinPosePrior().marginal(dims);  // a prior that cannot marginalize
  }
  return std::make_shared<const ModelPosePrior>(
      marginal, body_index, Eigen::Map<const Eigen::VectorXd>(mean.data(), mean.size()),
      Eigen::Map<const Eigen::VectorXd>(inv_var.data(), inv_var.size()), extra_index, 3 * (nj - 1));
}

}  // namespace mvfit::fit
