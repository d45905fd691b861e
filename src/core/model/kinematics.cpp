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
#include <cmath>
#include <string>

#include "core/common/error.hpp"
#include "core/model/kinematics_work.hpp"
#include "core/model/so3.hpp"

namespace mvfit {
namespace {

using so3::Mat3;
using so3::Vec3;

void check_finalized(const Model& m, const char* who) {
  const int nj = m.num_joints();
  if (nj < 1 || static_cast<int>(m.order.size()) != nj || m.j_template.rows() != nj ||
      m.j_shapedirs.rows() != 3 * nj || m.j_shapedirs.cols() != m.num_betas() ||
      m.shapedirs.rows() != 3 * m.num_vertices() || m.weights.rows() != m.num_vertices() ||
      m.weights.cols() != nj || static_cast<int>(m.joint_names.size()) != nj)
    fail(Errc::inval, std::string(who) + ": the model is not finalized or inconsistent "
                                         "(run mvfit::validate and mvfit::finalize)");
}

bool has_posedirs(const Model& m) {
  return m.posedirs.rows() == 3 * m.num_vertices() && m.posedirs.cols() == m.num_pose_features();
}

}  // namespace

// Rest joints: j_template + sum_b beta_b JT_b (axpys, vectorized).
void Kinematics::Work::rest_joints(const Model& m, const double* betas) {
  for (int r = 0; r < 3 * nj; ++r) Jflat[r] = m.j_template.data()[r];
  for (int b = 0; b < nb; ++b) {
    const double* jt = JT.data() + b * 3 * nj;
    const double bb = betas[b];
    for (int r = 0; r < 3 * nj; ++r) Jflat[r] += bb * jt[r];
  }
  for (int k = 0; k < nj; ++k) J[k] = Jflat.segment<3>(3 * k);
}

Vec3 Kinematics::Work::skin(int i, const Vec3& vp, const std::vector<Mat3>& Qs, const std::vector<Vec3>& ps,
                            const std::vector<Vec3>& Js, Mat3* M) {
  const Point& pt = pts[static_cast<size_t>(i)];
  Vec3 v = Vec3::Zero();
  if (M) M->setZero();
  for (size_t s = 0; s < pt.sup.size(); ++s) {
    const int k = pt.sup[s];
    u[s].noalias() = Qs[k] * (vp - Js[k]) + ps[k];
    v += pt.w[s] * u[s];
    if (M) *M += pt.w[s] * Qs[k];
  }
  return v;
}

Kinematics::Kinematics(const Model& model, std::vector<int> vertex_ids, int num_betas, int num_expression)
    : model_(model), vertex_ids_(std::move(vertex_ids)), num_betas_(num_betas),
      num_expression_(num_expression), work_(std::make_shared<Work>()) {
  check_finalized(model, "Kinematics");
  if (num_betas < 0 || num_betas > model.num_betas())
    fail(Errc::inval, "Kinematics: num_betas " + std::to_string(num_betas) +
                          " outside [0, " + std::to_string(model.num_betas()) + "]");
  if (num_expression < 0 || num_expression > model.num_expression() ||
      (num_expression > 0 && (model.j_exprdirs.rows() != 3 * model.num_joints() ||
                              model.exprdirs.rows() != 3 * model.num_vertices())))
    fail(Errc::inval, "Kinematics: num_expression " + std::to_string(num_expression) +
                          " outside [0, " + std::to_string(model.num_expression()) + "]");
  const int ne = num_expression;
  const int n = model.num_vertices();
  for (int id : vertex_ids_)
    if (id < 0 || id >= n)
      fail(Errc::inval, "Kinematics: vertex id " + std::to_string(id) + " outside [0, " +
                            std::to_string(n) + ")");
  Work& w = *work_;
  const int nj = model.num_joints();
  // The coefficients are the shape's, then the expression's: one set of
  // directions (shaped = template + sum_b c_b dir_b) for the hot loops.
  const int nc = num_betas + ne;
  MatX jdirs(3 * nj, nc);
  jdirs.leftCols(num_betas) = model.j_shapedirs.leftCols(num_betas);
  if (ne > 0) jdirs.rightCols(ne) = model.j_exprdirs.leftCols(ne);
  w.nb = nc;
  w.nj = nj;
  w.order = model.order;
  w.parent = model.parents;
  w.anc.assign(nj, {});
  w.n_anc.assign(nj, 0);
  for (int k = 0; k < nj; ++k) {
    int cnt = 0;
    for (int a = w.parent[k]; a >= 0; a = w.parent[a]) {
      if (cnt == nj || a >= nj) fail(Errc::tree, "Kinematics: parents are not a tree");
      w.anc[k].push_back(a);
      ++cnt;
    }
    w.n_anc[k] = cnt;
  }
  w.R.assign(nj, Mat3::Identity());
  w.Q = w.Jr = w.W = w.R;
  w.J.assign(nj, Vec3::Zero());
  w.p = w.u = w.J;
  w.DR.assign(static_cast<size_t>(3 * 9 * nj), 0.0);
  w.G.assign(static_cast<size_t>(3 * 3 * nj), 0.0);
  w.Jflat.setZero(3 * nj);
  w.pf.setZero(9 * (nj - 1));
  w.dp_db.setZero(3 * nj, nc);
  w.JT = jdirs.transpose();
  w.JSc = jdirs;
  w.JSd = w.JSc;
  for (int k = 0; k < nj; ++k)
    if (w.parent[k] >= 0) w.JSd.middleRows(3 * k, 3) -= w.JSc.middleRows(3 * w.parent[k], 3);
  w.da_db.setZero(3 * nj, nc);
  const int nf = model.num_pose_features();
  const int np = static_cast<int>(vertex_ids_.size());
  const bool pd = has_posedirs(model);
  w.ST.setZero(nc, 3 * np);
  w.VT.setZero(3 * np);
  w.vps.setZero(3 * np);
  w.off.setZero(3 * np);
  w.pts.resize(np);
  for (int i = 0; i < np; ++i)
    if (pd && !model.posedirs.block(3 * vertex_ids_[i], 0, 3, nf).isZero(0.0))
      w.any_posedirs = true;
  if (w.any_posedirs) {
    w.PP.setZero(3 * np, nf);
    w.PR.assign(static_cast<size_t>(np) * 3 * 9 * nj, 0.0);
  }
  w.SP.setZero(3 * np, nc);
  for (int i = 0; i < np; ++i) {
    const int id = vertex_ids_[i];
    Work::Point& pt = w.pts[i];
    for (int c = 0; c < 3; ++c) {
      w.VT[3 * i + c] = model.v_template(id, c);
      for (int b = 0; b < num_betas; ++b)
        w.SP(3 * i + c, b) = w.ST(b, 3 * i + c) = model.shapedirs(3 * id + c, b);
      for (int e = 0; e < ne; ++e)
        w.SP(3 * i + c, num_betas + e) = w.ST(num_betas + e, 3 * i + c) = model.exprdirs(3 * id + c, e);
    }
    if (w.any_posedirs) {
      w.PP.middleRows(3 * i, 3) = model.posedirs.middleRows(3 * id, 3);
      pt.has_pd = !w.PP.middleRows(3 * i, 3).isZero(0.0);
      for (int x = 0; x < 3; ++x)
        for (int f = 0; f < 9; ++f)
          for (int a = 1; a < nj; ++a)
            w.PR[((3 * i + x) * 9 + f) * nj + a - 1] = w.PP(3 * i + x, 9 * (a - 1) + f);
    }
    std::vector<bool> mark(nj, false);
    for (int k = 0; k < nj; ++k) {
      const double wk = model.weights(id, k);
      if (wk == 0.0) continue;
      pt.sup.push_back(k);
      pt.w.push_back(wk);
      mark[k] = true;
      for (int j = 0; j < w.n_anc[k]; ++j) mark[w.anc[k][j]] = true;
    }
    for (int a = 0; a < nj; ++a) {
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

Kinematics::Kinematics(const Kinematics& other)
    : model_(other.model_), vertex_ids_(other.vertex_ids_), num_betas_(other.num_betas_),
      num_expression_(other.num_expression_), work_(std::make_shared<Work>(*other.work_)) {}

PoseEval Kinematics::make_eval() const {
  const int np = static_cast<int>(vertex_ids_.size());
  const int nj = model_.num_joints(), npp = model_.num_pose_params();
  PoseEval e;
  e.joints.setZero(nj, 3);
  e.points.setZero(np, 3);
  e.d_joints_d_pose.setZero(3 * nj, npp);
  e.d_joints_d_betas.setZero(3 * nj, num_coefficients());
  e.d_points_d_pose.setZero(3 * np, npp);
  e.d_points_d_betas.setZero(3 * np, num_coefficients());
  e.rotations.assign(nj, Eigen::Matrix3d::Identity());
  e.angular.assign(nj, Eigen::Matrix3d::Zero());
  return e;
}

void Kinematics::evaluate(const double* betas, const double* pose, const double* trans,
                          bool with_jacobians, PoseEval& out) {
  Work& w = *work_;
  const Model& m = model_;
  const int nb = w.nb;
  const int nj = w.nj, npp = 3 * nj;
  const int np = static_cast<int>(w.pts.size());
  if (out.joints.rows() != nj || out.points.rows() != np || out.d_joints_d_pose.rows() != 3 * nj ||
      out.d_joints_d_pose.cols() != npp || out.d_joints_d_betas.cols() != nb ||
      out.d_joints_d_betas.rows() != 3 * nj || out.d_points_d_pose.rows() != 3 * np ||
      out.d_points_d_pose.cols() != npp || out.d_points_d_betas.rows() != 3 * np ||
      out.d_points_d_betas.cols() != nb || static_cast<int>(out.rotations.size()) != nj ||
      static_cast<int>(out.angular.size()) != nj)
    out = make_eval();
  const Vec3 t(trans[0], trans[1], trans[2]);
  const bool blend_jac = with_jacobians && w.any_posedirs;

  w.rest_joints(m, betas);

  // Local rotations, then the chain (parents first).
  for (int k = 0; k < nj; ++k) {
    const Vec3 r(pose[3 * k], pose[3 * k + 1], pose[3 * k + 2]);
    if (with_jacobians) {
      so3::rodrigues(r, w.R[k], w.Jr[k]);
      if (blend_jac && k > 0) put_rotation_derivatives(w.R[k], w.Jr[k], nj, k - 1, w.DR);
    } else {
      w.R[k] = so3::rodrigues(r);
    }
  }
  chain_frames(w.order, w.parent, w.R, w.J, w.Jr, with_jacobians, w.Q, w.p, w.W);
  put_frames(w.Q, w.p, w.W, t, with_jacobians, out);

  if (with_jacobians) {
    // d p_k / d theta: only strict ancestors of k contribute.
    if (out.d_joints_d_pose.data() != w.zeroed) {
      out.d_joints_d_pose.setZero();
      w.zeroed = out.d_joints_d_pose.data();
    }
    for (int k = 0; k < nj; ++k) {
      double* row0 = out.d_joints_d_pose.data() + 3 * k * npp;
      for (int j = 0; j < w.n_anc[k]; ++j) {
        const int a = w.anc[k][j];
        const Vec3 d = w.p[k] - w.p[a];
        for (int i = 0; i < 3; ++i) {
          const Vec3 g = w.W[a].col(i).cross(d);
          for (int c = 0; c < 3; ++c) row0[c * npp + 3 * a + i] = g[c];
        }
      }
    }
    // d p_k / d beta = d p_par / d beta + Q_par (JS_k - JS_par), and the skinning
    // translation's d (p_k - Q_k J_k) / d beta = d p_k / d beta - Q_k JS_k.
    for (int k : w.order) {
      const int par = w.parent[k];
      double* __restrict dk = w.dp_db.data() + 3 * k * nb;
      const double* __restrict e = w.JSd.data() + 3 * k * nb;
      if (par < 0) {
        std::copy(e, e + 3 * nb, dk);
      } else {
        const double* __restrict dp = w.dp_db.data() + 3 * par * nb;
        const Mat3& Qp = w.Q[par];
        for (int c = 0; c < 3; ++c) {
          const double q0 = Qp(c, 0), q1 = Qp(c, 1), q2 = Qp(c, 2);
          for (int b = 0; b < nb; ++b)
            dk[c * nb + b] = dp[c * nb + b] + q0 * e[b] + q1 * e[nb + b] + q2 * e[2 * nb + b];
        }
      }
      if (np == 0) continue;
      double* __restrict da = w.da_db.data() + 3 * k * nb;
      const double* __restrict js = w.JSc.data() + 3 * k * nb;
      const Mat3& Qk = w.Q[k];
      for (int c = 0; c < 3; ++c) {
        const double q0 = Qk(c, 0), q1 = Qk(c, 1), q2 = Qk(c, 2);
        for (int b = 0; b < nb; ++b)
          da[c * nb + b] = dk[c * nb + b] - (q0 * js[b] + q1 * js[nb + b] + q2 * js[2 * nb + b]);
      }
    }
    out.d_joints_d_betas = w.dp_db;  // same size: no allocation
  }

  if (np == 0) return;
  // Shaped points, then pose blend offsets (all points at once).
  w.vps = w.VT;
  for (int b = 0; b < nb; ++b) w.vps += betas[b] * w.ST.row(b).transpose();
  if (w.any_posedirs) {
    for (int k = 1; k < nj; ++k)
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c)
          w.pf[9 * (k - 1) + 3 * r + c] = w.R[k](r, c) - (r == c ? 1.0 : 0.0);
    w.off.noalias() = w.PP * w.pf;
    w.vps += w.off;
  }

  for (int i = 0; i < np; ++i) {
    const Work::Point& pt = w.pts[i];
    const Vec3 vp = w.vps.segment<3>(3 * i);
    Mat3 M;
    const Vec3 v = w.skin(i, vp, w.Q, w.p, w.J, with_jacobians ? &M : nullptr);
    const int ns = static_cast<int>(pt.sup.size());
    out.points.row(i) = (v + t).transpose();
    if (!with_jacobians) continue;

    double* pr0 = out.d_points_d_pose.data() + 3 * i * npp;
    std::fill(pr0, pr0 + 3 * npp, 0.0);
    for (size_t j = 0; j < pt.aff.size(); ++j) {
      const int a = pt.aff[j];
      const Vec3 d = w.lever(i, j, w.p[a]);
      for (int ax = 0; ax < 3; ++ax) {
        const Vec3 g = w.W[a].col(ax).cross(d);
        for (int c = 0; c < 3; ++c) pr0[c * npp + 3 * a + ax] += g[c];
      }
    }
    if (pt.has_pd) {
      // G[x][i][a] = sum_f P[x][f][a] DR[i][f][a]; then d v / d theta_a,i += M G[.][i][a].
      const int L = nj;
      const double* pr = w.PR.data() + static_cast<size_t>(3 * i) * 9 * L;
      const double* __restrict dr = w.DR.data();
      for (int x = 0; x < 3; ++x) {
        const double* __restrict px = pr + 9 * x * L;
        double* __restrict g = w.G.data() + 3 * x * L;
        for (int a = 0; a < L; ++a) {  // accumulators stay in registers over f
          double g0 = 0.0, g1 = 0.0, g2 = 0.0;
          for (int f = 0; f < 9; ++f) {
            const double pv = px[f * L + a];
            g0 += pv * dr[f * L + a];
            g1 += pv * dr[(9 + f) * L + a];
            g2 += pv * dr[(18 + f) * L + a];
          }
          g[a] = g0;
          g[L + a] = g1;
          g[2 * L + a] = g2;
        }
      }
      for (int c = 0; c < 3; ++c)
        for (int ax = 0; ax < 3; ++ax) {
          const double* g0 = w.G.data() + ax * L;
          const double* g1 = w.G.data() + (3 + ax) * L;
          const double* g2 = w.G.data() + (6 + ax) * L;
          const double m0 = M(c, 0), m1 = M(c, 1), m2 = M(c, 2);
          double* dst = pr0 + c * npp + 3 + ax;  // joint a is column 3 (a + 1) + ax
          for (int a = 0; a < L - 1; ++a) dst[3 * a] += m0 * g0[a] + m1 * g1[a] + m2 * g2[a];
        }
    }
    // d v / d beta = M S + sum_k w_k d (p_k - Q_k J_k) / d beta.
    double* __restrict br0 = out.d_points_d_betas.data() + 3 * i * nb;
    const double* __restrict sp = w.SP.data() + 3 * i * nb;
    for (int c = 0; c < 3; ++c) {
      double* __restrict g = br0 + c * nb;
      const double m0 = M(c, 0), m1 = M(c, 1), m2 = M(c, 2);
      for (int b = 0; b < nb; ++b) g[b] = m0 * sp[b] + m1 * sp[nb + b] + m2 * sp[2 * nb + b];
      for (int s = 0; s < ns; ++s) {
        const double ws = pt.w[s];
        const double* __restrict da = w.da_db.data() + (3 * pt.sup[s] + c) * nb;
        for (int b = 0; b < nb; ++b) g[b] += ws * da[b];
      }
    }
  }
}

// Full mesh, step by step as smplx lbs.py (with the parent-first order instead of
// index order, which is the same for SMPL's parents[k] < k).
void forward(const Model& model, const double* betas, int num_betas, const double* pose,
             const double* trans, double* vertices_out, double* joints_out, const double* expression,
             int num_expression) {
  check_finalized(model, "forward");
  if (num_betas < 0 || num_betas > model.num_betas() || (num_betas > 0 && !betas))
    fail(Errc::inval, "forward: num_betas " + std::to_string(num_betas) + " outside [0, " +
                          std::to_string(model.num_betas()) + "] or betas missing");
  if (!expression) num_expression = 0;
  if (num_expression < 0 || num_expression > model.num_expression() ||
      (num_expression > 0 && model.j_exprdirs.rows() != 3 * model.num_joints()))
    fail(Errc::inval, "forward: num_expression " + std::to_string(num_expression) + " outside [0, " +
                          std::to_string(model.num_expression()) + "]");
  for (int b = 0; b < num_betas; ++b)
    if (!std::isfinite(betas[b])) fail(Errc::nonfinite, "forward: betas has a NaN or Inf");
  for (int e = 0; e < num_expression; ++e)
    if (!std::isfinite(expression[e])) fail(Errc::nonfinite, "forward: expression has a NaN or Inf");
  const int nj = model.num_joints();
  for (int i = 0; pose && i < 3 * nj; ++i)
    if (!std::isfinite(pose[i])) fail(Errc::nonfinite, "forward: pose has a NaN or Inf");
  for (int i = 0; trans && i < 3; ++i)
    if (!std::isfinite(trans[i])) fail(Errc::nonfinite, "forward: trans has a NaN or Inf");
  const int n = model.num_vertices();
  const Vec3 t = trans ? Vec3(trans[0], trans[1], trans[2]) : Vec3::Zero();

  // 1-2. v_shaped and J = J_regressor v_shaped (a mesh pass only if the mesh is wanted).
  MatX3 v_shaped;
  std::vector<Vec3> J(nj);
  if (vertices_out) {
    v_shaped = model.v_template;
    for (int i = 0; i < n; ++i)
      for (int c = 0; c < 3; ++c) {
        const double* s = model.shapedirs.data() + (3 * i + c) * model.shapedirs.cols();
        double acc = 0.0;
        for (int b = 0; b < num_betas; ++b) acc += s[b] * betas[b];
        const double* x = num_expression ? model.exprdirs.data() + (3 * i + c) * model.exprdirs.cols() : nullptr;
        for (int e = 0; e < num_expression; ++e) acc += x[e] * expression[e];
        v_shaped(i, c) += acc;
      }
    const MatX3 jr = model.j_regressor * v_shaped;
    for (int k = 0; k < nj; ++k) J[k] = jr.row(k).transpose();
  } else {
    for (int k = 0; k < nj; ++k)
      for (int c = 0; c < 3; ++c) {
        const double* js = model.j_shapedirs.data() + (3 * k + c) * model.j_shapedirs.cols();
        double acc = model.j_template(k, c);
        for (int b = 0; b < num_betas; ++b) acc += js[b] * betas[b];
        for (int e = 0; e < num_expression; ++e) acc += model.j_exprdirs(3 * k + c, e) * expression[e];
        J[k][c] = acc;
      }
  }
  // 3. rotations; 5. chained transforms G_k = [Q_k | g_k] and A_k = [Q_k | g_k - Q_k J_k].
  std::vector<Mat3> R(nj), Q(nj);
  std::vector<Vec3> g(nj), at(nj);
  for (int k = 0; k < nj; ++k)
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
    for (int k = 0; k < nj; ++k)
      for (int c = 0; c < 3; ++c) joints_out[3 * k + c] = g[k][c] + t[c];
  if (!vertices_out) return;

  // 4. pose blend shapes with pose_feature = vec(R_1..J-1 - I), row-major.
  if (has_posedirs(model)) {
    Eigen::VectorXd pf(model.num_pose_features());
    for (int k = 1; k < nj; ++k)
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
    const double* wi = model.weights.data() + static_cast<size_t>(i) * nj;
    for (int k = 0; k < nj; ++k) {
      if (wi[k] == 0.0) continue;  // exact: a zero weight adds exactly nothing
      TR += wi[k] * Q[k];
      Tt += wi[k] * at[k];
    }
    const Vec3 v = TR * v_shaped.row(i).transpose() + Tt + t;
    for (int c = 0; c < 3; ++c) vertices_out[3 * i + c] = v[c];
  }
}

}  // namespace mvfit
