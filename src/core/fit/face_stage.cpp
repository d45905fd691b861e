#include "core/fit/face_stage.hpp"

#include <algorithm>

#include "core/fit/joint_roles.hpp"
#include "core/fit/part_stage.hpp"
#include "core/fit/stage_energy.hpp"

namespace mvfit::fit {

FaceStagePlan plan_face_stage(const Model& model, const FitLayout& layout, int num_expression) {
  FaceStagePlan p;
  const int nj = model.num_joints();
  for (int j = 0; j < nj && j < static_cast<int>(model.joint_names.size()); ++j) {
    const JointKind kind = joint_role(model.joint_names[j]).kind;
    if (kind == JointKind::jaw) p.jaw.push_back(j);
    if (kind == JointKind::eye) p.eyes.push_back(j);
  }
  p.num_expression = std::clamp(num_expression, 0, model.num_expression());
  // Face keypoints that the jaw, the eyes or the expression move: a vertex (the
  // expression moves vertices; the jaw skins them) or a jaw/eye joint.
  bool moves = false;
  for (int i = 0; i < layout.size(); ++i) {
    const FitKeypoint& k = layout.keypoints[i];
    if (k.part != 3 || !k.attached()) continue;
    p.keypoints.push_back(i);
    for (const KeypointSource& s : k.sources)
      moves = moves || s.vertex >= 0 ||
              (s.joint >= 0 && (std::count(p.jaw.begin(), p.jaw.end(), s.joint) ||
                                std::count(p.eyes.begin(), p.eyes.end(), s.joint)));
  }
  p.active = moves && (!p.jaw.empty() || !p.eyes.empty() || p.num_expression > 0);
  return p;
}

FaceStage::FaceStage(const Model& model, const FitLayout& layout, int num_betas, int num_expression)
    : plan_(plan_face_stage(model, layout, num_expression)), num_betas_(num_betas) {
  if (!plan_.active) return;
  FitLayout fl;
  fl.name = layout.name + " (face)";
  for (int k : plan_.keypoints) fl.keypoints.push_back(layout.keypoints[k]);
  kp_ = std::make_unique<ModelKeypoints>(model, fl, num_betas, false, plan_.num_expression);
  energy_ = std::make_unique<StageEnergy>(*kp_);
  part_ = std::make_unique<PartEnergy>(*kp_, *energy_);
  coef_.assign(static_cast<size_t>(num_betas + plan_.num_expression), 0.0);
}

StageReport FaceStage::run(const StageSetup& common, const FitOptions& options, const JointLimits& limits,
                           const MatX3& target, const std::vector<double>& conf, const double* betas,
                           const double* trans, bool warm, double* pose, double* expression) {
  StageReport rep;
  if (!plan_.active) return rep;
  MatX3 face_target;
  std::vector<double> face_conf;
  if (gather_part(plan_.keypoints, target, conf, face_target, face_conf) == 0) return rep;
  const int np = kp_->model().num_pose_params(), nb = num_betas_, ne = plan_.num_expression;
  // x = [pose (3J), betas, expression]: the betas held by equal bounds, the
  // shape term (weight lambda_psi) over the expression only.
  const int n = np + nb + ne;
  StageSetup s = part_setup(common, options, &face_target, &face_conf, trans);
  s.vars = StageVars{n, 0, np, -1, nb + ne};
  s.weights.shape = options.expression_prior;
  s.shape_prior_first = nb;
  s.fixed_betas = nullptr;
  std::vector<bool> free(static_cast<size_t>(np), false);
  for (int j : plan_.jaw)
    for (int c = 0; c < 3; ++c) free[3 * j + c] = true;
  if (options.fit_eyes)
    for (int j : plan_.eyes)
      for (int c = 0; c < 3; ++c) free[3 * j + c] = true;
  StageSolveInput in;
  in.x0.assign(static_cast<size_t>(n), 0.0);
  in.lower.resize(n);
  in.upper.resize(n);
  for (int i = 0; i < np; ++i) {
    in.lower[i] = free[i] ? limits.lower[i] : pose[i];
    in.upper[i] = free[i] ? limits.upper[i] : pose[i];
    in.x0[i] = std::clamp(pose[i], in.lower[i], in.upper[i]);
  }
  for (int i = 0; i < nb; ++i) in.x0[np + i] = in.lower[np + i] = in.upper[np + i] = betas[i];
  for (int i = 0; i < ne; ++i) {
    in.lower[np + nb + i] = -options.shape_bound;
    in.upper[np + nb + i] = options.shape_bound;
    in.x0[np + nb + i] = std::clamp(expression[i], -options.shape_bound, options.shape_bound);
  }
  std::vector<int> free_idx;  // the jaw (eyes) and the expression
  for (int i = 0; i < np; ++i)
    if (free[i]) free_idx.push_back(i);
  for (int i = 0; i < ne; ++i) free_idx.push_back(np + nb + i);
  std::vector<double> x;
  rep = solve_part_stage(*part_, *energy_, ipopt_, options, s, free_idx, in, warm, x);
  if (rep.usable()) {
    std::copy(x.begin(), x.begin() + np, pose);
    std::copy(x.begin() + np + nb, x.begin() + n, expression);
  }
  return rep;
}

void FaceStage::evaluate(const double* betas, const double* pose, const double* trans, const double* expression,
                         MatX3& points) {
  if (!plan_.active) return;
  const int nb = num_betas_;
  std::copy(betas, betas + nb, coef_.begin());
  std::copy(expression, expression + plan_.num_expression, coef_.begin() + nb);
  KeypointEval ev = kp_->make_eval();
  kp_->evaluate(coef_.data(), pose, trans, false, ev);
  for (size_t i = 0; i < plan_.keypoints.size(); ++i) points.row(plan_.keypoints[i]) = ev.points.row(static_cast<int>(i));
}

}  // namespace mvfit::fit
