// Kinematics' held mode: a few free joints move, the shape and every other
// joint are held (kinematics.hpp). With the body held, a joint moves only if it
// is free or below a free one, and a point only if a moving joint skins it or a
// free joint's pose blend shape reaches it; everything else is the value at
// hold(). The formulas are evaluate()'s (kinematics.cpp's header), over the
// moving joints and points and the free joints' columns.
#include <string>

#include "core/common/error.hpp"
#include "core/model/kinematics.hpp"
#include "core/model/kinematics_work.hpp"
#include "core/model/so3.hpp"

namespace mvfit {

using so3::Mat3;
using so3::Vec3;

// The free joints' pose features vec(R_a - I) (zero for the root, which has
// none) and the points' offsets from their blend shapes.
void Kinematics::Work::Held::free_offsets() {
  const int nf = static_cast<int>(free.size());
  for (int f = 0; f < nf; ++f)
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c)
        pf[9 * f + 3 * r + c] = free[f] > 0 ? R[free[f]](r, c) - (r == c ? 1.0 : 0.0) : 0.0;
  off.noalias() = PF * pf;
}

void Kinematics::hold(const double* betas, const double* pose, const std::vector<int>& free_joints) {
  Work& w = *work_;
  Work::Held& h = w.held;
  const Model& m = model_;
  const int nj = w.nj, np = static_cast<int>(w.pts.size());
  for (size_t f = 0; f < free_joints.size(); ++f)
    if (free_joints[f] < 0 || free_joints[f] >= nj || (f > 0 && free_joints[f] <= free_joints[f - 1]))
      fail(Errc::inval, "Kinematics::hold: free joints must be ascending, distinct and in [0, " +
                            std::to_string(nj) + ")");
  const int nf = static_cast<int>(free_joints.size());
  // The same free set: the same structural zeros (the previous buffer's stay valid).
  if (!h.on || free_joints != h.free) h.zeroed = nullptr;
  h.free = free_joints;
  h.slot.assign(static_cast<size_t>(nj), -1);
  for (int f = 0; f < nf; ++f) h.slot[free_joints[f]] = f;
  std::vector<char> mov(static_cast<size_t>(nj), 0);
  h.moving.clear();
  for (const int k : w.order)
    if (h.slot[k] >= 0 || (w.parent[k] >= 0 && mov[w.parent[k]])) {
      mov[k] = 1;
      h.moving.push_back(k);
    }
  h.free_anc.assign(static_cast<size_t>(nj), {});
  for (int k = 0; k < nj; ++k)
    for (const int a : w.anc[k])
      if (h.slot[a] >= 0) h.free_anc[k].push_back(a);

  // The whole chain at the held values.
  w.rest_joints(m, betas);
  h.J = w.J;
  h.R.resize(static_cast<size_t>(nj));
  h.Jr.resize(static_cast<size_t>(nj));
  h.Q = h.W = h.R;
  h.p = h.J;
  for (int k = 0; k < nj; ++k) so3::rodrigues(Vec3(pose[3 * k], pose[3 * k + 1], pose[3 * k + 2]), h.R[k], h.Jr[k]);
  chain_frames(w.order, w.parent, h.R, h.J, h.Jr, true, h.Q, h.p, h.W);

  // The points: shaped, plus the held joints' pose blend offsets; the free
  // joints' blend shapes apart (added per evaluation).
  h.vps = w.VT;
  for (int b = 0; b < w.nb; ++b) h.vps += betas[b] * w.ST.row(b).transpose();
  h.PF.setZero(w.any_posedirs ? 3 * np : 0, 9 * nf);
  if (w.any_posedirs) {
    Eigen::VectorXd pf = Eigen::VectorXd::Zero(9 * (nj - 1));
    for (int k = 1; k < nj; ++k)
      for (int r = 0; r < 3 && h.slot[k] < 0; ++r)
        for (int c = 0; c < 3; ++c) pf[9 * (k - 1) + 3 * r + c] = h.R[k](r, c) - (r == c ? 1.0 : 0.0);
    h.vps.noalias() += w.PP * pf;
    for (int f = 0; f < nf; ++f)
      if (free_joints[f] > 0) h.PF.middleCols(9 * f, 9) = w.PP.middleCols(9 * (free_joints[f] - 1), 9);
  }
  h.pf.resize(9 * nf);
  h.off.setZero(h.PF.rows());
  if (w.any_posedirs) h.free_offsets();
  h.moves.assign(static_cast<size_t>(np), 0);
  h.blended.assign(static_cast<size_t>(np), 0);
  h.points.resize(np, 3);
  for (int i = 0; i < np; ++i) {
    h.blended[i] = w.any_posedirs && !h.PF.middleRows(3 * i, 3).isZero(0.0);
    bool moves = h.blended[i];
    for (const int k : w.pts[i].sup) moves = moves || mov[k];
    h.moves[i] = moves;
    Vec3 vp = h.vps.segment<3>(3 * i);
    if (h.blended[i]) vp += h.off.segment<3>(3 * i);
    h.points.row(i) = w.skin(i, vp, h.Q, h.p, h.J, nullptr).transpose();
  }
  h.DR.assign(static_cast<size_t>(27 * nf), 0.0);
  h.on = true;
}

const std::vector<int>& Kinematics::held_joints() const { return work_->held.free; }

PoseEval Kinematics::make_held_eval() const {
  const int np = static_cast<int>(vertex_ids_.size()), nj = model_.num_joints();
  const int nc = 3 * static_cast<int>(work_->held.free.size());
  PoseEval e;
  e.joints.setZero(nj, 3);
  e.points.setZero(np, 3);
  e.d_joints_d_pose.setZero(3 * nj, nc);
  e.d_joints_d_betas.setZero(3 * nj, 0);
  e.d_points_d_pose.setZero(3 * np, nc);
  e.d_points_d_betas.setZero(3 * np, 0);
  e.rotations.assign(nj, Eigen::Matrix3d::Identity());
  e.angular.assign(nj, Eigen::Matrix3d::Zero());
  return e;
}

void Kinematics::evaluate_held(const double* pose, const double* trans, bool with_jacobians, PoseEval& out) {
  Work& w = *work_;
  Work::Held& h = w.held;
  if (!h.on) fail(Errc::inval, "Kinematics::evaluate_held: no hold() before");
  const int nj = w.nj, np = static_cast<int>(w.pts.size()), nf = static_cast<int>(h.free.size()), nc = 3 * nf;
  if (out.joints.rows() != nj || out.points.rows() != np || out.d_joints_d_pose.rows() != 3 * nj ||
      out.d_joints_d_pose.cols() != nc || out.d_joints_d_betas.cols() != 0 || out.d_points_d_pose.rows() != 3 * np ||
      out.d_points_d_pose.cols() != nc || out.d_points_d_betas.cols() != 0 ||
      static_cast<int>(out.rotations.size()) != nj || static_cast<int>(out.angular.size()) != nj)
    out = make_held_eval();
  const Vec3 t(trans[0], trans[1], trans[2]);
  const bool blend = w.any_posedirs && h.PF.size() > 0;

  for (int f = 0; f < nf; ++f) {
    const int a = h.free[f];
    const Vec3 r(pose[3 * a], pose[3 * a + 1], pose[3 * a + 2]);
    if (!with_jacobians) {
      h.R[a] = so3::rodrigues(r);
    } else {
      so3::rodrigues(r, h.R[a], h.Jr[a]);
      if (blend && a > 0) put_rotation_derivatives(h.R[a], h.Jr[a], nf, f, h.DR);
    }
  }
  chain_frames(h.moving, w.parent, h.R, h.J, h.Jr, with_jacobians, h.Q, h.p, h.W);
  put_frames(h.Q, h.p, h.W, t, with_jacobians, out);
  if (with_jacobians) {
    // d p_k / d theta_a (a a free strict ancestor of k); the other entries are structural zeros.
    if (out.d_joints_d_pose.data() != h.zeroed) {
      out.d_joints_d_pose.setZero();
      h.zeroed = out.d_joints_d_pose.data();
    }
    for (const int k : h.moving) {
      double* row0 = out.d_joints_d_pose.data() + 3 * k * nc;
      for (const int a : h.free_anc[k]) {
        const Vec3 d = h.p[k] - h.p[a];
        for (int i = 0; i < 3; ++i) {
          const Vec3 g = h.W[a].col(i).cross(d);
          for (int c = 0; c < 3; ++c) row0[c * nc + 3 * h.slot[a] + i] = g[c];
        }
      }
    }
  }
  if (np == 0) return;
  if (blend) h.free_offsets();
  for (int i = 0; i < np; ++i) {
    double* pr0 = with_jacobians ? out.d_points_d_pose.data() + 3 * i * nc : nullptr;
    if (pr0) std::fill(pr0, pr0 + 3 * nc, 0.0);
    if (!h.moves[i]) {
      out.points.row(i) = h.points.row(i) + t.transpose();
      continue;
    }
    Vec3 vp = h.vps.segment<3>(3 * i);
    if (h.blended[i]) vp += h.off.segment<3>(3 * i);
    Mat3 M;
    const Vec3 v = w.skin(i, vp, h.Q, h.p, h.J, pr0 ? &M : nullptr);
    out.points.row(i) = (v + t).transpose();
    if (!pr0) continue;
    const Work::Point& pt = w.pts[i];
    for (size_t j = 0; j < pt.aff.size(); ++j) {
      const int a = pt.aff[j], f = h.slot[a];
      if (f < 0) continue;
      const Vec3 d = w.lever(i, j, h.p[a]);
      for (int ax = 0; ax < 3; ++ax) {
        const Vec3 g = h.W[a].col(ax).cross(d);
        for (int c = 0; c < 3; ++c) pr0[c * nc + 3 * f + ax] += g[c];
      }
    }
    if (!h.blended[i]) continue;
    // d v / d theta_a,i += M G, G[x][i] = sum_f PF[x][f] dR_a/d theta_a,i [f].
    for (int f = 0; f < nf; ++f) {
      if (h.free[f] == 0) continue;
      Mat3 g;  // g(x, ax)
      for (int x = 0; x < 3; ++x) {
        const double* px = h.PF.data() + (3 * i + x) * h.PF.cols() + 9 * f;
        for (int ax = 0; ax < 3; ++ax) {
          double acc = 0.0;
          for (int e = 0; e < 9; ++e) acc += px[e] * h.DR[(ax * 9 + e) * nf + f];
          g(x, ax) = acc;
        }
      }
      const Mat3 mg = M * g;
      for (int c = 0; c < 3; ++c)
        for (int ax = 0; ax < 3; ++ax) pr0[c * nc + 3 * f + ax] += mg(c, ax);
    }
  }
}

}  // namespace mvfit
