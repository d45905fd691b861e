// A part stage's objective (hands, face) over its free values only.
//
// Why: the part stages fit a few values (fingers and wrists; jaw, eyes,
// expression) of a large variable vector whose other values are held. Solved
// over the whole vector with the held values pinned by equal bounds, the
// Jacobian and normal equations were ~2x (hands: 156 for 96 free) to ~14x
// (face: 185 for 13) wider than needed and the LM step one dense Cholesky of
// all free values. Here x holds the free values alone, the objective is the
// StageEnergy's over the full vector (same terms, same optimum) and the
// Gauss-Newton Hessian splits into independent blocks: with the body held, a
// keypoint moves only with the free joints among its ancestors (and, for a
// vertex, those that skin it or carry its pose blend shapes), so with the
// wrists as the border of an arrowhead each finger is a block of its own
// (docs/fitting.md, "Hands").
#pragma once

#include <utility>
#include <vector>

#include "core/fit/stage_energy.hpp"

namespace mvfit::fit {

class PartEnergy {
 public:
  // full: the StageEnergy of the same keypoints (its value is this objective's).
  PartEnergy(ModelKeypoints& keypoints, StageEnergy& full);
  // s: the stage's setup over the full vector (pose, then betas/coefficients;
  // the translation held); x_full: that vector, the held values in it; free:
  // the indices of x_full that vary, ascending. Also calls full.setup(s).
  // Throws mvfit::Error(inval) for a free translation or a reprojection term
  // (the part stages have neither).
  void setup(const StageSetup& s, const std::vector<double>& x_full, const std::vector<int>& free);
  int n() const { return static_cast<int>(free_.size()); }
  const std::vector<int>& free() const { return free_; }
  // The Hessian's structure, an arrowhead: groups of free values (indices
  // into x, ascending, disjoint) with no entry between two groups, and the
  // border values (the values of a free joint with two or more free children:
  // the wrists), which may couple with any. Together they cover 0..n-1.
  const std::vector<std::vector<int>>& blocks() const { return blocks_; }
  const std::vector<int>& border() const { return border_; }

  double value(const double* x);
  TermValues terms(const double* x);  // each term's value (StageEnergy::terms at the expanded point)
  // Gradient (n) and the lower triangle of the stage Hessian (n x n
  // row-major, h[i * n + j], j <= i), the same values as StageEnergy's
  // gradient and hessian_lower at the expanded point restricted to the free
  // rows and columns; entries between blocks are left zero.
  void linearize(const double* x, double* g, double* h);
  // The reduced residuals (and their n columns): for tests.
  const Residuals& residuals(const double* x);
  // x_full with the free values replaced by x.
  void expand(const double* x, std::vector<double>& x_full) const;

 private:
  void make_blocks();
  std::vector<int> keypoint_joints(int k) const;  // free-or-not joints keypoint k moves with
  ModelKeypoints& kp_;
  StageEnergy& full_;
  StageSetup s_;
  std::vector<double> x_full_;
  std::vector<int> free_, free_pose_, free_coef_;  // free: indices of x_full; the others: pose / coefficient index
  std::vector<int> free_key_;                      // the free set the blocks were made for
  std::vector<std::vector<int>> blocks_;
  std::vector<int> border_;
  KeypointEval full_eval_, red_eval_;  // d_pose / d_betas over all, then the free values
  // Held mode (no free coefficient): the keypoints over the free joints'
  // subtrees only (ModelKeypoints::hold), the free value p in column held_col_[p].
  bool held_ = false;
  KeypointEval held_eval_;
  std::vector<int> held_col_;
  Residuals value_res_;  // value()'s rows
  Residuals res_;
  std::vector<double> betas_, pose_, prior_grad_, prior_hess_, zeros_;
  std::vector<int> prior_written_;
  std::vector<std::pair<size_t, size_t>> prior_pairs_;  // linearize(): (index in h, index in the prior's D x D)
  std::vector<std::vector<int>> key_cols_;  // per keypoint: the free values it moves with (x indices, ascending)
  std::vector<int> row_key_, diag_col_;     // residuals(): keypoint of each row triple; column of each one-entry row
  int keypoint_rows_ = 0;
  double trans_[3] = {0, 0, 0};
};

}  // namespace mvfit::fit
