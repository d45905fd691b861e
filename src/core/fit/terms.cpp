#include "core/fit/terms.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>

namespace mvfit::fit {

void Residuals::reset(int max_rows, int n, bool with_jac) {
  if (r.size() < max_rows) r.resize(max_rows);
  if (with_jac && (jac.rows() < max_rows || jac.cols() != n)) jac.resize(max_rows, n);
  rows = 0;
  curvature = 0.0;
}

namespace {

// Typical distance (m) from a rotating joint to the keypoints it moves.
constexpr double kLeverArm = 0.5;

// Jacobian rows [row, row+3) := s * M * d(keypoint k)/dx.
void put_keypoint_jac(const KeypointEval& kp, int k, const Eigen::Matrix3d& m,
                      const StageVars& vars, int row, Residuals& out, double sign) {
  auto rows = out.jac.middleRows(row, 3);
  rows.middleCols(vars.pose, kp.d_pose.cols()).noalias() += sign * m * kp.d_pose.middleRows(3 * k, 3);
  if (vars.betas >= 0 && vars.num_betas > 0)
    rows.middleCols(vars.betas, vars.num_betas).noalias() +=
        sign * m * kp.d_betas.middleRows(3 * k, 3).leftCols(vars.num_betas);
}

}  // namespace

double add_bone_residuals(const KeypointEval& kp, const std::vector<Bone>& bones, double lambda,
                          const StageVars& vars, bool with_jac, Residuals& out) {
  double e = 0.0;
  for (const Bone& b : bones) {
    const double s = std::sqrt(lambda * b.weight);
    const Eigen::Vector3d d = (kp.points.row(b.b) - kp.points.row(b.a)).transpose();
    const double len = std::max(d.norm(), 1e-9);  // bones have length; guard anyway
    const Eigen::Vector3d phi = d / len;
    const int row = out.rows;
    out.r.segment<3>(row) = s * (phi - b.target_dir);
    e += out.r.segment<3>(row).squaredNorm();
    out.curvature += out.r.segment<3>(row).norm() * s;  // |d2 phi / d angle2| = 1
    if (with_jac) {
      out.jac.middleRows(row, 3).setZero();
      // d phi / d d = (I - phi phi^T) / |d|; d depends on K_b - K_a.
      const Eigen::Matrix3d m = s * (Eigen::Matrix3d::Identity() - phi * phi.transpose()) / len;
      put_keypoint_jac(kp, b.b, m, vars, row, out, 1.0);
      put_keypoint_jac(kp, b.a, m, vars, row, out, -1.0);
    }
    out.rows += 3;
  }
  return e;
}

double add_keypoint_residuals(const KeypointEval& kp, const MatX3& target,
                              const std::vector<double>& conf, double lambda,
                              const StageVars& vars, bool with_jac, Residuals& out,
                              double sigma_mm) {
  double e = 0.0;
  const double s2 = sigma_mm > 0.0 ? sigma_mm * sigma_mm : 0.0;
  for (int k = 0; k < static_cast<int>(conf.size()); ++k) {
    if (!(conf[k] > 0.0)) continue;
    // kp.points already include gamma (ModelKeypoints adds trans).
    const Eigen::Vector3d d = kMetresToMm * (kp.points.row(k) - target.row(k)).transpose();
    const double sq = d.squaredNorm(), s = keypoint_scale(lambda, conf[k], sq, s2);
    // Cauchy: energy w rho(|d|^2), residual sqrt(w rho') d
    e += s2 > 0.0 ? lambda * conf[k] * s2 * std::log1p(sq / s2) : lambda * conf[k] * sq;
    const int row = out.rows;
    out.r.segment<3>(row) = (s / kMetresToMm) * d;
    out.curvature += out.r.segment<3>(row).norm() * s * kLeverArm;
    if (with_jac) {  // s * dK/dx: no 3 x 3 product needed
      auto rows = out.jac.middleRows(row, 3);
      rows.setZero();
      rows.middleCols(vars.pose, kp.d_pose.cols()) = s * kp.d_pose.middleRows(3 * k, 3);
      if (vars.betas >= 0 && vars.num_betas > 0)
        rows.middleCols(vars.betas, vars.num_betas) =
            s * kp.d_betas.middleRows(3 * k, 3).leftCols(vars.num_betas);
      if (vars.trans >= 0) rows.block<3, 3>(0, vars.trans) = s * Eigen::Matrix3d::Identity();
    }
    out.rows += 3;
  }
  return e;
}

double add_reprojection_residuals(const KeypointEval& kp, const Observations2D& o, double lambda,
                                  double sigma_px, const StageVars& vars, bool with_jac,
                                  Residuals& out) {
  double e = 0.0;
  const int nk = o.num_keypoints;
  const double s2 = sigma_px > 0.0 ? sigma_px * sigma_px : 0.0;
  for (int k = 0; k < nk; ++k) {
    Eigen::Matrix3d m_sum = Eigen::Matrix3d::Zero();  // sum_v m_v^T m_v
    Eigen::Vector3d b = Eigen::Vector3d::Zero();      // sum_v m_v^T r_v
    bool any = false;
    for (int v = 0; v < o.num_views(); ++v) {
      const double* x = &o.obs[(static_cast<size_t>(v) * nk + k) * 3];
      if (!(x[2] > 0.0)) continue;
      const Camera& cam = *o.cameras[static_cast<size_t>(v)];
      Eigen::Vector2d px;
      Mat23 jp;
      if (!cam.project(kp.points.row(k).transpose(), &px, with_jac ? &jp : nullptr)) continue;
      const Eigen::Vector2d d(px.x() - x[0], px.y() - x[1]);
      const double sq = d.squaredNorm();
      // rho and rho' of the Cauchy loss (identity without a scale).
      const double rho = s2 > 0.0 ? s2 * std::log1p(sq / s2) : sq;
      const double drho = s2 > 0.0 ? 1.0 / (1.0 + sq / s2) : 1.0;
      const double w = lambda * x[2];
      e += w * rho;
      if (!with_jac) continue;
      const double s = std::sqrt(w * drho);
      const Mat23 m = s * jp;
      m_sum.noalias() += m.transpose() * m;
      b.noalias() += m.transpose() * (s * d);
      any = true;
    }
    if (!any) continue;
    // sqrt(M) = diag(sqrt(l)) V^T; the residual rho_i = (V^T b)_i / sqrt(l_i),
    // so that sqrt(M)^T rho = b. A direction no view sees (l ~ 0: one view)
    // has b ~ 0 along it and gets a zero row.
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(m_sum);
    const Eigen::Vector3d l = es.eigenvalues().cwiseMax(0.0);
    const double floor = 1e-12 * std::max(l.maxCoeff(), 1e-300);
    Eigen::Matrix3d a = es.eigenvectors().transpose();  // rows: V_i^T
    const Eigen::Vector3d vb = a * b;
    const int row = out.rows;
    for (int i = 0; i < 3; ++i) {
      const bool seen = l[i] > floor;
      const double sl = seen ? std::sqrt(l[i]) : 0.0;
      out.r[row + i] = seen ? vb[i] / sl : 0.0;
      a.row(i) *= sl;
    }
    auto rows = out.jac.middleRows(row, 3);
    rows.setZero();
    rows.middleCols(vars.pose, kp.d_pose.cols()).noalias() = a * kp.d_pose.middleRows(3 * k, 3);
    if (vars.betas >= 0 && vars.num_betas > 0)
      rows.middleCols(vars.betas, vars.num_betas).noalias() =
          a * kp.d_betas.middleRows(3 * k, 3).leftCols(vars.num_betas);
    if (vars.trans >= 0) rows.middleCols(vars.trans, 3) = a;
    out.rows += 3;
  }
  return e;
}

double add_shape_residuals(const double* betas, double lambda, const StageVars& vars,
                           bool with_jac, Residuals& out, int first) {
  if (vars.betas < 0 || vars.num_betas <= first || lambda <= 0.0) return 0.0;
  const double s = std::sqrt(lambda);
  const int row = out.rows, nb = vars.num_betas - first;
  for (int i = 0; i < nb; ++i) out.r[row + i] = s * betas[first + i];
  if (with_jac) {
    out.jac.middleRows(row, nb).setZero();
    for (int i = 0; i < nb; ++i) out.jac(row + i, vars.betas + first + i) = s;
  }
  out.rows += nb;
  return out.r.segment(row, nb).squaredNorm();
}

double add_temporal_residuals(const double* pose, const double* pose_prev, int num_pose,
                              const double* trans, const double* trans_prev, double lambda_pose,
                              double lambda_trans, const StageVars& vars, bool with_jac,
                              Residuals& out) {
  double e = 0.0;
  if (lambda_pose > 0.0 && pose_prev) {
    const double s = std::sqrt(lambda_pose);
    const int row = out.rows;
    for (int i = 0; i < num_pose; ++i) out.r[row + i] = s * (pose[i] - pose_prev[i]);
    if (with_jac) {
      out.jac.middleRows(row, num_pose).setZero();
      for (int i = 0; i < num_pose; ++i) out.jac(row + i, vars.pose + i) = s;
    }
    out.rows += num_pose;
    e += out.r.segment(row, num_pose).squaredNorm();
  }
  if (lambda_trans > 0.0 && trans_prev && vars.trans >= 0) {
    const double s = std::sqrt(lambda_trans) * kMetresToMm;
    const int row = out.rows;
    for (int i = 0; i < 3; ++i) out.r[row + i] = s * (trans[i] - trans_prev[i]);
    if (with_jac) {
      out.jac.middleRows(row, 3).setZero();
      for (int i = 0; i < 3; ++i) out.jac(row + i, vars.trans + i) = s;
    }
    out.rows += 3;
    e += out.r.segment(row, 3).squaredNorm();
  }
  return e;
}

}  // namespace mvfit::fit
