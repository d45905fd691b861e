#include "core/take/take_problem.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <exception>
#include <thread>

#include "core/common/error.hpp"
#include "core/fit/joint_limits.hpp"
#include "core/fit/stage_energy.hpp"

namespace mvfit::take {

// A thread's workspace: kinematics over the shared model, one frame's energy,
// and scratch for that frame's dense derivatives.
struct TakeProblem::Worker {
  fit::ModelKeypoints kp;
  fit::StageEnergy energy;
  std::vector<double> x, g, h;
  std::vector<double> shape_grad, shape_hess;  // this worker's share of the shape rows
  TakeTerms terms;
  Worker(const Model& m, const fit::FitLayout& l, int nb, bool offsets) : kp(m, l, nb, offsets), energy(kp) {}
};

TakeProblem::TakeProblem(const Model& model, const fit::FitLayout& layout, const fit::PosePrior& prior,
                         const TakeOptions& options, int num_betas)
    : model_(model), layout_(layout), prior_(prior), o_(options), nb_(num_betas), nshape_(num_betas),
      np_(model.num_pose_params()), fv_(np_ + 3), limits_(fit::joint_limits_for(model)) {
  const std::string why = o_.check();
  if (!why.empty()) fail(Errc::inval, "take options: " + why);
  if (nb_ < 0 || nb_ > model.num_betas()) fail(Errc::inval, "take: num_betas out of range");
  int t = o_.threads > 0 ? o_.threads : static_cast<int>(std::thread::hardware_concurrency());
  t = std::clamp(t, 1, o_.threads > 0 ? 256 : 8);
  for (int i = 0; i < t; ++i)
    workers_.push_back(std::make_unique<Worker>(model_, layout_, nshape_, o_.learn_offsets));
  nb_ = workers_[0]->kp.num_betas();
  band_ = o_.pose_acceleration > 0 || o_.trans_acceleration > 0 ? 2
          : o_.pose_velocity > 0 || o_.trans_velocity > 0      ? 1
                                                                : 0;
}

TakeProblem::~TakeProblem() = default;

void TakeProblem::setup(std::vector<TakeFrame>& frames, int first, int last, bool free_shape,
                        const std::vector<double>& betas) {
  if (first < 0 || last > static_cast<int>(frames.size()) || first >= last)
    fail(Errc::inval, "take: empty or out-of-range window");
  if (static_cast<int>(betas.size()) != nb_) fail(Errc::shape, "take: wrong number of betas");
  frames_ = &frames;
  first_ = first;
  last_ = last;
  free_shape_ = free_shape && nb_ > 0;
  betas_ = betas;
  n_ = fv_ * (last - first) + (free_shape_ ? nb_ : 0);
  data_frames_ = 0;
  for (int f = first; f < last; ++f) data_frames_ += frames[static_cast<size_t>(f)].has_data;
  const int nbv = free_shape_ ? nb_ : 0;
  pattern_changed_ = built_frames_ != last - first || built_nb_ != nbv || built_band_ != band_;
  if (pattern_changed_) build_pattern();
}

void TakeProblem::build_pattern() {
  const int nl = n_loc();
  const int nbv = free_shape_ ? nb_ : 0;
  // The local pattern from a probe: every keypoint present at a generic point,
  // so every entry that can be nonzero is. The 2D term's rows span the same
  // columns as the 3D term's (projections of the same keypoints) but mix the
  // three translation columns within a row, so the translation block is full.
  Worker& w = *workers_[0];
  const int k = layout_.size();
  MatX3 target = MatX3::Zero(k, 3);
  std::vector<double> conf(static_cast<size_t>(k), 1.0);
  fit::StageSetup s;
  s.kind = fit::StageKind::keypoints;
  s.vars = fit::StageVars{nl, 0, nbv > 0 ? fv_ : -1, np_, nbv};
  s.weights = fit::StageWeights{1.0, 0.0, 0.0, 1.0, 0.0};
  s.target = &target;
  s.conf = &conf;
  s.prior = &prior_;
  s.fixed_betas = betas_.data();
  w.energy.setup(s);
  std::vector<double> x(static_cast<size_t>(nl)), h(static_cast<size_t>(nl) * nl, 0.0);
  for (int i = 0; i < nl; ++i) x[static_cast<size_t>(i)] = 0.3 * std::sin(1.7 * i + 0.4) + 0.05;
  w.energy.hessian_lower(x.data(), h.data());
  ff_.clear();
  bf_.clear();
  bb_.clear();
  ff_count_.assign(fv_, 0);
  std::vector<int> bf_count(fv_, 0);
  for (int j = 0; j < fv_; ++j) {
    for (int i = j; i < fv_; ++i)
      if (i == j || h[static_cast<size_t>(i) * nl + j] != 0.0 || (j >= np_ && i >= np_))
        ff_.push_back({i * nl + j, j, ff_count_[static_cast<size_t>(j)]++});
    for (int i = fv_; i < nl; ++i)  // the shape rows: dense in practice, kept as found
      if (h[static_cast<size_t>(i) * nl + j] != 0.0) bf_.push_back({i * nl + j, j, bf_count[static_cast<size_t>(j)]++});
  }
  // Shape x shape entries, lower triangle: (i, j) sits in shape column j at row
  // offset i - j; bb_slot_ is its position from the first shape column's start.
  bb_slot_.clear();
  for (int i = fv_; i < nl; ++i)
    for (int j = fv_; j <= i; ++j) {
      bb_.push_back(i * nl + j);
      const int jb = j - fv_, ib = i - fv_;
      bb_slot_.push_back(jb * nbv - jb * (jb - 1) / 2 + (ib - jb));
    }

  // Global compressed columns: frame v's column j holds its frame-block rows,
  // then the same variable in the next band_ frames, then its shape rows.
  const int nf = last_ - first_;
  SparsePattern& p = pattern_;
  p.n = n_;
  p.colptr.assign(static_cast<size_t>(n_) + 1, 0);
  p.rowind.clear();
  p.rowind.reserve(static_cast<size_t>(nf) * (ff_.size() + static_cast<size_t>(band_ * fv_) + bf_.size()) +
                   static_cast<size_t>(nbv) * (nbv + 1) / 2);
  std::vector<std::vector<int>> ff_rows(fv_), bf_rows(fv_);
  for (const LocalEntry& e : ff_) ff_rows[static_cast<size_t>(e.col)].push_back(e.h / nl);
  for (const LocalEntry& e : bf_) bf_rows[static_cast<size_t>(e.col)].push_back(e.h / nl - fv_);
  for (int v = 0; v < nf; ++v)
    for (int j = 0; j < fv_; ++j) {
      const int col = fv_ * v + j;
      p.colptr[static_cast<size_t>(col)] = p.nnz();
      for (int i : ff_rows[static_cast<size_t>(j)]) p.rowind.push_back(fv_ * v + i);
      for (int d = 1; d <= band_ && v + d < nf; ++d) p.rowind.push_back(fv_ * (v + d) + j);
      for (int b : bf_rows[static_cast<size_t>(j)]) p.rowind.push_back(fv_ * nf + b);
    }
  for (int b = 0; b < nbv; ++b) {
    p.colptr[static_cast<size_t>(fv_ * nf + b)] = p.nnz();
    for (int b2 = b; b2 < nbv; ++b2) p.rowind.push_back(fv_ * nf + b2);
  }
  p.colptr[static_cast<size_t>(n_)] = p.nnz();
  p.block_size = fv_;  // the frames; the shape is the dense tail
  p.num_blocks = nf;
  built_frames_ = nf;
  built_nb_ = nbv;
  built_band_ = band_;
}

void TakeProblem::initial_point(std::vector<double>& x) const {
  x.assign(static_cast<size_t>(n_), 0.0);
  for (int f = first_; f < last_; ++f) {
    const TakeFrame& fr = (*frames_)[static_cast<size_t>(f)];
    double* d = x.data() + static_cast<size_t>(fv_) * (f - first_);
    std::copy(fr.pose.begin(), fr.pose.end(), d);
    std::memcpy(d + np_, fr.trans, 3 * sizeof(double));
  }
  if (free_shape_) std::copy(betas_.begin(), betas_.end(), x.begin() + fv_ * (last_ - first_));
}

void TakeProblem::bounds(std::vector<double>& lo, std::vector<double>& hi) const {
  lo.assign(static_cast<size_t>(n_), -1e20);
  hi.assign(static_cast<size_t>(n_), 1e20);
  const fit::JointLimits& lim = limits_;
  const int nf = last_ - first_;
  for (int v = 0; v < nf; ++v)
    for (int i = 3; i < np_; ++i) {
      lo[static_cast<size_t>(fv_ * v + i)] = lim.lower[i];
      hi[static_cast<size_t>(fv_ * v + i)] = lim.upper[i];
    }
  if (free_shape_)
    for (int b = 0; b < nb_; ++b) {
      const double bound = b < nshape_ ? o_.shape_bound : 1e-3 * o_.offset_bound_mm;
      lo[static_cast<size_t>(fv_ * nf + b)] = -bound;
      hi[static_cast<size_t>(fv_ * nf + b)] = bound;
    }
}

void TakeProblem::store(const double* x) {
  for (int f = first_; f < last_; ++f) {
    TakeFrame& fr = (*frames_)[static_cast<size_t>(f)];
    const double* s = x + static_cast<size_t>(fv_) * (f - first_);
    fr.pose.assign(s, s + np_);
    std::memcpy(fr.trans, s + np_, 3 * sizeof(double));
  }
  if (free_shape_) std::copy(x + fv_ * (last_ - first_), x + n_, betas_.begin());
}

// Each frame's own terms and its share of the smoothness terms, in parallel:
// threads take contiguous runs of frames,
// so each writes only its frames' columns; the shape rows are summed after.
void TakeProblem::run_frames(const double* x, bool derivs, double* grad, double* hvals, TakeTerms* terms) {
  const int nf = last_ - first_, nl = n_loc(), nbv = free_shape_ ? nb_ : 0;
  const int nt = std::min(static_cast<int>(workers_.size()), nf);
  const double* shape = free_shape_ ? x + fv_ * nf : betas_.data();
  auto job = [&](int t) {
    Worker& w = *workers_[static_cast<size_t>(t)];
    w.terms = TakeTerms{};
    w.x.resize(static_cast<size_t>(nl));
    if (derivs) {
      w.g.resize(static_cast<size_t>(nl));
      w.h.resize(static_cast<size_t>(nl) * nl);
      w.shape_grad.assign(static_cast<size_t>(nbv), 0.0);
      w.shape_hess.assign(bb_.size(), 0.0);
    }
    const int v0 = nf * t / nt, v1 = nf * (t + 1) / nt;
    for (int v = v0; v < v1; ++v) {
      const TakeFrame& fr = (*frames_)[static_cast<size_t>(first_ + v)];
      fit::StageSetup s;
      s.kind = fit::StageKind::keypoints;
      s.vars = fit::StageVars{nl, 0, nbv > 0 ? fv_ : -1, np_, nbv};
      s.weights = fit::StageWeights{o_.pose_prior, 0.0, 0.0, o_.keypoints, o_.reprojection};
      s.prior = &prior_;
      s.fixed_betas = betas_.data();
      if (fr.has_data) {
        s.target = &fr.target;
        s.conf = &fr.conf;
        s.keypoint_sigma_mm = o_.keypoint_sigma_mm;
        if (o_.reprojection > 0.0 && fr.obs.num_views() > 0) {
          s.obs2d = &fr.obs;
          s.reprojection_sigma_px = o_.reprojection_sigma_px;
        }
      }
      w.energy.setup(s);
      const double* xv = x + static_cast<size_t>(fv_) * v;
      std::copy(xv, xv + fv_, w.x.begin());
      std::copy(shape, shape + nbv, w.x.begin() + fv_);
      // The gradient first: its evaluation (with the Jacobian) then serves the
      // terms and the Hessian, where a value-only one first would be redone.
      if (derivs) w.energy.gradient(w.x.data(), w.g.data());
      const fit::TermValues tv = w.energy.terms(w.x.data());
      w.terms.prior += tv.prior;
      w.terms.keypoints += tv.keypoints;
      w.terms.reprojection += tv.reprojection;
      if (!derivs) {
        w.terms.smoothness += smooth_frame(v, x, nullptr, nullptr);
        continue;
      }
      w.energy.hessian_lower(w.x.data(), w.h.data());
      std::copy(w.g.begin(), w.g.begin() + fv_, grad + static_cast<size_t>(fv_) * v);
      for (int b = 0; b < nbv; ++b) w.shape_grad[static_cast<size_t>(b)] += w.g[static_cast<size_t>(fv_ + b)];
      const int nt_v = std::min(band_, nf - 1 - v);  // smoothness rows in this frame's columns
      const int* cp = pattern_.colptr.data() + fv_ * v;
      // Zero this frame's columns (smoothness and shape rows included), then add.
      std::fill(hvals + cp[0], hvals + cp[fv_], 0.0);
      for (const LocalEntry& e : ff_) hvals[cp[e.col] + e.rank] += w.h[static_cast<size_t>(e.h)];
      for (const LocalEntry& e : bf_)
        hvals[cp[e.col] + ff_count_[static_cast<size_t>(e.col)] + nt_v + e.rank] += w.h[static_cast<size_t>(e.h)];
      for (size_t q = 0; q < bb_.size(); ++q) w.shape_hess[q] += w.h[static_cast<size_t>(bb_[q])];
      // The smoothness terms' share of this frame's gradient and columns, while they are in cache.
      w.terms.smoothness += smooth_frame(v, x, grad, hvals);
    }
  };
  std::vector<std::exception_ptr> errors(static_cast<size_t>(nt));
  std::vector<std::thread> threads;
  for (int t = 1; t < nt; ++t)
    threads.emplace_back([&, t] {
      try {
        job(t);
      } catch (...) {
        errors[static_cast<size_t>(t)] = std::current_exception();
      }
    });
  try {
    job(0);
  } catch (...) {
    errors[0] = std::current_exception();
  }
  for (std::thread& th : threads) th.join();
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);

  TakeTerms sum;
  for (int t = 0; t < nt; ++t) {
    const Worker& w = *workers_[static_cast<size_t>(t)];
    sum.prior += w.terms.prior;
    sum.keypoints += w.terms.keypoints;
    sum.reprojection += w.terms.reprojection;
    sum.smoothness += w.terms.smoothness;
  }
  // The shape prior: per frame with data, as in the per-frame stage 2; the
  // offsets' likewise (in metres: (1e3 / sigma_mm)^2 per m^2).
  const double ws = o_.shape * std::max(1, data_frames_);
  const double wo = 1e6 / (o_.offset_sigma_mm * o_.offset_sigma_mm) * std::max(1, data_frames_);
  auto weight = [&](int b) { return b < nshape_ ? ws : wo; };
  if (free_shape_) {
    for (int b = 0; b < nb_; ++b) sum.shape += weight(b) * shape[b] * shape[b];
    if (derivs) {
      double* gb = grad + fv_ * nf;
      double* hb = hvals + pattern_.colptr[static_cast<size_t>(fv_ * nf)];
      std::fill(gb, gb + nb_, 0.0);
      std::fill(hb, hvals + pattern_.nnz(), 0.0);
      for (int t = 0; t < nt; ++t) {
        const Worker& w = *workers_[static_cast<size_t>(t)];
        for (int b = 0; b < nb_; ++b) gb[b] += w.shape_grad[static_cast<size_t>(b)];
        for (size_t q = 0; q < bb_.size(); ++q) hb[bb_slot_[q]] += w.shape_hess[q];
      }
      for (int b = 0; b < nb_; ++b) {
        gb[b] += 2.0 * weight(b) * shape[b];
        hvals[pattern_.colptr[static_cast<size_t>(fv_ * nf + b)]] += 2.0 * weight(b);
      }
    }
  } else {
    for (int b = 0; b < nb_; ++b) sum.shape += weight(b) * shape[b] * shape[b];
  }
  if (terms) *terms = sum;
}

double TakeProblem::value(const double* x) {
  TakeTerms t;
  run_frames(x, false, nullptr, nullptr, &t);
  return t.total();
}

double TakeProblem::derivatives(const double* x, double* grad, double* hvals) {
  TakeTerms t;
  run_frames(x, true, grad, hvals, &t);
  return t.total();
}

TakeTerms TakeProblem::terms(const double* x) {
  TakeTerms t;
  run_frames(x, false, nullptr, nullptr, &t);
  return t;
}

}  // namespace mvfit::take
