// Multi-way matching with cycle consistency (MVPose, Dong et al., CVPR 2019,
// after Zhou, Zhu and Daniilidis, "Multi-Image Matching via Fast Alternating
// Minimization", ICCV 2015): given pairwise affinities S between the detections
// of all views, find the partial permutation matrix X (x_ij = 1: same person)
// that agrees with S, is cycle-consistent (if i~j and j~k then i~k) and has
// low rank (few people). Solved as MVPose's matchSVT does, by ADMM on
//   min <alpha - S, X> + lambda ||X||_*   s.t. X_ii = 1, X in [0, 1], X_vv = 0
// (no match inside a view), with singular value thresholding for the nuclear
// norm; S is symmetric so the SVD is an eigendecomposition. Binarized at 0.5,
// its connected components are the people.
//
// The problem separates over the connected components of the pairs with
// S >= alpha: zeroing every entry between two parts that no such pair links
// lowers the linear term (those entries cost alpha - S > 0) and does not raise
// the nuclear norm (the pinching inequality), and keeps X feasible, so an
// optimum is block-diagonal. Each part is solved alone, and a part whose pairs
// already form one clique with one detection per view is its own optimum (see
// consistent_cliques in multiway.cpp): ADMM runs only where the pairwise
// affinities contradict each other, on a few detections.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace mvfit::multi {

struct MultiwayOptions {
  double alpha = 0.5;    // affinities below alpha push towards "different people" (MVPose: 0.5)
  double lambda = 50.0;  // weight of the nuclear norm (MVPose: 50)
  double mu = 64.0;      // initial ADMM penalty (MVPose: 64), adapted by the residuals
  double tol = 5e-4;     // primal and dual residuals per row (MVPose: 5e-4)
  int max_iter = 500;    // MVPose: 500; components converge in tens
  // A component larger than this (hundreds of false detections linked by
  // chance) is cut at its weakest links first - edges added strongest first
  // while no part would exceed this size - so every eigendecomposition stays
  // small; 0: no limit.
  int max_component = 48;

  void validate() const;  // Errc::inval naming the bad field
};

struct MultiwayReport {
  int direct = 0;       // components whose pairs already agree (no ADMM needed: multiway.cpp)
  int components = 0;   // solved by ADMM (two or more detections)
  int iterations = 0;   // summed over components
  int largest = 0;      // detections in the largest component solved
};

// S: N x N affinities in [0, 1] (symmetric; the diagonal is ignored); view[i]:
// the view of detection i. Returns the clusters (detection indices, ascending),
// one per connected component of the binarized solution, singletons included.
// A cluster may hold two detections of one view (duplicates / fragments): the
// caller decides. Deterministic.
std::vector<std::vector<int>> multiway_match(const Eigen::MatrixXd& S, const std::vector<int>& view,
                                             const MultiwayOptions& options, MultiwayReport* report = nullptr);

// The ADMM on one component (exposed for tests): returns X (n x n, symmetric,
// in [0, 1], unit diagonal, zero within a view).
Eigen::MatrixXd multiway_solve(const Eigen::MatrixXd& S, const std::vector<int>& view,
                               const MultiwayOptions& options, int* iterations = nullptr);

}  // namespace mvfit::multi
