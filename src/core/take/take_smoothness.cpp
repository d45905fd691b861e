// The take's smoothness terms (TakeProblem::smoothness): velocity and
// acceleration of every pose and translation value, coupling each frame to its
// neighbours - the band of the take's Hessian.
#include "core/take/take_problem.hpp"

namespace mvfit::take {

namespace {

constexpr double kMm = 1000.0;  // translations enter the smoothness terms in mm


}  // namespace

// Velocity and acceleration of every pose and translation value over the
// window and its fixed context: sum lambda |s (x_{f+1} - x_f)|^2 and
// lambda |s (x_{f+1} - 2 x_f + x_{f-1})|^2 with s = fps (rad/s) or fps^2
// (rad/s^2), times 1000 for the translation (mm). Adds the gradient and the
// (exact, the terms are quadratic) Hessian when given.
double TakeProblem::smoothness(const double* x, double* grad, double* hvals) {
  if (band_ == 0) return 0.0;
  const int total = static_cast<int>(frames_->size());
  const int lo = std::max(0, first_ - 2), hi = std::min(total, last_ + 2);
  // Value of frame f (absolute index) and whether it is a variable.
  auto val = [&](int f, int i) {
    if (f >= first_ && f < last_) return x[static_cast<size_t>(fv_) * (f - first_) + i];
    const TakeFrame& fr = (*frames_)[static_cast<size_t>(f)];
    return i < np_ ? fr.pose[static_cast<size_t>(i)] : fr.trans[i - np_];
  };
  // Hessian slot of (variable frame a, variable frame b <= a, same variable i).
  auto slot = [&](int a, int b, int i) {
    const int col = fv_ * (b - first_) + i;
    const int d = a - b;
    return d == 0 ? pattern_.colptr[static_cast<size_t>(col)]
                  : pattern_.colptr[static_cast<size_t>(col)] + ff_count_[static_cast<size_t>(i)] + d - 1;
  };
  double e = 0.0;
  auto add = [&](int nterms, const int* fs, const double* coef, double lambda_pose, double lambda_trans,
                 double rate) {
    bool any = false;
    for (int q = 0; q < nterms; ++q) any = any || (fs[q] >= first_ && fs[q] < last_);
    if (!any) return;
    for (int i = 0; i < fv_; ++i) {
      const double lambda = i < np_ ? lambda_pose : lambda_trans;
      if (lambda <= 0.0) continue;
      // Radians for the pose, mm for the translation.
      const double s = rate * (i < np_ ? 1.0 : kMm);
      double r = 0.0;
      for (int q = 0; q < nterms; ++q) r += coef[q] * val(fs[q], i);
      r *= s;
      e += lambda * r * r;
      if (!grad) continue;
      for (int q = 0; q < nterms; ++q) {
        if (fs[q] < first_ || fs[q] >= last_) continue;
        grad[static_cast<size_t>(fv_) * (fs[q] - first_) + i] += 2.0 * lambda * r * s * coef[q];
        for (int q2 = 0; q2 < nterms; ++q2) {
          if (fs[q2] < first_ || fs[q2] >= last_ || fs[q2] > fs[q]) continue;
          hvals[slot(fs[q], fs[q2], i)] += 2.0 * lambda * s * s * coef[q] * coef[q2];
        }
      }
    }
  };
  const double fps = o_.fps;
  auto cut = [&](int f) { return (*frames_)[static_cast<size_t>(f)].cut_before; };  // between f - 1 and f
  for (int f = lo; f + 1 < hi; ++f) {
    if (cut(f + 1)) continue;
    const int fs[2] = {f, f + 1};
    const double c[2] = {-1.0, 1.0};
    add(2, fs, c, o_.pose_velocity, o_.trans_velocity, fps);
  }
  for (int f = lo; f + 2 < hi; ++f) {
    if (cut(f + 1) || cut(f + 2)) continue;
    const int fs[3] = {f, f + 1, f + 2};
    const double c[3] = {1.0, -2.0, 1.0};
    add(3, fs, c, o_.pose_acceleration, o_.trans_acceleration, fps * fps);
  }
  return e;
}

}  // namespace mvfit::take
