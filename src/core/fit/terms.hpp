// The least-squares terms of both stages as residual blocks r (with Jacobian
// rows dr/dx over the stage variables), so energy = |r|^2, gradient = 2 J^T r
// and the Gauss-Newton Hessian = 2 J^T J. Units: metres inside, residuals
// scaled so the paper's millimetre weights keep their meaning (docs/fitting.md).
#pragma once

#include <cmath>
#include <vector>

#include <Eigen/Core>

#include "core/camera/camera.hpp"
#include "core/fit/model_keypoints.hpp"

namespace mvfit::fit {

constexpr double kMetresToMm = 1000.0;

// Where each parameter block sits in the stage's variable vector x
// (-1: held constant for this stage).
struct StageVars {
  int n = 72;       // the stage's variable count (3J pose values, then betas/trans as used)
  int pose = 0;
  int betas = -1;
  int trans = -1;
  int num_betas = 0;
};

// A bone of stage 1: layout keypoints (parent a, child b), the triangulated unit
// direction and its weight w_b.
struct Bone {
  int a = 0, b = 0;
  Eigen::Vector3d target_dir = Eigen::Vector3d::Zero();
  double weight = 1.0;
};

// Growing residual storage (rows reserved by the caller).
struct Residuals {
  Eigen::VectorXd r;
  MatX jac;     // rows x n
  int rows = 0;
  // Bound on the curvature the Gauss-Newton model leaves out (sum |r| |d2r|),
  // per unit of rotation: see StageEnergy::hessian.
  double curvature = 0.0;
  void reset(int max_rows, int n, bool with_jac);
};

// lambda * sum_b w_b |Phi(model, b) - target_b|^2. Returns the term's energy.
double add_bone_residuals(const KeypointEval& kp, const std::vector<Bone>& bones, double lambda,
                          const StageVars& vars, bool with_jac, Residuals& out);

// lambda * sum_k c_k rho(|1000 (K_k + gamma - target_k)|^2) (millimetres
// squared), rho the Cauchy loss of scale sigma_mm as for the reprojection term
// below (sigma_mm <= 0: plain squares, the paper's Eq. 4).
double add_keypoint_residuals(const KeypointEval& kp, const MatX3& target,
                              const std::vector<double>& conf, double lambda,
                              const StageVars& vars, bool with_jac, Residuals& out,
                              double sigma_mm = 0.0);

// add_keypoint_residuals' scale s of one keypoint: its rows are (s / 1000) d
// and s dK/dx (d the error in mm, sq_mm = |d|^2, s2 = sigma_mm^2 or 0).
inline double keypoint_scale(double lambda, double conf, double sq_mm, double s2) {
  double s = std::sqrt(lambda * conf) * kMetresToMm;
  if (s2 > 0.0) s /= std::sqrt(1.0 + sq_mm / s2);
  return s;
}

// 2D observations of the layout's keypoints through calibrated cameras, for the
// reprojection term: obs is [view][keypoint][u, v, weight] (pixels); a weight
// <= 0 marks an absent observation. Cameras are borrowed.
struct Observations2D {
  std::vector<const Camera*> cameras;
  std::vector<double> obs;
  int num_keypoints = 0;
  int num_views() const { return static_cast<int>(cameras.size()); }
};

// lambda * sum_{v,k} w_vk rho(|pi_v(K_k + gamma) - x_vk|^2) in pixels^2, with
// pi_v the camera's projection (lens distortion included) and rho the Cauchy
// loss of scale sigma_px: rho(s) = sigma^2 log(1 + s / sigma^2), ~s for errors
// well below sigma, growing only logarithmically beyond (a confident detection
// on the wrong limb must not drag the body). sigma_px <= 0: plain squares.
// Residuals are scaled by sqrt(rho'(s)) (iteratively reweighted least squares):
// the gradient is exact, the Gauss-Newton Hessian drops rho''. A point behind
// a camera contributes nothing. Returns the term's energy.
// The rows are not one pair per view: every view's residual of keypoint k
// depends on the model only through the 3D point K_k, so its gradient and
// Gauss-Newton Hessian are J_k^T b_k and J_k^T M_k J_k (J_k the point's 3 x n
// Jacobian, M_k = sum_v m_v^T m_v and b_k = sum_v m_v^T r_v over the views' 2 x 3
// scaled projection Jacobians m_v and residuals r_v), which three rows
// (sqrt(M_k) J_k and the matching residual) carry exactly: 3 rows per keypoint
// instead of 2 per view, the Hessian's products ~2.7x fewer at 4 views. Rows
// are emitted only with the Jacobian; the value is the returned energy.
double add_reprojection_residuals(const KeypointEval& kp, const Observations2D& obs, double lambda,
                                  double sigma_px, const StageVars& vars, bool with_jac,
                                  Residuals& out);

// lambda * |beta[first:]|^2 over the stage's coefficients from `first` on (the
// face stage: the expression after the held shape).
double add_shape_residuals(const double* betas, double lambda, const StageVars& vars,
                           bool with_jac, Residuals& out, int first = 0);

// lambda_p |theta - theta_prev|^2 + lambda_t |1000 (gamma - gamma_prev)|^2
// (theta: num_pose = 3J values).
double add_temporal_residuals(const double* pose, const double* pose_prev, int num_pose,
                              const double* trans, const double* trans_prev, double lambda_pose,
                              double lambda_trans, const StageVars& vars, bool with_jac,
                              Residuals& out);

}  // namespace mvfit::fit
