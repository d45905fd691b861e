// Posed joints and landmark vertices with analytic Jacobians (design.md section 2).
//
// Cost is independent of the vertex count: joints use the precomputed
// j_template / j_shapedirs, and each requested vertex is shaped, pose-corrected
// and skinned on its own. A Kinematics object is a per-thread workspace over an
// immutable Model (which must outlive it); it allocates in its constructor and
// never in evaluate(). A copy has its own workspace (deep copy), so copies may be
// handed to other threads.
#pragma once

#include <memory>
#include <vector>

#include "core/model/model.hpp"

namespace mvfit {

struct PoseEval {
  MatX3 joints;          // J x 3, posed joints + trans
  MatX3 points;          // P x 3, requested vertices posed + trans
  // Jacobians (filled when requested). Row 3*k+c is coordinate c of joint/point k.
  // d/d trans is the identity for every joint and point, so it is not stored.
  MatX d_joints_d_pose;   // 3J x 3J (columns: pose parameter index, 3 per joint)
  MatX d_joints_d_betas;  // 3J x num_coefficients() (betas, then expression)
  MatX d_points_d_pose;   // 3P x 3J
  MatX d_points_d_betas;  // 3P x num_coefficients()
  // Posed world rotation Q_k of each joint's frame (always filled) and, with the
  // Jacobians, W_k = Q_k Jr(theta_k): column i is the world angular velocity of
  // joint k's frame (and of everything below it) per unit of theta_k,i. Points
  // rigidly attached to a joint frame (layout offsets) derive from these.
  std::vector<Eigen::Matrix3d> rotations;  // J
  std::vector<Eigen::Matrix3d> angular;    // J
};

class Kinematics {
 public:
  // vertex_ids: mesh vertices to evaluate besides the joints (landmarks).
  // num_betas: how many shape coefficients are used (<= model.num_betas()).
  // num_expression: how many expression coefficients follow them (<=
  // model.num_expression()): evaluate()'s betas then holds num_betas shape and
  // num_expression expression values, and the d_*_d_betas Jacobians have a
  // column per value (smplx concatenates them the same way: lbs() sees
  // shape_components = [betas, expression]).
  Kinematics(const Model& model, std::vector<int> vertex_ids, int num_betas, int num_expression = 0);
  Kinematics(const Kinematics& other);  // deep copy of the workspace
  Kinematics(Kinematics&&) noexcept = default;
  Kinematics& operator=(const Kinematics&) = delete;  // bound to one model
  Kinematics& operator=(Kinematics&&) = delete;

  // betas: num_betas values (may be null when num_betas == 0); pose: 3J
  // axis-angle values (joint 0 = global orientation); trans: 3 values. Fills
  // out; pass one from make_eval() (a PoseEval of other sizes is resized, which
  // allocates once). Never allocates otherwise and never throws; inputs are not
  // checked (non-finite in gives non-finite out). Jacobians are exact (see so3.hpp)
  // and are only written when with_jacobians is true. d_joints_d_pose's
  // structural zeros (a joint does not move with a non-ancestor) are written on
  // the first call with a buffer only: callers must not write into out.
  // Throws from the constructor: Errc::inval for a vertex id out of range, a
  // num_betas outside [0, model.num_betas()] or a model not finalized.
  void evaluate(const double* betas, const double* pose, const double* trans,
                bool with_jacobians, PoseEval& out);

  // Held mode, for fits that move a few joints with everything else held (the
  // hand stage: fingers and wrists). hold() evaluates the whole chain once at
  // (betas, pose) and keeps it; evaluate_held() then re-evaluates only what the
  // free joints' rotations move: their subtrees' joints and the points skinned
  // below them or blended by them, the pose Jacobians over the free joints'
  // values only. The same values as evaluate() at the same pose (to rounding).
  // free_joints: ascending, distinct, in [0, J) (Errc::inval otherwise); may be
  // called again to change the held values. evaluate() stays usable meanwhile.
  void hold(const double* betas, const double* pose, const std::vector<int>& free_joints);
  // pose: 3J values, of which the free joints' are read (the others are the
  // held ones). out (from make_held_eval(), or resized): joints, points,
  // rotations and angular as evaluate()'s; d_*_d_pose have 3F columns, column
  // 3 f + i for value i of free_joints[f]; d_*_d_betas have none (the
  // coefficients are held). The same buffer contract as evaluate(). Before any
  // hold(): throws Errc::inval.
  void evaluate_held(const double* pose, const double* trans, bool with_jacobians, PoseEval& out);
  PoseEval make_held_eval() const;
  const std::vector<int>& held_joints() const;  // hold()'s free_joints

  const Model& model() const { return model_; }
  int num_betas() const { return num_betas_; }
  int num_expression() const { return num_expression_; }
  int num_coefficients() const { return num_betas_ + num_expression_; }  // evaluate()'s betas
  const std::vector<int>& vertex_ids() const { return vertex_ids_; }
  PoseEval make_eval() const;  // a PoseEval sized for this workspace

 private:
  const Model& model_;
  std::vector<int> vertex_ids_;
  int num_betas_;
  int num_expression_ = 0;
  // workspace members are added by the implementation
  struct Work;
  std::shared_ptr<Work> work_;
};

// Full LBS forward exactly as smplx lbs.py: vertices (N x 3) and joints (J x 3),
// both with trans added, row-major. Either output may be null. betas has num_betas
// values (<= model.num_betas(); missing ones are zero); pose has 3J values; null
// betas, pose or trans mean zeros. Throws mvfit::Error: inval (num_betas out of range, model not
// finalized), nonfinite (a NaN/Inf parameter). Rotations use the exact Rodrigues
// map (so3.hpp), which differs from smplx's epsilon-perturbed one by O(1e-8).
// expression: num_expression values (<= model.num_expression()) added with
// exprdirs as smplx does; null / 0: the neutral face.
void forward(const Model& model, const double* betas, int num_betas, const double* pose,
             const double* trans, double* vertices_out, double* joints_out,
             const double* expression = nullptr, int num_expression = 0);

}  // namespace mvfit
