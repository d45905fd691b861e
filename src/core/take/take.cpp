#include "core/take/take.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include <Eigen/Core>

#include "core/common/error.hpp"
#include "core/take/block_banded_cholesky.hpp"
#include "core/fit/joint_limits.hpp"
#include "core/fit/model_prior.hpp"
#include "core/model/so3.hpp"

namespace mvfit::take {

namespace {

// The axis-angle vector equivalent to r (same rotation) closest to ref: r's
// angle shifted by a multiple of 2 pi. Keeps the global orientation continuous
// over a take, so the smoothness terms never see a wrap.
void unwrap(double* r, const double* ref) {
  const double a = std::sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
  if (!(a > 1e-12)) return;
  double best[3] = {r[0], r[1], r[2]}, bd = 1e300;
  for (int k = -2; k <= 2; ++k) {
    const double s = (a + 2.0 * M_PI * k) / a;
    double d = 0.0, c[3];
    for (int i = 0; i < 3; ++i) {
      c[i] = s * r[i];
      d += (c[i] - ref[i]) * (c[i] - ref[i]);
    }
    if (d < bd) {
      bd = d;
      std::memcpy(best, c, sizeof best);
    }
  }
  std::memcpy(r, best, sizeof best);
}

// Whether the per-frame fit b, `frames` frames after a, moved or turned faster
// than the options' cut speeds (TakeOptions::cut_speed, cut_turn).
bool cut_between(const fit::FitResult& a, const fit::FitResult& b, int frames, const TakeOptions& o) {
  const double dt = frames / o.fps;
  double d2 = 0.0;
  for (int i = 0; i < 3; ++i) d2 += (b.trans[i] - a.trans[i]) * (b.trans[i] - a.trans[i]);
  if (o.cut_speed > 0.0 && std::sqrt(d2) > o.cut_speed * dt) return true;
  if (o.cut_turn <= 0.0) return false;
  using so3::Mat3;
  using so3::Vec3;
  const Mat3 ra = so3::rodrigues(Vec3(a.pose[0], a.pose[1], a.pose[2]));
  const Mat3 rb = so3::rodrigues(Vec3(b.pose[0], b.pose[1], b.pose[2]));
  const double c = std::clamp(((ra.transpose() * rb).trace() - 1.0) / 2.0, -1.0, 1.0);
  return std::acos(c) > o.cut_turn * dt;
}

}  // namespace

Take::Take(std::shared_ptr<const Model> model, const fit::FitLayout& layout,
           std::shared_ptr<const fit::PosePrior> prior, std::vector<Camera> cameras, const TakeOptions& options,
           int num_betas)
    : model_(std::move(model)), layout_(layout), cameras_(std::move(cameras)), options_(options),
      nb_(num_betas) {
  if (!model_ || !prior) fail(Errc::inval, "take: model and prior are required");
  prior_ = fit::prior_for_model(*model_, std::move(prior));
  limits_ = fit::joint_limits_for(*model_);
  const std::string why = options_.check();
  if (!why.empty()) fail(Errc::inval, "take options: " + why);
  make_problem();
}

Take::~Take() = default;

void Take::set_options(const TakeOptions& o) {
  const std::string why = o.check();
  if (!why.empty()) fail(Errc::inval, "take options: " + why);
  options_ = o;
  make_problem();
}

// With reweighting rounds the solver sees plain least squares (the losses
// enter through the weights).
void Take::make_problem() {
  TakeOptions solver = options_;
  if (options_.irls_rounds > 0) solver.keypoint_sigma_mm = solver.reprojection_sigma_px = 0.0;
  problem_ = std::make_unique<TakeProblem>(*model_, layout_, *prior_, solver, nb_);
  kp_ = std::make_unique<fit::ModelKeypoints>(*model_, layout_, nb_, options_.learn_offsets);
  shared_.resize(static_cast<size_t>(kp_->num_betas()), 0.0);  // offsets kept if the groups stay
  if (options_.factor)
    chol_ = options_.factor();
  else
    chol_ = std::make_unique<BlockBandedCholesky>();
}

MatX3 Take::keypoint_offsets() const {
  const int k = layout_.size();
  MatX3 out = MatX3::Constant(k, 3, std::numeric_limits<double>::quiet_NaN());
  for (int i = 0; i < k; ++i) {
    double o[3];
    if (kp_->source_offset(i, shared_.data(), o)) out.row(i) << o[0], o[1], o[2];
  }
  return out;
}

// A keypoint seen in two or more views of the 2D term takes its data from
// there; its triangulated point keeps keypoints_with_2d of its weight.
void Take::balance_terms() {
  if (!(options_.reprojection > 0.0) || options_.keypoints_with_2d == 1.0) return;
  const int k = layout_.size();
  for (TakeFrame& t : work_) {
    if (!t.has_data || t.obs.num_views() == 0) continue;
    for (int i = 0; i < k; ++i) {
      int seen = 0;
      for (int v = 0; v < t.obs.num_views(); ++v) seen += t.obs.obs[(static_cast<size_t>(v) * k + i) * 3 + 2] > 0.0;
      if (seen >= 2) t.conf[static_cast<size_t>(i)] *= options_.keypoints_with_2d;
    }
  }
}

void Take::reweight() {
  const double s3 = options_.keypoint_sigma_mm * options_.keypoint_sigma_mm;
  const double s2 = options_.reprojection_sigma_px * options_.reprojection_sigma_px;
  fit::KeypointEval ev = kp_->make_eval();
  const int k = layout_.size();
  for (TakeFrame& t : work_) {
    if (!t.has_data) continue;
    kp_->evaluate(shared_.data(), t.pose.data(), t.trans, false, ev);
    for (int i = 0; i < k; ++i) {
      double& c = t.conf[static_cast<size_t>(i)];
      if (!(c > 0.0) || !(s3 > 0.0)) continue;
      const double e = 1e3 * (ev.points.row(i) - t.target.row(i)).norm();
      c /= 1.0 + e * e / s3;
    }
    if (!(s2 > 0.0)) continue;
    for (int v = 0; v < t.obs.num_views(); ++v)
      for (int i = 0; i < k; ++i) {
        double* o = &t.obs.obs[(static_cast<size_t>(v) * k + i) * 3];
        if (!(o[2] > 0.0)) continue;
        Eigen::Vector2d px;
        if (!t.obs.cameras[static_cast<size_t>(v)]->project(ev.points.row(i).transpose(), &px)) continue;
        const double e2 = (px - Eigen::Vector2d(o[0], o[1])).squaredNorm();
        o[2] /= 1.0 + e2 / s2;
      }
  }
}

Take::Frame& Take::at(size_t i) {
  if (i < offset_ || i >= end_frame())
    fail(Errc::inval, "take: frame " + std::to_string(i) + " is not held (frames " + std::to_string(offset_) +
                          ".." + std::to_string(end_frame()) + ")");
  return frames_[i - offset_];
}

const Take::Frame& Take::at(size_t i) const { return const_cast<Take*>(this)->at(i); }

bool Take::has_data(size_t i) const { return at(i).tf.has_data; }

void Take::add_frame(const fit::FitResult* fit, const double* kp2d, bool use_confidence) {
  const int k = layout_.size();
  Frame fr;
  if (fit) {
    if (fit->target.rows() != k || static_cast<int>(fit->target_conf.size()) != k)
      fail(Errc::shape, "take: a fit of " + std::to_string(fit->target.rows()) + " keypoints, the layout has " +
                            std::to_string(k));
    if (static_cast<int>(fit->betas.size()) != nb_)
      fail(Errc::shape, "take: a fit with " + std::to_string(fit->betas.size()) + " betas, the take has " +
                            std::to_string(nb_));
    if (static_cast<int>(fit->pose.size()) != model_->num_pose_params())
      fail(Errc::shape, "take: a fit with " + std::to_string(fit->pose.size()) + " pose values, the model has " +
                            std::to_string(model_->num_pose_params()));
    for (double v : fit->pose)
      if (!std::isfinite(v)) fail(Errc::nonfinite, "take: the fit's pose is not finite");
    for (double v : fit->trans)
      if (!std::isfinite(v)) fail(Errc::nonfinite, "take: the fit's translation is not finite");
    fr.fit = *fit;
    fr.fitted = fit->ok();
    if (fr.fitted && fit->face_stage.ran && !face_eval_)
      face_eval_ = std::make_unique<fit::FaceStage>(*model_, layout_, nb_, static_cast<int>(fit->expression.size()));
  }
  // The face stage's own keypoints (part 3, as the fitter's body stages leave
  // them out): not the refinement's (see take.hpp).
  const bool face_held = fr.fitted && fit->face_stage.ran;
  auto left_out = [&](int i) { return face_held && layout_.keypoints[static_cast<size_t>(i)].part == 3; };
  TakeFrame& t = fr.tf;
  t.pose.assign(static_cast<size_t>(model_->num_pose_params()), 0.0);
  t.has_data = fr.fitted;
  if (fr.fitted) {
    t.target = fit->target;
    t.conf = fit->target_conf;
    for (int i = 0; i < k; ++i) {
      if (left_out(i)) t.conf[static_cast<size_t>(i)] = 0.0;
      // missing targets are NaN rows: never read, but keep them finite
      if (!(t.conf[static_cast<size_t>(i)] > 0.0)) t.target.row(i).setZero();
    }
    t.pose = fit->pose;
    std::memcpy(t.trans, fit->trans, sizeof t.trans);
    const int V = static_cast<int>(cameras_.size());
    if (kp2d && V > 0) {
      t.obs.num_keypoints = k;
      for (const Camera& c : cameras_) t.obs.cameras.push_back(&c);
      t.obs.obs.assign(static_cast<size_t>(3 * V * k), 0.0);
      const bool masked = static_cast<int>(fit->view_mask.size()) == k;
      for (int v = 0; v < V; ++v)
        for (int i = 0; i < k; ++i) {
          const double* s = kp2d + (static_cast<size_t>(v) * k + i) * 3;
          double* d = &t.obs.obs[(static_cast<size_t>(v) * k + i) * 3];
          if (masked && !(fit->view_mask[static_cast<size_t>(i)] >> v & 1u)) continue;
          if (!std::isfinite(s[0]) || !std::isfinite(s[1]) || !(s[2] > 0.0) || !std::isfinite(s[2])) continue;
          const fit::FitKeypoint& fk = layout_.keypoints[static_cast<size_t>(i)];
          if (!fk.attached() || left_out(i)) continue;
          d[0] = s[0];
          d[1] = s[1];
          d[2] = (use_confidence ? s[2] : 1.0) * fk.weight;
        }
    }
  }
  // Continuity: the global orientation closest to the previous frame's, and
  // gaps filled by interpolating between the frames around them.
  if (!frames_.empty()) {
    const Frame& prev = frames_.back();
    if (fr.fitted) unwrap(t.pose.data(), prev.tf.pose.data());
  }
  if (fr.fitted) {
    int g = static_cast<int>(frames_.size()) - 1;
    while (g >= 0 && !frames_[static_cast<size_t>(g)].fitted) --g;
    // A cut before g needs this frame too: g jumped away from the fitted frame
    // q before it, and this one is still as far from q (a new shot persists; one
    // wrong per-frame fit, e.g. a flipped body, jumps back and is no cut: it
    // stays smoothed towards its neighbours). So a frame's cut is decided when
    // the next fitted frame arrives.
    int q = g - 1;
    while (q >= 0 && !frames_[static_cast<size_t>(q)].fitted) --q;
    if (q >= 0) {
      const fit::FitResult& fq = frames_[static_cast<size_t>(q)].fit;
      // Both against the jump's own time: this frame is as far from q as a cut
      // from q would be (an outlier's neighbours are a frame or two apart).
      frames_[static_cast<size_t>(g)].tf.cut_before =
          cut_between(fq, frames_[static_cast<size_t>(g)].fit, g - q, options_) &&
          cut_between(fq, *fit, g - q, options_);
    }
    if (g >= 0 && g + 1 < static_cast<int>(frames_.size())) {  // frames g+1.. are a gap
      const TakeFrame& a = frames_[static_cast<size_t>(g)].tf;
      const int n = static_cast<int>(frames_.size()) - g;
      for (int q = 1; q < n; ++q) {
        TakeFrame& m = frames_[static_cast<size_t>(g + q)].tf;
        const double u = static_cast<double>(q) / n;
        for (size_t i = 0; i < m.pose.size(); ++i) m.pose[i] = (1 - u) * a.pose[i] + u * t.pose[i];
        for (int i = 0; i < 3; ++i) m.trans[i] = (1 - u) * a.trans[i] + u * t.trans[i];
      }
    }
  } else if (!frames_.empty()) {  // a gap holds the last pose until data arrives
    t.pose = frames_.back().tf.pose;
    std::memcpy(t.trans, frames_.back().tf.trans, sizeof t.trans);
  }
  frames_.push_back(std::move(fr));
}

RefineReport Take::refine(size_t first, size_t last) {
  if (first >= last || first < offset_ || last > end_frame())
    fail(Errc::inval, "take: refine range [" + std::to_string(first) + ", " + std::to_string(last) +
                          ") outside the held frames [" + std::to_string(offset_) + ", " + std::to_string(end_frame()) + ")");
  const bool free_shape = !shape_held() && nb_ > 0;
  if (!shape_estimated_) {  // start from the mean of the per-frame shapes
    std::vector<double> sum(static_cast<size_t>(nb_), 0.0);
    int n = 0;
    for (size_t i = first; i < last; ++i) {
      const Frame& f = at(i);
      if (!f.fitted) continue;
      for (int b = 0; b < nb_; ++b) sum[static_cast<size_t>(b)] += f.fit.betas[static_cast<size_t>(b)];
      ++n;
    }
    if (n == 0 && free_shape) fail(Errc::nodata, "take: no frame in the range has data to estimate the shape from");
    if (n > 0)
      for (int b = 0; b < nb_; ++b) shared_[static_cast<size_t>(b)] = std::clamp(sum[static_cast<size_t>(b)] / n, -options_.shape_bound, options_.shape_bound);
  }
  // The window and up to two frames of context on each side, contiguous; with
  // reweighting, each round starts from the last one's estimate with weights
  // from its residuals.
  const size_t lo = std::max(offset_, first >= 2 ? first - 2 : 0), hi = std::min(end_frame(), last + 2);
  RefineReport rep;
  const int rounds = std::max(1, options_.irls_rounds);
  for (int round = 0; round < rounds; ++round) {
    work_.clear();
    for (size_t i = lo; i < hi; ++i) work_.push_back(at(i).tf);
    balance_terms();
    if (options_.irls_rounds > 0) reweight();
    problem_->setup(work_, static_cast<int>(first - lo), static_cast<int>(last - lo), free_shape, shared_);
    TakeOptions ro = options_;
    if (round > 0) ro.max_iter = std::min(ro.max_iter, ro.later_max_iter);
    const RefineReport r = take::refine(*problem_, *chol_, ro, workspace_);
    for (size_t i = first; i < last; ++i) {
      TakeFrame& t = at(i).tf;
      const TakeFrame& w = work_[i - lo];
      t.pose = w.pose;
      std::memcpy(t.trans, w.trans, sizeof t.trans);
    }
    shared_ = problem_->betas();
    shape_estimated_ = true;
    if (round == 0) rep.f0 = r.f0;
    rep.f = r.f;
    rep.iterations += r.iterations;
    rep.factorizations += r.factorizations;
    rep.seconds += r.seconds;
    rep.analyze_seconds += r.analyze_seconds;
    rep.factor_seconds += r.factor_seconds;
    rep.eval_seconds += r.eval_seconds;
    rep.stop = r.stop;
  }
  return rep;
}

fit::FitResult Take::result(size_t i) {
  const Frame& f = at(i);
  fit::FitResult r = f.fit;
  const int k = layout_.size();
  if (!f.fitted) {
    r.failure = "no data: filled from its neighbours by the take refinement";
    r.target = MatX3::Constant(k, 3, std::numeric_limits<double>::quiet_NaN());
    r.target_conf.assign(static_cast<size_t>(k), 0.0);
  }
  r.betas = betas();
  r.pose = f.tf.pose;
  std::memcpy(r.trans, f.tf.trans, sizeof r.trans);
  {  // reported with the global orientation's angle <= pi, as per-frame fits are
    double* g = r.pose.data();
    const double a = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
    if (a > M_PI) {
      const double s = (a - 2.0 * M_PI * std::floor((a + M_PI) / (2.0 * M_PI))) / a;
      for (int c = 0; c < 3; ++c) g[c] *= s;
    }
  }
  // A face the per-frame fit fitted: its jaw and eyes as that fit left them.
  const bool face_held = f.fitted && f.fit.face_stage.ran && face_eval_;
  if (face_held)
    for (const std::vector<int>* js : {&face_eval_->plan().jaw, &face_eval_->plan().eyes})
      for (int j : *js)
        for (int c = 0; c < 3; ++c) r.pose[static_cast<size_t>(3 * j + c)] = f.fit.pose[static_cast<size_t>(3 * j + c)];
  fit::clamp_to_limits(limits_, r.pose.data());
  fit::KeypointEval ev = kp_->make_eval();
  kp_->evaluate(shared_.data(), r.pose.data(), r.trans, false, ev);
  if (face_held && static_cast<int>(r.expression.size()) == face_eval_->num_expression())
    face_eval_->evaluate(r.betas.data(), r.pose.data(), r.trans, r.expression.data(), ev.points);
  r.keypoints = fit::reported_keypoints(kp_->layout(), ev.points);
  r.keypoints_used = 0;
  double sum = 0.0;
  for (int q = 0; q < k; ++q)
    if (r.target_conf.size() == static_cast<size_t>(k) && r.target_conf[static_cast<size_t>(q)] > 0.0) {
      sum += (ev.points.row(q) - r.target.row(q)).norm();
      ++r.keypoints_used;
    }
  r.mpjpe = r.keypoints_used ? sum / r.keypoints_used : 0.0;
  r.shape_fixed = true;
  return r;
}

void Take::release(size_t before) {
  // Keep two frames before `before` as smoothness context.
  const size_t keep_from = before >= 2 ? before - 2 : 0;
  while (offset_ < keep_from && !frames_.empty()) {
    frames_.pop_front();
    ++offset_;
  }
}

}  // namespace mvfit::take
