#include "core/fit/stage_energy.hpp"

#include <algorithm>
#include <cstring>
#include <string>

#include "core/common/error.hpp"

namespace mvfit::fit {

StageEnergy::StageEnergy(ModelKeypoints& keypoints) : kp_(keypoints) {
  eval_ = kp_.make_eval();
  betas_.assign(static_cast<size_t>(kp_.num_betas()), 0.0);
  pose_.assign(static_cast<size_t>(kp_.model().num_pose_params()), 0.0);
}

void StageEnergy::setup(const StageSetup& s) {
  const int np = kp_.model().num_pose_params();
  if (s.prior && s.prior->dim() != np - 3)
    fail(Errc::shape, "pose prior '" + s.prior->name() + "' has " + std::to_string(s.prior->dim()) +
                          " values, the model's pose " + std::to_string(np - 3) + " (prior_for_model)");
  s_ = s;
  have_value_ = have_jac_ = false;
  x_.resize(0);
  const int k = kp_.layout().size();
  const int max_rows = 3 * (s.bones ? static_cast<int>(s.bones->size()) : 0) + 3 * k +
                       (s.obs2d ? 3 * s.obs2d->num_keypoints : 0) +  // 3 rows per keypoint (terms.hpp)
                       s.vars.num_betas + np + 3;
  res_.reset(max_rows, s.vars.n, true);
  const int d = s.prior ? s.prior->dim() : 0;
  if (prior_hess_.rows() != d) prior_hess_.resize(d, d);
  if (prior_grad_.size() != d) prior_grad_.resize(d);
  prior_hess_.setZero();
}

void StageEnergy::unpack(const double* x, double* betas, double* pose, double* trans) const {
  const int nb = kp_.num_betas();
  std::memcpy(pose, x + s_.vars.pose, pose_.size() * sizeof(double));
  for (int i = 0; i < nb; ++i) {
    if (s_.vars.betas >= 0 && i < s_.vars.num_betas)
      betas[i] = x[s_.vars.betas + i];
    else
      betas[i] = s_.fixed_betas ? s_.fixed_betas[i] : 0.0;
  }
  for (int i = 0; i < 3; ++i)
    trans[i] = s_.vars.trans >= 0 ? x[s_.vars.trans + i] : (s_.fixed_trans ? s_.fixed_trans[i] : 0.0);
}

void StageEnergy::compute(const double* x, bool with_jac) {
  const int n = s_.vars.n;
  const bool same = x_.size() == n && std::memcmp(x_.data(), x, n * sizeof(double)) == 0;
  if (same && have_value_ && (have_jac_ || !with_jac)) return;
  x_ = Eigen::Map<const Eigen::VectorXd>(x, n);
  unpack(x, betas_.data(), pose_.data(), trans_);
  kp_.evaluate(betas_.data(), pose_.data(), trans_, with_jac, eval_);
  res_.reset(static_cast<int>(res_.r.size()), n, with_jac);
  terms_ = TermValues{};
  const StageWeights& w = s_.weights;
  if (s_.kind == StageKind::bones) {
    if (s_.bones && w.bone > 0.0)
      terms_.bone = add_bone_residuals(eval_, *s_.bones, w.bone, s_.vars, with_jac, res_);
  } else {
    if (s_.target && s_.conf && w.keypoints > 0.0)
      terms_.keypoints = add_keypoint_residuals(eval_, *s_.target, *s_.conf, w.keypoints, s_.vars,
                                                with_jac, res_, s_.keypoint_sigma_mm);
    if (s_.obs2d && w.reprojection > 0.0)
      terms_.reprojection = add_reprojection_residuals(eval_, *s_.obs2d, w.reprojection,
                                                       s_.reprojection_sigma_px, s_.vars, with_jac, res_);
    terms_.shape = add_shape_residuals(betas_.data(), w.shape, s_.vars, with_jac, res_, s_.shape_prior_first);
  }
  terms_.temporal = add_temporal_residuals(pose_.data(), s_.prev_pose, static_cast<int>(pose_.size()),
                                           trans_, s_.prev_trans,
                                           s_.temporal_pose, s_.temporal_trans, s_.vars, with_jac,
                                           res_);
  prior_grad_.setZero();
  // A diagonal prior leaves the off-diagonal zeros of setup() untouched; a
  // constant Hessian is read where it is used (hessian()).
  const bool hess_per_call = with_jac && !prior_constant_hessian();
  if (hess_per_call) {
    if (prior_is_diagonal())
      prior_hess_.diagonal().setZero();
    else
      prior_hess_.setZero();
  }
  if (s_.prior && w.pose_prior > 0.0)
    terms_.prior = w.pose_prior * s_.prior->evaluate(pose_.data() + 3, with_jac ? prior_grad_.data() : nullptr,
                                                     hess_per_call ? prior_hess_.data() : nullptr);
  f_ = terms_.total();
  have_value_ = true;
  have_jac_ = with_jac;
}

double StageEnergy::value(const double* x) {
  compute(x, false);
  return f_;
}

TermValues StageEnergy::terms(const double* x) {
  compute(x, false);
  return terms_;
}

void StageEnergy::gradient(const double* x, double* g) {
  compute(x, true);
  const int n = s_.vars.n, rows = res_.rows;
  Eigen::Map<Eigen::VectorXd> grad(g, n);
  grad.noalias() = 2.0 * res_.jac.topRows(rows).transpose() * res_.r.head(rows);
  if (s_.prior && s_.weights.pose_prior > 0.0)
    grad.segment(s_.vars.pose + 3, prior_grad_.size()) += s_.weights.pose_prior * prior_grad_;
}

void StageEnergy::hessian(const double* x, double* h) {
  hessian_lower(x, h);
  Eigen::Map<MatX> hm(h, s_.vars.n, s_.vars.n);
  hm.triangularView<Eigen::StrictlyUpper>() = hm.transpose();
}

void StageEnergy::hessian_lower(const double* x, double* h) {
  compute(x, true);
  const int n = s_.vars.n, rows = res_.rows;
  Eigen::Map<MatX> hm(h, n, n);
  for (int i = 0; i < n; ++i) {
    double* row = h + static_cast<size_t>(i) * n;
    std::fill(row, row + i + 1, 0.0);
  }
  // 2 J^T J over each row's nonzero columns: a keypoint moves with its
  // ancestors' rotations, the shape and the translation only (~30 of 85
  // columns) and the prior-like rows have one entry, so this is ~6x fewer
  // operations than the dense product. Rows go in threes (a keypoint's or a
  // bone's residual block) over the union of their columns: a zero inside the
  // union adds nothing, and each scattered load/store of H then carries three
  // products (with the diagonal-prior shortcut: 19 -> 12 us per call, bench_fit --parts).
  nz_.resize(static_cast<size_t>(n));
  if (static_cast<int>(zeros_.size()) < n) zeros_.assign(static_cast<size_t>(n), 0.0);
  for (int i0 = 0; i0 < rows; i0 += 3) {
    const int g = std::min(3, rows - i0);
    const double* j0 = res_.jac.row(i0).data();
    const double* j1 = g > 1 ? res_.jac.row(i0 + 1).data() : zeros_.data();
    const double* j2 = g > 2 ? res_.jac.row(i0 + 2).data() : zeros_.data();
    int c = 0;
    for (int k = 0; k < n; ++k)
      if (j0[k] != 0.0 || j1[k] != 0.0 || j2[k] != 0.0) nz_[static_cast<size_t>(c++)] = k;
    for (int a = 0; a < c; ++a) {
      const int ca = nz_[static_cast<size_t>(a)];
      const double v0 = 2.0 * j0[ca], v1 = 2.0 * j1[ca], v2 = 2.0 * j2[ca];
      double* hrow = h + static_cast<size_t>(ca) * n;
      for (int b = 0; b <= a; ++b) {
        const int cb = nz_[static_cast<size_t>(b)];
        hrow[cb] += v0 * j0[cb] + v1 * j1[cb] + v2 * j2[cb];
      }
    }
  }
  // Gauss-Newton drops sum r * d2r. Where the priors keep residuals at a few
  // mm, that term exceeds the GN curvature along weakly observed rotations
  // (limb twists) and full steps overshoot. Adding its bound to the rotation
  // diagonal (Levenberg-Marquardt style) only shapes the steps: the objective,
  // gradient and hence the solution are unchanged.
  const double damp = 2.0 * s_.gn_damping * res_.curvature;
  if (damp > 0.0)
    for (int i = 0; i < static_cast<int>(pose_.size()); ++i) hm(s_.vars.pose + i, s_.vars.pose + i) += damp;
  if (s_.prior && s_.weights.pose_prior > 0.0) {
    const int d = static_cast<int>(prior_grad_.size());
    auto block = hm.block(s_.vars.pose + 3, s_.vars.pose + 3, d, d);
    using PriorHess = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
    if (const double* ch = prior_constant_hessian())
      block.triangularView<Eigen::Lower>() += s_.weights.pose_prior * Eigen::Map<const PriorHess>(ch, d, d);
    else if (prior_is_diagonal())
      block.diagonal() += s_.weights.pose_prior * prior_hess_.diagonal();
    else
      block.triangularView<Eigen::Lower>() += s_.weights.pose_prior * prior_hess_;
  }
}

}  // namespace mvfit::fit
