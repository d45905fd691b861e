#include "core/fit/part_energy.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/common/error.hpp"

namespace mvfit::fit {

PartEnergy::PartEnergy(ModelKeypoints& keypoints, StageEnergy& full)
    : kp_(keypoints), full_(full), full_eval_(keypoints.make_eval()) {
  betas_.assign(static_cast<size_t>(kp_.num_betas()), 0.0);
  pose_.assign(static_cast<size_t>(kp_.model().num_pose_params()), 0.0);
}

void PartEnergy::setup(const StageSetup& s, const std::vector<double>& x_full, const std::vector<int>& free) {
  if (s.vars.trans >= 0) fail(Errc::inval, "part stage: the translation cannot be free");
  if (s.obs2d && s.weights.reprojection > 0.0) fail(Errc::inval, "part stage: no reprojection term");
  if (static_cast<int>(x_full.size()) != s.vars.n) fail(Errc::inval, "part stage: x has the wrong size");
  full_.setup(s);
  const bool same_prior = s.prior == s_.prior;
  const bool same_structure = free == free_key_ && same_prior &&
                              (s.weights.pose_prior > 0.0) == (s_.weights.pose_prior > 0.0);
  s_ = s;
  x_full_ = x_full;
  free_ = free;
  free_pose_.clear();
  free_coef_.clear();
  const int np = static_cast<int>(pose_.size());
  for (const int f : free_) {
    if (f >= s.vars.pose && f < s.vars.pose + np)
      free_pose_.push_back(f - s.vars.pose);
    else if (s.vars.betas >= 0 && f >= s.vars.betas && f < s.vars.betas + s.vars.num_betas)
      free_coef_.push_back(f - s.vars.betas);
    else
      fail(Errc::inval, "part stage: free value " + std::to_string(f) + " is neither pose nor coefficient");
  }
  // The reduced vector is [free pose, free coefficients]: free_ must list the
  // pose values first (the full vector's order, pose before betas).
  if (!std::is_sorted(free_.begin(), free_.end()) || (s.vars.betas >= 0 && s.vars.betas < s.vars.pose))
    fail(Errc::inval, "part stage: free values must be ascending, the pose first");
  const int k = kp_.layout().size(), nfp = static_cast<int>(free_pose_.size());
  // Without free coefficients the shape and the held joints stay put: the
  // keypoints are evaluated over the free joints' subtrees only (held mode).
  held_ = free_coef_.empty();
  if (held_) {
    full_.unpack(x_full_.data(), betas_.data(), pose_.data(), trans_);
    std::vector<int> joints;  // the free values' joints, ascending
    held_col_.resize(static_cast<size_t>(nfp));
    for (int p = 0; p < nfp; ++p) {
      if (joints.empty() || joints.back() != free_pose_[p] / 3) joints.push_back(free_pose_[p] / 3);
      held_col_[p] = 3 * (static_cast<int>(joints.size()) - 1) + free_pose_[p] % 3;
    }
    kp_.hold(betas_.data(), pose_.data(), joints);
    if (held_eval_.d_pose.cols() != 3 * static_cast<int>(joints.size())) held_eval_ = kp_.make_held_eval();
    value_res_.reset(3 * k + s.vars.num_betas + np, 0, false);
  }
  res_.reset(3 * k + n(), n(), true);
  if (held_) res_.jac.setZero();  // residuals() writes the keypoint rows' structural entries only
  red_eval_.points.resize(k, 3);
  // residuals() writes each keypoint's structural columns only: the rest is
  // zeroed when the structure changes.
  const bool restructure = !same_structure || blocks_.empty() || red_eval_.d_pose.rows() != 3 * k ||
                           red_eval_.d_pose.cols() != nfp || red_eval_.d_betas.cols() != n() - nfp;
  if (restructure) {
    red_eval_.d_pose.setZero(3 * k, nfp);
    red_eval_.d_betas.setZero(3 * k, n() - nfp);
  }
  const int d = s.prior ? s.prior->dim() : 0;
  prior_grad_.assign(static_cast<size_t>(d), 0.0);
  // The entries the prior's evaluate() may write (its groups' and the
  // diagonal): only they are re-zeroed per call, not the D x D (0.2 MB at 52
  // joints), nor per setup for the same prior (the others stay zero).
  if (!same_prior || prior_hess_.size() != static_cast<size_t>(d) * d) {
    prior_hess_.assign(static_cast<size_t>(d) * d, 0.0);
    prior_written_.clear();
  }
  if (s.prior && !s.prior->constant_hessian() && prior_written_.empty()) {
    const std::vector<int> groups = s.prior->coupling_groups();
    for (int i = 0; i < d; ++i)
      for (int j = 0; j < d; ++j)
        if (i == j || (groups[i] >= 0 && groups[i] == groups[j])) prior_written_.push_back(i * d + j);
  }
  if (restructure) make_blocks();
  free_key_ = free_;
}

void PartEnergy::expand(const double* x, std::vector<double>& x_full) const {
  x_full = x_full_;
  for (size_t i = 0; i < free_.size(); ++i) x_full[free_[i]] = x[i];
}

double PartEnergy::value(const double* x) { return terms(x).total(); }

TermValues PartEnergy::terms(const double* x) {
  for (size_t i = 0; i < free_.size(); ++i) x_full_[free_[i]] = x[i];
  if (!held_) return full_.terms(x_full_.data());
  // StageEnergy::value's terms (a keypoint stage without reprojection), the
  // keypoints from the held evaluation.
  full_.unpack(x_full_.data(), betas_.data(), pose_.data(), trans_);
  kp_.evaluate_held(pose_.data(), trans_, false, held_eval_);
  const StageWeights& w = s_.weights;
  TermValues t;
  value_res_.rows = 0;
  if (s_.target && s_.conf && w.keypoints > 0.0)
    t.keypoints = add_keypoint_residuals(held_eval_, *s_.target, *s_.conf, w.keypoints, s_.vars, false, value_res_,
                                         s_.keypoint_sigma_mm);
  t.shape = add_shape_residuals(betas_.data(), w.shape, s_.vars, false, value_res_, s_.shape_prior_first);
  t.temporal = add_temporal_residuals(pose_.data(), s_.prev_pose, static_cast<int>(pose_.size()), trans_,
                                      s_.prev_trans, s_.temporal_pose, s_.temporal_trans, s_.vars, false, value_res_);
  if (s_.prior && w.pose_prior > 0.0) t.prior = w.pose_prior * s_.prior->evaluate(pose_.data() + 3, nullptr, nullptr);
  return t;
}

std::vector<int> PartEnergy::keypoint_joints(int k) const {
  const Model& m = kp_.model();
  const int nj = m.num_joints();
  std::vector<bool> dep(static_cast<size_t>(nj), false);
  auto with_ancestors = [&](int j) {
    for (; j >= 0; j = m.parents[j]) dep[j] = true;
  };
  const bool pd = m.posedirs.rows() == 3 * m.num_vertices() && m.posedirs.cols() == m.num_pose_features();
  for (const KeypointSource& src : kp_.layout().keypoints[k].sources) {
    if (src.joint >= 0) {
      // A joint moves with its strict ancestors; an offset turns with its frame too.
      with_ancestors(m.parents[src.joint]);
      if (src.offset[0] != 0.0 || src.offset[1] != 0.0 || src.offset[2] != 0.0)
        with_ancestors(src.frame >= 0 ? src.frame : src.joint);
      continue;
    }
    // A vertex: every joint that skins it (and its ancestors), and every joint
    // whose rotation reaches it through a pose blend shape.
    for (int j = 0; j < nj; ++j)
      if (m.weights(src.vertex, j) != 0.0) with_ancestors(j);
    for (int a = 1; pd && a < nj; ++a)
      if (!m.posedirs.block(3 * src.vertex, 9 * (a - 1), 3, 9).isZero(0.0)) dep[a] = true;
  }
  std::vector<int> out;
  for (int j = 0; j < nj; ++j)
    if (dep[j]) out.push_back(j);
  return out;
}

void PartEnergy::make_blocks() {
  const Model& m = kp_.model();
  const int n = this->n(), nfp = static_cast<int>(free_pose_.size()), nj = m.num_joints();
  // The border: the free values of a free joint with two or more free children.
  std::vector<int> free_children(static_cast<size_t>(nj), 0);
  std::vector<bool> joint_free(static_cast<size_t>(nj), false), in_border(static_cast<size_t>(n), false);
  for (const int i : free_pose_) joint_free[i / 3] = true;
  for (int j = 0; j < nj; ++j)
    if (joint_free[j] && m.parents[j] >= 0) ++free_children[m.parents[j]];
  border_.clear();
  for (int p = 0; p < nfp; ++p)
    if (free_children[free_pose_[p] / 3] >= 2) {
      border_.push_back(p);
      in_border[p] = true;
    }
  std::vector<int> root(static_cast<size_t>(n));
  std::iota(root.begin(), root.end(), 0);
  auto find = [&](int i) {
    while (root[i] != i) i = root[i] = root[root[i]];
    return i;
  };
  // Values (off the border) that one residual or the prior's curvature shares
  // are coupled. The coefficients (expression) move every joint and vertex.
  auto unite_all = [&](const std::vector<int>& members) {
    int first = -1;
    for (const int v : members) {
      if (in_border[v]) continue;
      if (first < 0) first = v;
      root[find(v)] = find(first);
    }
  };
  key_cols_.assign(static_cast<size_t>(kp_.layout().size()), {});
  for (int k = 0; k < kp_.layout().size(); ++k) {
    const std::vector<int> joints = keypoint_joints(k);
    std::vector<int>& members = key_cols_[k];
    for (int p = 0; p < nfp; ++p)
      if (std::binary_search(joints.begin(), joints.end(), free_pose_[p] / 3)) members.push_back(p);
    for (int c = nfp; c < n; ++c) members.push_back(c);
    unite_all(members);
  }
  // The temporal, shape and damping terms are diagonal; the prior couples by its groups.
  if (s_.prior && s_.weights.pose_prior > 0.0) {
    const std::vector<int> groups = s_.prior->coupling_groups();
    std::vector<std::vector<int>> by_group;
    for (int p = 0; p < nfp; ++p) {
      const int i = free_pose_[p] - 3, grp = i >= 0 ? groups[i] : -1;
      if (grp < 0) continue;
      if (static_cast<int>(by_group.size()) <= grp) by_group.resize(static_cast<size_t>(grp) + 1);
      by_group[grp].push_back(p);
    }
    for (const std::vector<int>& g : by_group) unite_all(g);
  }
  // The prior's Hessian entries among the free values (the lower triangle's):
  // the diagonal and the pairs of one group.
  prior_pairs_.clear();
  if (s_.prior && s_.weights.pose_prior > 0.0) {
    const std::vector<int> groups = s_.prior->coupling_groups();
    const size_t d = static_cast<size_t>(s_.prior->dim());
    for (int p = 0; p < nfp; ++p)
      for (int q = 0; q <= p; ++q) {
        const int i = free_pose_[p] - 3, j = free_pose_[q] - 3;
        if (i >= 0 && j >= 0 && (i == j || (groups[i] >= 0 && groups[i] == groups[j])))
          prior_pairs_.emplace_back(static_cast<size_t>(p) * n + q, i * d + j);
      }
  }
  blocks_.clear();
  std::vector<int> slot(static_cast<size_t>(n), -1);
  for (int i = 0; i < n; ++i) {
    if (in_border[i]) continue;
    const int r = find(i);
    if (slot[r] < 0) {
      slot[r] = static_cast<int>(blocks_.size());
      blocks_.emplace_back();
    }
    blocks_[slot[r]].push_back(i);
  }
}

const Residuals& PartEnergy::residuals(const double* x) {
  for (size_t i = 0; i < free_.size(); ++i) x_full_[free_[i]] = x[i];
  full_.unpack(x_full_.data(), betas_.data(), pose_.data(), trans_);
  const int nfp = static_cast<int>(free_pose_.size()), nfc = static_cast<int>(free_coef_.size());
  // The free columns of the keypoints' Jacobian.
  if (held_) {
    kp_.evaluate_held(pose_.data(), trans_, true, held_eval_);  // its columns are gathered below
  } else {
    kp_.evaluate(betas_.data(), pose_.data(), trans_, true, full_eval_);
    red_eval_.points = full_eval_.points;
    for (int r = 0; r < static_cast<int>(full_eval_.d_pose.rows()); ++r)
      for (const int c : key_cols_[r / 3]) {
        if (c < nfp)
          red_eval_.d_pose(r, c) = full_eval_.d_pose(r, free_pose_[c]);
        else
          red_eval_.d_betas(r, c - nfp) = full_eval_.d_betas(r, free_coef_[c - nfp]);
      }
  }
  const StageVars rv{n(), 0, nfc > 0 ? nfp : -1, -1, nfc};
  res_.reset(static_cast<int>(res_.r.size()), n(), true);
  const StageWeights& w = s_.weights;
  row_key_.clear();
  if (s_.target && s_.conf && w.keypoints > 0.0) {
    add_keypoint_residuals(held_ ? held_eval_ : red_eval_, *s_.target, *s_.conf, w.keypoints, rv, !held_, res_,
                           s_.keypoint_sigma_mm);
    for (int i = 0; i < static_cast<int>(s_.conf->size()); ++i)  // its rows: 3 per present keypoint, in order
      if ((*s_.conf)[i] > 0.0) row_key_.push_back(i);
    // Held: the rows' Jacobian s dK/dx written over each keypoint's structural
    // columns only (setup() zeroed the rest).
    const double s2 = s_.keypoint_sigma_mm > 0.0 ? s_.keypoint_sigma_mm * s_.keypoint_sigma_mm : 0.0;
    for (size_t t = 0; held_ && t < row_key_.size(); ++t) {
      const int k = row_key_[t];
      const double sq = (kMetresToMm * (held_eval_.points.row(k) - s_.target->row(k))).squaredNorm();
      const double sc = keypoint_scale(w.keypoints, (*s_.conf)[k], sq, s2);
      for (int i = 0; i < 3; ++i) {
        double* jrow = res_.jac.row(3 * static_cast<int>(t) + i).data();
        const double* dk = held_eval_.d_pose.row(3 * k + i).data();
        for (const int c : key_cols_[k]) jrow[c] = sc * dk[held_col_[c]];
      }
    }
  }
  keypoint_rows_ = res_.rows;
  diag_col_.clear();
  // The shape term over the coefficients from shape_prior_first on, the
  // temporal term over the pose: one entry per free value (StageEnergy's
  // rows for the held values are constants here).
  auto diagonal_row = [&](int col, double scale, double value) {
    const int row = res_.rows++;
    res_.r[row] = scale * value;
    res_.jac.row(row).setZero();
    res_.jac(row, col) = scale;
    diag_col_.push_back(col);
  };
  if (w.shape > 0.0)
    for (int c = 0; c < nfc; ++c)
      if (free_coef_[c] >= s_.shape_prior_first) diagonal_row(nfp + c, std::sqrt(w.shape), betas_[free_coef_[c]]);
  if (s_.temporal_pose > 0.0 && s_.prev_pose)
    for (int p = 0; p < nfp; ++p)
      diagonal_row(p, std::sqrt(s_.temporal_pose), pose_[free_pose_[p]] - s_.prev_pose[free_pose_[p]]);
  return res_;
}

void PartEnergy::linearize(const double* x, double* g, double* h) {
  residuals(x);
  const int n = this->n(), nfp = static_cast<int>(free_pose_.size());
  // 2 J^T r and 2 J^T J over each row's structural columns (a keypoint
  // moves with its finger's and wrist's values only; the other rows have one).
  Eigen::Map<Eigen::VectorXd> grad(g, n);
  grad.setZero();
  for (int i = 0; i < n; ++i) std::fill(h + static_cast<size_t>(i) * n, h + static_cast<size_t>(i) * n + i + 1, 0.0);
  for (size_t t = 0; t < row_key_.size(); ++t) {
    const int row = 3 * static_cast<int>(t);
    const std::vector<int>& cols = key_cols_[row_key_[t]];
    const double* j0 = res_.jac.row(row).data();
    const double* j1 = res_.jac.row(row + 1).data();
    const double* j2 = res_.jac.row(row + 2).data();
    const double r0 = res_.r[row], r1 = res_.r[row + 1], r2 = res_.r[row + 2];
    for (size_t a = 0; a < cols.size(); ++a) {
      const int ca = cols[a];
      grad[ca] += 2.0 * (j0[ca] * r0 + j1[ca] * r1 + j2[ca] * r2);
      const double v0 = 2.0 * j0[ca], v1 = 2.0 * j1[ca], v2 = 2.0 * j2[ca];
      double* hrow = h + static_cast<size_t>(ca) * n;
      for (size_t b = 0; b <= a; ++b) {
        const int cb = cols[b];
        hrow[cb] += v0 * j0[cb] + v1 * j1[cb] + v2 * j2[cb];
      }
    }
  }
  for (size_t t = 0; t < diag_col_.size(); ++t) {
    const int row = keypoint_rows_ + static_cast<int>(t), c = diag_col_[t];
    const double jv = res_.jac(row, c);
    grad[c] += 2.0 * jv * res_.r[row];
    h[static_cast<size_t>(c) * n + c] += 2.0 * jv * jv;
  }
  const PosePrior* prior = s_.weights.pose_prior > 0.0 ? s_.prior : nullptr;
  const double* ch = prior ? prior->constant_hessian() : nullptr;
  if (prior) {
    std::fill(prior_grad_.begin(), prior_grad_.end(), 0.0);
    for (const int i : prior_written_) prior_hess_[i] = 0.0;
    prior->evaluate(pose_.data() + 3, prior_grad_.data(), ch ? nullptr : prior_hess_.data());
    for (int p = 0; p < nfp; ++p)
      if (free_pose_[p] >= 3) grad[p] += s_.weights.pose_prior * prior_grad_[free_pose_[p] - 3];
  }
  const double damp = 2.0 * s_.gn_damping * res_.curvature;
  if (damp > 0.0)
    for (int p = 0; p < nfp; ++p) h[static_cast<size_t>(p) * n + p] += damp;
  if (!prior) return;
  const double* hp = ch ? ch : prior_hess_.data();
  for (const std::pair<size_t, size_t>& e : prior_pairs_) h[e.first] += s_.weights.pose_prior * hp[e.second];
}

}  // namespace mvfit::fit
