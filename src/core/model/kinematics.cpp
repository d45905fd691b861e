// Kinematics: posed joints and landmark vertices with analytic Jacobians.
//
// Notation (design.md section 2): R_k local rotation, Q_k = Q_parent R_k world
// rotation, J_k rest joint, p_k = p_parent + Q_parent (J_k - J_parent) posed joint.
// A vertex skinned by joint k alone is u_k = Q_k (v_posed - J_k) + p_k, and the
// vertex is sum_k w_k u_k (smplx's A_k = [Q_k | p_k - Q_k J_k]).
// Rotating joint a by d theta_a turns everything below it about p_a with world
// angular velocity omega_i = Q_a Jr(theta_a) e_i, so
//   d p_k / d theta_a,i = omega_i x (p_k - p_a)               (a strict ancestor of k)
//   d v   / d theta_a,i = omega_i x sum_{k below or at a} w_k (u_k - p_a)
//                         + M posedirs_a vec(dR_a / d theta_a,i),   M = sum_k w_k Q_k.
#include "core/model/kinematics.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "core/common/error.hpp"
#include "core/model/so3.hpp"

namespace mvfit {
namespace {

using so3::Mat3;
using so3::Vec3;

void check_finalized(const Model& m, const char* who) {
  if (static_cast<int>(m.parents.size()) != kNumJoints ||
      static_cast<int>(m.order.size()) != kNumJoints || m.j_template.rows() != kNumJoints ||
      m.j_shapedirs.rows() != 3 * kNumJoints || m.j_shapedirs.cols() != m.num_betas() ||
      m.shapedirs.rows() != 3 * m.num_vertices() || m.weights.rows() != m.num_vertices() ||
      m.weights.cols() != kNumJoints)
    fail(Errc::inval, std::string(who) + ": the model is not finalized or inconsistent "
                                         "(run mvfit::validate and mvfit::finalize)");
}

bool has_posedirs(const Model& m) {
  return m.posedirs.rows() == 3 * m.num_vertices() && m.posedirs.cols() == kNumPoseFeatures;
}

}  // namespace

struct Kinematics::Work {
  int nb = 0;
  std::array<int, kNumJoints> order{}, parent{};
  std::array<std::array<int, kNumJoints>, kNumJoints> anc{};  // strict ancestors
  std::array<int, kNumJoints> n_anc{};
  // state of the current evaluation
  std::array<Mat3, kNumJoints> R, Q, Jr, W;  // W = Q Jr: world angular velocities
  std::array<std::array<Mat3, 3>, kNumJoints> dR;  // only when pose blend shapes exist
  std::array<Vec3, kNumJoints> J, p;
  MatX dp_db;  // 72 x nb: d p_k / d beta
  std::array<double, kNumPoseFeatures> pf{};
  bool any_posedirs = false;

  struct Point {
    Vec3 vt;
    MatX S;  // 3 x nb
    MatX P;  // 3 x 207, empty when the vertex has no pose blend shapes
    std::vector<int> sup;     // joints with nonzero weight
    std::vector<double> w;    // their weights
    std::vector<int> aff;     // joints whose rotation moves the vertex by skinning
    std::vector<int> begin;   // items of aff[j]: item[begin[j] .. begin[j+1])
    std::vector<int> item;    // indices into sup of joints at or below aff[j]
  };
  std::vector<Point> pts;
  std::array<Vec3, kNumJoints> u;  // per support entry of the current point
};

Kinematics::Kinematics(const Model& model, std::vector<int> vertex_ids, int num_betas)
    : model_(model), vertex_ids_(std::move(vertex_ids)), num_betas_(num_betas),
      work_(std::make_shared<Work>()) {
  check_finalized(model, "Kinematics");
  if (num_betas < 0 || num_betas > model.num_betas())
    fail(Errc::inval, "Kinematics: num_betas " + std::to_string(num_betas) +
                          " outside [0, " + std::to_string(model.num_betas()) + "]");
  const int n = model.num_vertices();
  for (int id : vertex_ids_)
    if (id < 0 || id >= n)
      fail(Errc::inval, "Kinematics: vertex id " + std::to_string(id) + " outside [0, " +
                            std::to_string(n) + ")");
  Work& w = *work_;
  w.nb = num_betas;
  for (int k = 0; k < kNumJoints; ++k) {
    w.order[k] = model.order[k];
    w.parent[k] = model.parents[k];
  }
  for (int k = 0; k < kNumJoints; ++k) {
    int cnt = 0;
    for (int a = w.parent[k]; a >= 0; a = w.parent[a]) {
      if (cnt == kNumJoints || a >= kNumJoints) fail(Errc::tree, "Kinematics: parents are not a tree");
      w.anc[k][cnt++] = a;
    }
    w.n_anc[k] = cnt;
  }
  w.dp_db.setZero(3 * kNumJoints, num_betas);
  const bool pd = has_posedirs(model);
  w.pts.resize(vertex_ids_.size());
  for (size_t i = 0; i < vertex_ids_.size(); ++i) {
    const int id = vertex_ids_[i];
    Work::Point& pt = w.pts[i];
    pt.vt = model.v_template.row(id).transpose();
    pt.S = model.shapedirs.block(3 * id, 0, 3, num_betas);
    if (pd && !model.posedirs.block(3 * id, 0, 3, kNumPoseFeatures).isZero(0.0)) {
      pt.P = model.posedirs.block(3 * id, 0, 3, kNumPoseFeatures);
      w.any_posedirs = true;
    }
    std::array<bool, kNumJoints> mark{};
    for (int k = 0; k < kNumJoints; ++k) {
      const double wk = model.weights(id, k);
      if (wk == 0.0) continue;
      pt.sup.push_back(k);
      pt.w.push_back(wk);
      mark[k] = true;
      for (int j = 0; j < w.n_anc[k]; ++j) mark[w.anc[k][j]] = true;
    }
    for (int a = 0; a < kNumJoints; ++a) {
      if (!mark[a]) continue;
      pt.aff.push_back(a);
      pt.begin.push_back(static_cast<int>(pt.item.size()));
      for (size_t s = 0; s < pt.sup.size(); ++s) {
        const int k = pt.sup[s];
        bool below = (k == a);
        for (int j = 0; j < w.n_anc[k] && !below; ++j) below = (w.anc[k][j] == a);
        if (below) pt.item.push_back(static_cast<int>(s));
      }
    }
    pt.begin.push_back(static_cast<int>(pt.item.size()));
  }
}

PoseEval Kinematics::make_eval() const {
  const int np = static_cast<int>(vertex_ids_.size());
  PoseEval e;
  e.joints.setZero(kNumJoints, 3);
  e.points.setZero(np, 3);
  e.d_joints_d_pose.setZero(3 * kNumJoints, kNumPoseParams);
  e.d_joints_d_betas.setZero(3 * kNumJoints, num_betas_);
  e.d_points_d_pose.setZero(3 * np, kNumPoseParams);
  e.d_points_d_betas.setZero(3 * np, num_betas_);
  return e;
}

void Kinematics::evaluate(const double* betas, const double* pose, const double* trans,
                          bool with_jacobians, PoseEval& out) {
  Work& w = *work_;
  const Model& m = model_;
  const int nb = w.nb;
  const int np = static_cast<int>(w.pts.size());
  if (out.joints.rows() != kNumJoints || out.points.rows() != np ||
      out.d_joints_d_pose.rows() != 3 * kNumJoints ||
      out.d_joints_d_betas.cols() != nb || out.d_points_d_pose.rows() != 3 * np ||
      out.d_points_d_betas.rows() != 3 * np || out.d_points_d_betas.cols() != nb)
    out = make_eval();
  const Vec3 t(trans[0], trans[1], trans[2]);
  const bool blend_jac = with_jacobians && w.any_posedirs;

  // Rest joints from the regressed template and shape directions.
  for (int k = 0; k < kNumJoints; ++k)
    for (int c = 0; c < 3; ++c) {
      const double* js = m.j_shapedirs.data() + (3 * k + c) * m.j_shapedirs.cols();
      double s = m.j_template(k, c);
      for (int b = 0; b < nb; ++b) s += js[b] * betas[b];
      w.J[k][c] = s;
    }
  // Local rotations and the chain (parents first).
  for (int k = 0; k < kNumJoints; ++k) {
    const Vec3 r(pose[3 * k], pose[3 * k + 1], pose[3 * k + 2]);
    if (with_jacobians) {
      so3::rodrigues(r, w.R[k], w.Jr[k]);
      if (blend_jac && k > 0)
        for (int i = 0; i < 3; ++i) w.dR[k][i] = w.R[k] * so3::hat(w.Jr[k].col(i));
    } else {
      w.R[k] = so3::rodrigues(r);
    }
  }
  for (int k : w.order) {
    const int par = w.parent[k];
    if (par < 0) {
      w.Q[k] = w.R[k];
      w.p[k] = w.J[k];
    } else {
      w.Q[k].noalias() = w.Q[par] * w.R[k];
      w.p[k].noalias() = w.p[par] + w.Q[par] * (w.J[k] - w.J[par]);
    }
    if (with_jacobians) w.W[k].noalias() = w.Q[k] * w.Jr[k];
  }
  for (int k = 0; k < kNumJoints; ++k) out.joints.row(k) = (w.p[k] + t).transpose();

  if (with_jacobians) {
    // d p_k / d theta: only strict ancestors of k contribute.
    out.d_joints_d_pose.setZero();
    for (int k = 0; k < kNumJoints; ++k) {
      double* row0 = out.d_joints_d_pose.data() + 3 * k * kNumPoseParams;
      for (int j = 0; j < w.n_anc[k]; ++j) {
        const int a = w.anc[k][j];
        const Vec3 d = w.p[k] - w.p[a];
        for (int i = 0; i < 3; ++i) {
          const Vec3 g = w.W[a].col(i).cross(d);
          for (int c = 0; c < 3; ++c) row0[c * kNumPoseParams + 3 * a + i] = g[c];
        }
      }
    }
    // d p_k / d beta = d p_par / d beta + Q_par (JS_k - JS_par).
    const double* JS = m.j_shapedirs.data();
    const int ldj = static_cast<int>(m.j_shapedirs.cols());
    for (int k : w.order) {
      const int par = w.parent[k];
      double* dk = w.dp_db.data() + 3 * k * nb;
      if (par < 0) {
        for (int c = 0; c < 3; ++c)
          for (int b = 0; b < nb; ++b) dk[c * nb + b] = JS[(3 * k + c) * ldj + b];
        continue;
      }
      const double* dp = w.dp_db.data() + 3 * par * nb;
      const Mat3& Qp = w.Q[par];
      for (int b = 0; b < nb; ++b) {
        double e[3];
        for (int c = 0; c < 3; ++c) e[c] = JS[(3 * k + c) * ldj + b] - JS[(3 * par + c) * ldj + b];
        for (int c = 0; c < 3; ++c)
          dk[c * nb + b] = dp[c * nb + b] + Qp(c, 0) * e[0] + Qp(c, 1) * e[1] + Qp(c, 2) * e[2];
      }
    }
    out.d_joints_d_betas = w.dp_db;  // same size: no allocation
  }

  if (np == 0) return;
  if (w.any_posedirs)
    for (int k = 1; k < kNumJoints; ++k)
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c)
          w.pf[9 * (k - 1) + 3 * r + c] = w.R[k](r, c) - (r == c ? 1.0 : 0.0);

  for (int i = 0; i < np; ++i) {
    const Work::Point& pt = w.pts[i];
    Vec3 vp = pt.vt;
    for (int c = 0; c < 3; ++c) {
      const double* s = pt.S.data() + c * nb;
      double acc = 0.0;
      for (int b = 0; b < nb; ++b) acc += s[b] * betas[b];
      if (pt.P.size()) {
        const double* pr = pt.P.data() + c * kNumPoseFeatures;
        for (int f = 0; f < kNumPoseFeatures; ++f) acc += pr[f] * w.pf[f];
      }
      vp[c] += acc;
    }
    Vec3 v = Vec3::Zero();
    Mat3 M = Mat3::Zero();
    const int ns = static_cast<int>(pt.sup.size());
    for (int s = 0; s < ns; ++s) {
      const int k = pt.sup[s];
      w.u[s].noalias() = w.Q[k] * (vp - w.J[k]) + w.p[k];
      v += pt.w[s] * w.u[s];
      if (with_jacobians) M += pt.w[s] * w.Q[k];
    }
    out.points.row(i) = (v + t).transpose();
    if (!with_jacobians) continue;

    double* pr0 = out.d_points_d_pose.data() + 3 * i * kNumPoseParams;
    std::fill(pr0, pr0 + 3 * kNumPoseParams, 0.0);
    for (size_t j = 0; j < pt.aff.size(); ++j) {
      const int a = pt.aff[j];
      Vec3 d = Vec3::Zero();
      for (int q = pt.begin[j]; q < pt.begin[j + 1]; ++q) {
        const int s = pt.item[q];
        d += pt.w[s] * (w.u[s] - w.p[a]);
      }
      for (int ax = 0; ax < 3; ++ax) {
        const Vec3 g = w.W[a].col(ax).cross(d);
        for (int c = 0; c < 3; ++c) pr0[c * kNumPoseParams + 3 * a + ax] += g[c];
      }
    }
    if (pt.P.size()) {
      for (int a = 1; a < kNumJoints; ++a)
        for (int ax = 0; ax < 3; ++ax) {
          const Mat3& D = w.dR[a][ax];
          Vec3 dvp;
          for (int c = 0; c < 3; ++c) {
            const double* pr = pt.P.data() + c * kNumPoseFeatures + 9 * (a - 1);
            double acc = 0.0;
            for (int r = 0; r < 3; ++r)
              for (int cc = 0; cc < 3; ++cc) acc += pr[3 * r + cc] * D(r, cc);
            dvp[c] = acc;
          }
          const Vec3 g = M * dvp;
          for (int c = 0; c < 3; ++c) pr0[c * kNumPoseParams + 3 * a + ax] += g[c];
        }
    }
    // d v / d beta = M S + sum_k w_k (d p_k / d beta - Q_k JS_k).
    double* br0 = out.d_points_d_betas.data() + 3 * i * nb;
    const double* JS = m.j_shapedirs.data();
    const int ldj = static_cast<int>(m.j_shapedirs.cols());
    for (int b = 0; b < nb; ++b) {
      Vec3 sb(pt.S(0, b), pt.S(1, b), pt.S(2, b));
      Vec3 g = M * sb;
      for (int s = 0; s < ns; ++s) {
        const int k = pt.sup[s];
        const double* dk = w.dp_db.data() + 3 * k * nb;
        const Vec3 js(JS[(3 * k) * ldj + b], JS[(3 * k + 1) * ldj + b], JS[(3 * k + 2) * ldj + b]);
        const Vec3 dpk(dk[b], dk[nb + b], dk[2 * nb + b]);
        g += pt.w[s] * (dpk - w.Q[k] * js);
      }
      for (int c = 0; c < 3; ++c) br0[c * nb + b] = g[c];
    }
  }
}

// Full mesh, step by step as smplx lbs.py (with the parent-first order instead of
// index order, which is the same for SMPL's parents[k] < k).
void forward(const Model& model, const double* betas, int num_betas, const double* pose,
             const double* trans, double* vertices_out, double* joints_out) {
  check_finalized(model, "forward");
  if (num_betas < 0 || num_betas > model.num_betas() || (num_betas > 0 && !betas))
    fail(Errc::inval, "forward: num_betas " + std::to_string(num_betas) + " outside [0, " +
                          std::to_string(model.num_betas()) + "] or betas missing");
  for (int b = 0; b < num_betas; ++b)
    if (!std::isfinite(betas[b])) fail(Errc::nonfinite, "forward: betas has a NaN or Inf");
  for (int i = 0; pose && i < kNumPoseParams; ++i)
    if (!std::isfinite(pose[i])) fail(Errc::nonfinite, "forward: pose has a NaN or Inf");
  for (int i = 0; trans && i < 3; ++i)
    if (!std::isfinite(trans[i])) fail(Errc::nonfinite, "forward: trans has a NaN or Inf");
  const int n = model.num_vertices();
  const Vec3 t = trans ? Vec3(trans[0], trans[1], trans[2]) : Vec3::Zero();

  // 1-2. v_shaped and J = J_regressor v_shaped (a mesh pass only if the mesh is wanted).
  MatX3 v_shaped;
  std::array<Vec3, kNumJoints> J;
  if (vertices_out) {
    v_shaped = model.v_template;
    for (int i = 0; i < n; ++i)
      for (int c = 0; c < 3; ++c) {
        const double* s = model.shapedirs.data() + (3 * i + c) * model.shapedirs.cols();
        double acc = 0.0;
        for (int b = 0; b < num_betas; ++b) acc += s[b] * betas[b];
        v_shaped(i, c) += acc;
      }
    const MatX3 jr = model.j_regressor * v_shaped;
    for (int k = 0; k < kNumJoints; ++k) J[k] = jr.row(k).transpose();
  } else {
    for (int k = 0; k < kNumJoints; ++k)
      for (int c = 0; c < 3; ++c) {
        const double* js = model.j_shapedirs.data() + (3 * k + c) * model.j_shapedirs.cols();
        double acc = model.j_template(k, c);
        for (int b = 0; b < num_betas; ++b) acc += js[b] * betas[b];
        J[k][c] = acc;
      }
  }
  // 3. rotations; 5. chained transforms G_k = [Q_k | g_k] and A_k = [Q_k | g_k - Q_k J_k].
  std::array<Mat3, kNumJoints> R, Q;
  std::array<Vec3, kNumJoints> g, at;
  for (int k = 0; k < kNumJoints; ++k)
    R[k] = pose ? so3::rodrigues(Vec3(pose[3 * k], pose[3 * k + 1], pose[3 * k + 2]))
                : Mat3::Identity();
  for (int k : model.order) {
    const int par = model.parents[k];
    if (par < 0) {
      Q[k] = R[k];
      g[k] = J[k];
    } else {
      Q[k] = Q[par] * R[k];
      g[k] = Q[par] * (J[k] - J[par]) + g[par];
    }
    at[k] = g[k] - Q[k] * J[k];
  }
  if (joints_out)
    for (int k = 0; k < kNumJoints; ++k)
      for (int c = 0; c < 3; ++c) joints_out[3 * k + c] = g[k][c] + t[c];
  if (!vertices_out) return;

  // 4. pose blend shapes with pose_feature = vec(R_1..23 - I), row-major.
  if (has_posedirs(model)) {
    Eigen::Matrix<double, kNumPoseFeatures, 1> pf;
    for (int k = 1; k < kNumJoints; ++k)
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) pf[9 * (k - 1) + 3 * r + c] = R[k](r, c) - (r == c ? 1.0 : 0.0);
    const Eigen::VectorXd off = model.posedirs * pf;
    for (int i = 0; i < n; ++i)
      for (int c = 0; c < 3; ++c) v_shaped(i, c) += off[3 * i + c];
  }
  // 6. skinning T_i = sum_k w_ik A_k, then translation.
  for (int i = 0; i < n; ++i) {
    Mat3 TR = Mat3::Zero();
    Vec3 Tt = Vec3::Zero();
    const double* wi = model.weights.data() + i * kNumJoints;
    for (int k = 0; k < kNumJoints; ++k) {
      if (wi[k] == 0.0) continue;  // exact: a zero weight adds exactly nothing
      TR += wi[k] * Q[k];
      Tt += wi[k] * at[k];
    }
    const Vec3 v = TR * v_shaped.row(i).transpose() + Tt + t;
    for (int c = 0; c < 3; ++c) vertices_out[3 * i + c] = v[c];
  }
}

}  // namespace mvfit
