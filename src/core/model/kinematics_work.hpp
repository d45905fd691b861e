// Kinematics' workspace (private to src/core/model: kinematics.cpp, the full
// evaluation, and kinematics_held.cpp, the held-mode one).
#pragma once

#include <vector>

#include "core/model/kinematics.hpp"
#include "core/model/so3.hpp"

namespace mvfit {

// The joints' world frames down `order` (parents before children; any subset
// whose parents are done): Q_k = Q_parent R_k, p_k = p_parent + Q_parent (J_k -
// J_parent), the root's R_0 and J_0, and with `angular` W_k = Q_k Jr_k. Shared
// by the full evaluation, hold() and evaluate_held() (the moving joints only).
inline void chain_frames(const std::vector<int>& order, const std::vector<int>& parent,
                         const std::vector<so3::Mat3>& R, const std::vector<so3::Vec3>& J,
                         const std::vector<so3::Mat3>& Jr, bool angular, std::vector<so3::Mat3>& Q,
                         std::vector<so3::Vec3>& p, std::vector<so3::Mat3>& W) {
  for (const int k : order) {
    const int par = parent[k];
    if (par < 0) {
      Q[k] = R[k];
      p[k] = J[k];
    } else {
      Q[k].noalias() = Q[par] * R[k];
      p[k].noalias() = p[par] + Q[par] * (J[k] - J[par]);
    }
    if (angular) W[k].noalias() = Q[k] * Jr[k];
  }
}

// The frames into out: joints p_k + t, rotations Q_k and, with `angular`, W_k.
inline void put_frames(const std::vector<so3::Mat3>& Q, const std::vector<so3::Vec3>& p,
                       const std::vector<so3::Mat3>& W, const so3::Vec3& t, bool angular, PoseEval& out) {
  for (size_t k = 0; k < p.size(); ++k) {
    out.joints.row(static_cast<Eigen::Index>(k)) = (p[k] + t).transpose();
    out.rotations[k] = Q[k];
    if (angular) out.angular[k] = W[k];
  }
}

// dR / d theta_i = R hat(Jr e_i) of one joint's local rotation, for the pose
// blend shapes: entry e (row-major) of axis i at DR[(9 i + e) * stride + col].
inline void put_rotation_derivatives(const so3::Mat3& R, const so3::Mat3& Jr, size_t stride, size_t col,
                                     std::vector<double>& DR) {
  for (int i = 0; i < 3; ++i) {
    const so3::Mat3 dR = R * so3::hat(Jr.col(i));
    for (int rr = 0; rr < 3; ++rr)
      for (int c = 0; c < 3; ++c) DR[(static_cast<size_t>(i) * 9 + 3 * rr + c) * stride + col] = dR(rr, c);
  }
}

struct Kinematics::Work {
  int nb = 0;
  int nj = 0;            // J
  std::vector<int> order, parent;
  std::vector<std::vector<int>> anc;  // strict ancestors, nearest first
  std::vector<int> n_anc;
  // Model data laid out for the hot loops (transposed so loops are axpys).
  MatX JT;               // nb x 3J: regressed shape directions, row b = direction b
  MatX ST;               // nb x 3P: the points' shape directions
  Eigen::VectorXd VT;    // 3P: the points' template positions
  MatX PP;               // 3P x 9(J-1): the points' pose blend shapes (if any)
  // The same reordered as [point][x][f][a - 1] (a padded to J) so the blend-shape
  // Jacobian is a set of contiguous length-J multiply-adds over the joints.
  std::vector<double> PR;
  MatX SP;               // 3P x nb: the points' shape directions, row 3i+c
  // State of the current evaluation.
  std::vector<so3::Mat3> R, Q, Jr, W;  // W = Q Jr: world angular velocities
  // DR[i][f][a - 1] = entry f (row-major) of dR_a / d theta_a,i; G the blend Jacobian
  // of the current point, G[x][i][a - 1] = d v_posed_x / d theta_a,i.
  std::vector<double> DR;  // 3 x 9 x J
  std::vector<double> G;   // 3 x 3 x J
  std::vector<so3::Vec3> J, p;
  Eigen::VectorXd Jflat;   // 3J
  MatX dp_db;            // 3J x nb: d p_k / d beta
  MatX JSd;              // 3J x nb: JS_k - JS_parent (JS_root for the root), constant
  MatX JSc;              // 3J x nb: JS_k, compact copy of j_shapedirs' first nb columns
  MatX da_db;            // 3J x nb: d (p_k - Q_k J_k) / d beta, the skinning translation
  Eigen::VectorXd pf;    // 9(J-1) pose features
  Eigen::VectorXd vps;   // 3P: shaped (then pose-corrected) points
  Eigen::VectorXd off;   // 3P: pose blend offsets
  bool any_posedirs = false;
  // The d_joints_d_pose buffer whose structural zeros (columns of non-ancestors)
  // are in place: every call writes the same entries, so the 3J x 3J memset
  // (~0.2 MB at 52 joints, the hand stage's largest cost) is done once per buffer.
  const double* zeroed = nullptr;

  struct Point {
    bool has_pd = false;      // nonzero pose blend shapes
    std::vector<int> sup;     // joints with nonzero weight
    std::vector<double> w;    // their weights
    std::vector<int> aff;     // joints whose rotation moves the vertex by skinning
    std::vector<int> begin;   // items of aff[j]: item[begin[j] .. begin[j+1])
    std::vector<int> item;    // indices into sup of joints at or below aff[j]
  };
  std::vector<Point> pts;
  std::vector<so3::Vec3> u;  // per support entry of the current point (J)

  // Held mode (Kinematics::hold): the state at the held (betas, pose), the
  // moving joints' entries overwritten by each evaluate_held().
  struct Held {
    bool on = false;
    std::vector<int> free;          // the free joints, ascending
    std::vector<int> slot;          // J: a free joint's index in free, -1 otherwise
    std::vector<int> moving;        // joints in the free joints' subtrees, parents first
    std::vector<std::vector<int>> free_anc;  // per joint: its free strict ancestors
    std::vector<so3::Mat3> R, Q, W;
    std::vector<so3::Vec3> J, p;    // rest joints (betas held), posed joints
    std::vector<so3::Mat3> Jr;      // J: right Jacobians (the free joints' per call)
    std::vector<char> moves;        // P: the point is skinned below or blended by a free joint
    std::vector<char> blended;      // P: the point's pose blend shapes reach a free joint
    Eigen::VectorXd vps;            // 3P: shaped points plus the held joints' blend offsets
    MatX3 points;                   // P x 3: the points at hold() (no trans)
    MatX PF;                        // 3P x 9F: the free joints' pose blend shapes
    Eigen::VectorXd pf, off;        // 9F free pose features, 3P their offsets
    std::vector<double> DR;         // 3 x 9 x F: dR_a / d theta_a,i of the free joints
    const double* zeroed = nullptr; // as Work::zeroed, for the held d_joints_d_pose
    void free_offsets();            // pf and off from the free joints' R
  };
  Held held;
  // Rest joints J (and Jflat) at these coefficients.
  void rest_joints(const Model& m, const double* betas);
  // Point i skinned at its shaped, pose-corrected position vp by the frames
  // (Qs, ps) about the rest joints Js: sum_s w_s u_s, u_s = Q_k (vp - J_k) + p_k
  // (kept in u for lever()); M = sum_s w_s Q_k when non-null.
  so3::Vec3 skin(int i, const so3::Vec3& vp, const std::vector<so3::Mat3>& Qs, const std::vector<so3::Vec3>& ps,
                 const std::vector<so3::Vec3>& Js, so3::Mat3* M);
  // After skin(i): sum over the support at or below pts[i].aff[j] of w_s (u_s - pa),
  // the lever of that joint's rotation about pa.
  so3::Vec3 lever(int i, size_t j, const so3::Vec3& pa) const {
    const Point& pt = pts[static_cast<size_t>(i)];
    so3::Vec3 d = so3::Vec3::Zero();
    for (int q = pt.begin[j]; q < pt.begin[j + 1]; ++q) {
      const int s = pt.item[q];
      d += pt.w[s] * (u[s] - pa);
    }
    return d;
  }
};

}  // namespace mvfit
