#include "core/fit/fitter.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>

#include "core/common/error.hpp"
#include "core/fit/face_stage.hpp"
#include "core/fit/hand_stage.hpp"
#include "core/fit/init.hpp"
#include "core/fit/ipopt_stage.hpp"
#include "core/fit/lm_presolve.hpp"
#include "core/fit/model_keypoints.hpp"
#include "core/fit/model_prior.hpp"
#include "core/fit/rotation.hpp"
#include "core/fit/stage_energy.hpp"

namespace mvfit::fit {

// Per-layout workspaces and the Ipopt applications (one per problem structure,
// so every later solve can ReOptimizeTNLP).
struct Fitter::Solvers {
  ModelKeypoints kp;
  StageEnergy energy;
  std::unique_ptr<IpoptStage> stage1, stage2_free, stage2_fixed;
  HandStage hands;
  FaceStage face;
  Solvers(const Model& m, const FitLayout& l, int nb, int ne)
      : kp(m, l, nb), energy(kp), hands(m, l, nb), face(m, l, nb, ne) {}
};

Fitter::Fitter(const Model& model, const FitOptions& options) : model_(model) {
  set_options(options);
  set_pose_prior(nullptr);
  limits_ = joint_limits_for(model_);
  solvers_ = std::make_unique<Solvers>(model_, joints_layout(model_), num_betas(), options_.num_expression);
  reset();
}

Fitter::~Fitter() = default;

int Fitter::num_betas() const { return std::min(options_.num_betas, model_.num_betas()); }

void Fitter::set_options(const FitOptions& options) {
  const std::string why = options.check();
  if (!why.empty()) fail(Errc::inval, "fit options: " + why);
  const bool nb_changed = solvers_ && (std::min(options.num_betas, model_.num_betas()) != num_betas() ||
                                       options.num_expression != options_.num_expression);
  options_ = options;
  if (!solvers_) return;
  if (nb_changed) {
    const FitLayout layout = solvers_->kp.layout();
    solvers_ = std::make_unique<Solvers>(model_, layout, num_betas(), options_.num_expression);
    reset();
  } else {  // Ipopt options are fixed at creation: rebuild the applications lazily
    solvers_->stage1.reset();
    solvers_->stage2_free.reset();
    solvers_->stage2_fixed.reset();
    solvers_->hands.reset_solver();
    solvers_->face.reset_solver();
  }
}

void Fitter::set_layout(const FitLayout& layout) {
  solvers_ = std::make_unique<Solvers>(model_, layout, num_betas(), options_.num_expression);
  reset();
}

const FitLayout& Fitter::layout() const { return solvers_->kp.layout(); }

void Fitter::set_pose_prior(std::shared_ptr<const PosePrior> prior) {
  std::shared_ptr<const PosePrior> body = prior ? std::move(prior) : learned_pose_prior();
  model_prior_ = prior_for_model(model_, body);  // throws before anything changes
  prior_ = std::move(body);
}

void Fitter::set_joint_limits(const JointLimits& limits) {
  if (limits.size() == model_.num_pose_params() && limits.upper.size() == limits.lower.size())
    limits_ = limits;
  else if (limits.size() == 3 * kSmplJoints && limits.upper.size() == limits.lower.size())
    limits_ = joint_limits_for(model_, limits);
  else
    fail(Errc::shape, "joint limits: " + std::to_string(limits.size()) + " values, the model has " +
                          std::to_string(model_.num_pose_params()) + " pose values");
}

void Fitter::reset() {
  has_prev_ = false;
  const size_t nb = static_cast<size_t>(num_betas());
  prev_betas_.assign(nb, 0.0);
  prev_pose_.assign(static_cast<size_t>(model_.num_pose_params()), 0.0);
  prev_expression_.clear();
  std::memset(prev_trans_, 0, sizeof prev_trans_);
  beta_sum_.assign(nb, 0.0);
  beta_count_ = 0;
  shape_fixed_ = false;
  fixed_betas_.assign(nb, 0.0);
}

namespace {

void fill_pose_bounds(const JointLimits& lim, std::vector<double>& lo, std::vector<double>& hi) {
  for (int i = 0; i < lim.size(); ++i) {
    lo[i] = lim.lower[i];
    hi[i] = lim.upper[i];
  }
}

}  // namespace

FitResult Fitter::fit(const MatX3& target_in, const std::vector<double>& conf_in,
                      const Observations2D* obs2d) {
  const auto t0 = std::chrono::steady_clock::now();
  const bool warm = options_.warm_start && has_prev_;
  FitResult res = fit_once(target_in, conf_in, warm, obs2d);
  // A warm start can be caught in a wrong basin after a fast motion or a bad
  // frame: when the warm fit is poor, or a joint had to be brought back from
  // beyond pi (an aliased minimum, pose_wrap.hpp), fit cold as well and keep the better.
  if (warm && options_.warm_restart_mpjpe > 0.0 &&
      (!res.ok() || res.mpjpe > options_.warm_restart_mpjpe || res.stage[0].rewrapped ||
       res.stage[1].rewrapped)) {
    FitResult cold = fit_once(target_in, conf_in, false, obs2d);
    if (cold.ok() && (!res.ok() || cold.mpjpe < res.mpjpe)) {
      cold.restarted = true;
      res = std::move(cold);
    }
  }
  // Sequence state.
  if (res.ok()) {
    const int nb = num_betas();
    has_prev_ = true;
    prev_betas_ = res.betas;
    prev_pose_ = res.pose;
    prev_expression_ = res.expression;
    std::memcpy(prev_trans_, res.trans, sizeof prev_trans_);
    if (options_.shape_frames > 0 && !shape_fixed_) {
      for (int i = 0; i < nb; ++i) beta_sum_[i] += res.betas[i];
      if (++beta_count_ >= options_.shape_frames) {
        for (int i = 0; i < nb; ++i) fixed_betas_[i] = beta_sum_[i] / beta_count_;
        shape_fixed_ = true;
      }
    }
  }
  res.total_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

FitResult Fitter::fit_once(const MatX3& target_in, const std::vector<double>& conf_in, bool warm,
                           const Observations2D* obs2d) {
  ModelKeypoints& kp = solvers_->kp;
  const FitLayout& layout = kp.layout();
  const int nk = layout.size();
  const int nb = num_betas();
  if (target_in.rows() != nk || static_cast<int>(conf_in.size()) != nk)
    fail(Errc::shape, "fit: expected " + std::to_string(nk) + " keypoints (the layout's size), got " +
                          std::to_string(target_in.rows()));

  // Inputs: missing = conf <= 0 or unattached; NaN in a present keypoint is an error.
  FitResult res;
  res.target = target_in;
  res.target_conf.assign(static_cast<size_t>(nk), 0.0);
  int present = 0;  // body keypoints (the body stages need >= 3)
  // With a face stage the face keypoints are its alone, as the hands are the hand stage's.
  const bool face_stage = options_.fit_face && solvers_->face.active();
  auto body_stage_point = [&](const FitKeypoint& fk) { return !fk.hand() && !(face_stage && fk.part == 3); };
  for (int k = 0; k < nk; ++k) {
    const double c = conf_in[k];
    if (std::isnan(c) || std::isinf(c))
      fail(Errc::nonfinite, "fit: confidence of keypoint " + std::to_string(k) + " is not finite");
    if (!(c > 0.0) || !layout.keypoints[k].attached()) continue;
    if (!target_in.row(k).allFinite())
      fail(Errc::nonfinite, "fit: keypoint " + std::to_string(k) + " ('" + layout.keypoints[k].name +
                                "') has a NaN or Inf coordinate");
    const double w = (options_.use_confidence ? c : 1.0) * layout.keypoints[k].weight;
    if (!(w > 0.0)) continue;  // a layout weight of 0 switches the keypoint off
    res.target_conf[k] = w;
    present += body_stage_point(layout.keypoints[k]);
  }
  if (present < 3)
    fail(Errc::nodata, "fit: only " + std::to_string(present) +
                           " body keypoints are present and attached to the model (need >= 3)");
  const MatX3& target = res.target;
  // The body stages fit the body keypoints, the hand and face stages theirs.
  std::vector<double> conf = res.target_conf;
  for (int k = 0; k < nk; ++k)
    if (!body_stage_point(layout.keypoints[k])) conf[k] = 0.0;
  // The reprojection term's observations, weighted like the 3D keypoints (layout
  // weight x confidence, or x 1 without confidence weighting); unattached or
  // switched-off keypoints have none.
  Observations2D obs;
  const bool use_2d = obs2d && options_.stage2.reprojection > 0.0;
  if (use_2d) {
    if (obs2d->num_keypoints != nk || obs2d->obs.size() != static_cast<size_t>(3 * nk * obs2d->num_views()))
      fail(Errc::shape, "fit: the 2D observations do not match the layout's " + std::to_string(nk) + " keypoints");
    obs = *obs2d;
    for (int v = 0; v < obs.num_views(); ++v)
      for (int k = 0; k < nk; ++k) {
        double& w = obs.obs[(static_cast<size_t>(v) * nk + k) * 3 + 2];
        const FitKeypoint& fk = layout.keypoints[k];
        const bool finite = std::isfinite(obs.obs[(static_cast<size_t>(v) * nk + k) * 3]) &&
                            std::isfinite(obs.obs[(static_cast<size_t>(v) * nk + k) * 3 + 1]);
        w = (w > 0.0 && std::isfinite(w) && finite && fk.attached() && body_stage_point(fk))
                ? (options_.use_confidence ? w : 1.0) * fk.weight
                : 0.0;
      }
  }

  res.warm = warm;
  res.shape_fixed = shape_fixed_;
  const JointLimits& lim = limits();

  // Starting point.
  const int np = model_.num_pose_params();
  std::vector<double> betas(static_cast<size_t>(nb), 0.0);
  std::vector<double> pose_v(static_cast<size_t>(np), 0.0);
  double* pose = pose_v.data();
  double trans[3];
  if (shape_fixed_) betas = fixed_betas_;
  if (warm) {
    pose_v = prev_pose_;
    std::memcpy(trans, prev_trans_, sizeof trans);
    if (!shape_fixed_) betas = prev_betas_;
  } else {
    a_pose(model_, pose);
    const TorsoAlignment a = align_torso(kp, betas.data(), pose, target, conf);
    std::memcpy(pose, a.global_orient, 3 * sizeof(double));
    std::memcpy(trans, a.trans, sizeof trans);
  }

  StageEnergy& energy = solvers_->energy;
  // Ipopt's acceptable test, which the pre-solve's point may pass already
  // (solve_stage): only while Ipopt would stop there too.
  const bool certify = options_.presolve_certify && options_.acceptable_iter > 0 &&
                       options_.presolve_tol <= options_.acceptable_obj_change;
  const double certify_tol = certify ? options_.acceptable_tol : 0.0;
  StageSetup common;
  common.prior = model_prior_.get();
  common.gn_damping = options_.gn_damping;
  if (warm) {
    common.prev_pose = prev_pose_.data();
    common.prev_trans = prev_trans_;
    common.temporal_pose = options_.temporal_pose;
    common.temporal_trans = options_.temporal_trans;
  }

  // Stage 1: bone orientations, pose only (shape at the mean or the held shape).
  std::vector<Bone> bones;
  for (const auto& e : layout.edges) {
    if (!(conf[e.first] > 0.0) || !(conf[e.second] > 0.0)) continue;
    const Eigen::Vector3d d = (target.row(e.second) - target.row(e.first)).transpose();
    if (!(d.norm() > 1e-6)) continue;  // coincident ends carry no direction
    Bone b;
    b.a = e.first;
    b.b = e.second;
    b.target_dir = d.normalized();
    b.weight = std::sqrt(conf[e.first] * conf[e.second]);
    bones.push_back(b);
  }
  if (options_.use_boc && (!warm || options_.boc_when_warm) && !bones.empty()) {
    StageSetup s = common;
    s.kind = StageKind::bones;
    s.vars = StageVars{np, 0, -1, -1, 0};
    s.weights = options_.stage1;
    s.bones = &bones;
    s.fixed_betas = betas.data();
    s.fixed_trans = trans;
    s.prev_trans = nullptr;
    energy.setup(s);
    if (!solvers_->stage1)
      solvers_->stage1 =
          std::make_unique<IpoptStage>(energy, options_, options_.max_iter_stage1, kBoneStageScale);
    StageSolveInput in;
    in.x0.assign(pose, pose + np);
    in.lower.resize(np);
    in.upper.resize(np);
    fill_pose_bounds(lim, in.lower, in.upper);
    std::vector<double> x;
    res.stage[0] = solve_stage_principal(*solvers_->stage1, energy, in, lim, options_.presolve_iter,
                                         options_.presolve_tol, certify_tol, x);
    if (!res.stage[0].usable()) {
      res.failure = "stage 1 (bone orientations): Ipopt returned " + res.stage[0].status_name;
    } else {
      std::copy(x.begin(), x.begin() + np, pose);
      best_translation(kp, betas.data(), pose, target, conf, trans);
    }
  }

  // Stage 2: shape (unless held), pose and translation against the keypoints.
  if (res.failure.empty()) {
    StageSetup s = common;
    s.kind = StageKind::keypoints;
    const bool free_shape = !shape_fixed_ && nb > 0;
    s.vars = free_shape ? StageVars{np + nb + 3, 0, np, np + nb, nb} : StageVars{np + 3, 0, -1, np, 0};
    s.weights = options_.stage2;
    s.target = &target;
    s.conf = &conf;
    s.fixed_betas = betas.data();
    if (use_2d) {
      s.obs2d = &obs;
      s.reprojection_sigma_px = options_.reprojection_sigma_px;
    }
    energy.setup(s);
    std::unique_ptr<IpoptStage>& solver = free_shape ? solvers_->stage2_free : solvers_->stage2_fixed;
    if (!solver)
      solver = std::make_unique<IpoptStage>(energy, options_, options_.max_iter_stage2, kKeypointStageScale);
    const int n = s.vars.n;
    StageSolveInput in;
    in.x0.assign(static_cast<size_t>(n), 0.0);
    in.lower.assign(static_cast<size_t>(n), -1e20);
    in.upper.assign(static_cast<size_t>(n), 1e20);
    std::copy(pose, pose + np, in.x0.begin());
    fill_pose_bounds(lim, in.lower, in.upper);
    if (free_shape)
      for (int i = 0; i < nb; ++i) {
        in.x0[np + i] = std::clamp(betas[i], -options_.shape_bound, options_.shape_bound);
        in.lower[np + i] = -options_.shape_bound;
        in.upper[np + i] = options_.shape_bound;
      }
    std::copy(trans, trans + 3, in.x0.begin() + s.vars.trans);
    in.warm_multipliers = warm && options_.warm_multipliers;
    // Pre-solve only from a good start (stage 1's pose or the previous frame):
    // from the bare initialization plain descent can settle in a worse minimum
    // than Ipopt's barrier path (bench_fit: 6.2 vs 5.3 mm without BOC).
    const bool good_start = warm || res.stage[0].ran;
    std::vector<double> x;
    res.stage[1] = solve_stage_principal(*solver, energy, in, lim, good_start ? options_.presolve_iter : 0,
                                         options_.presolve_tol, certify_tol, x);
    if (!res.stage[1].usable()) {
      res.failure = "stage 2 (shape, pose, translation): Ipopt returned " + res.stage[1].status_name;
    } else {
      energy.unpack(x.data(), betas.data(), pose, trans);
    }
  }

  // Hand stage: fingers and wrists against the hand keypoints, the rest held.
  if (res.failure.empty() && solvers_->hands.active()) {
    res.hand_stage = solvers_->hands.run(common, options_, lim, target, res.target_conf, betas.data(), trans, warm, pose);
    if (res.hand_stage.ran && !res.hand_stage.usable())
      res.failure = "hand stage (fingers, wrists): Ipopt returned " + res.hand_stage.status_name;
  }

  // Face stage: jaw (eyes) and expression against the face keypoints, the rest held.
  std::vector<double> expression(static_cast<size_t>(solvers_->face.num_expression()), 0.0);
  if (warm && prev_expression_.size() == expression.size()) expression = prev_expression_;
  if (res.failure.empty() && face_stage) {
    res.face_stage = solvers_->face.run(common, options_, lim, target, res.target_conf, betas.data(), trans, warm,
                                        pose, expression.data());
    if (res.face_stage.ran && !res.face_stage.usable())
      res.failure = "face stage (jaw, expression): Ipopt returned " + res.face_stage.status_name;
  }
  if (!res.face_stage.ran) std::fill(expression.begin(), expression.end(), 0.0);

  // Results (always inside the limits: Ipopt's bound relaxation is clamped away).
  clamp_to_limits(lim, pose);
  {  // global orientation with angle <= pi, so warm starts never near the 2 pi singularity
    const Eigen::Vector3d g = rotation_log(rodrigues(Eigen::Vector3d(pose[0], pose[1], pose[2])));
    for (int c = 0; c < 3; ++c) pose[c] = g[c];
  }
  for (double& b : betas) b = std::clamp(b, -options_.shape_bound, options_.shape_bound);
  res.betas = betas;
  for (double& e : expression) e = std::clamp(e, -options_.shape_bound, options_.shape_bound);
  res.pose = pose_v;
  res.expression = expression;
  std::memcpy(res.trans, trans, sizeof trans);
  KeypointEval ev = kp.make_eval();
  kp.evaluate(betas.data(), pose, trans, false, ev);
  if (res.face_stage.ran) solvers_->face.evaluate(betas.data(), pose, trans, expression.data(), ev.points);
  res.keypoints = reported_keypoints(layout, ev.points);
  part_errors(layout, ev.points, target, res.target_conf, res.part_error, res.part_used);
  double sum = 0.0;
  for (int k = 0; k < nk; ++k)
    if (res.target_conf[k] > 0.0) {
      sum += (ev.points.row(k) - target.row(k)).norm();
      ++res.keypoints_used;
    }
  res.mpjpe = sum / res.keypoints_used;

  return res;
}

}  // namespace mvfit::fit
