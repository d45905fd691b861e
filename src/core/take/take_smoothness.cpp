// The take's smoothness terms: velocity and acceleration of every pose and
// translation value, coupling each frame to its neighbours - the band of the
// take's Hessian. Evaluated frame by frame inside the frames' own evaluation
// (TakeProblem::run_frames), while that frame's Hessian columns are in cache:
// a pass of its own over the Hessian after all frames were evaluated missed
// the cache on nearly every entry (4 % of a 1 000-frame refinement, perf).
#include "core/take/take_problem.hpp"

namespace mvfit::take {

namespace {

constexpr double kMm = 1000.0;  // translations enter the smoothness terms in mm

}  // namespace

// Velocity and acceleration over the window and its fixed context: sum lambda
// |s (x_{f+1} - x_f)|^2 and lambda |s (x_{f+1} - 2 x_f + x_{f-1})|^2 with s =
// fps (rad/s) or fps^2 (rad/s^2), times 1000 for the translation (mm). For
// variable frame v: adds to v's gradient and to v's Hessian columns (the
// exact Hessian, the terms are quadratic) when given, and returns the value
// of the terms whose first variable frame is v (so every term counts once).
// Each entry takes its terms in the same order as a pass over all terms would.
double TakeProblem::smooth_frame(int v, const double* x, double* grad, double* hvals) const {
  if (band_ == 0) return 0.0;
  const int total = static_cast<int>(frames_->size());
  const int lo = std::max(0, first_ - 2), hi = std::min(total, last_ + 2);
  const int F = first_ + v;
  auto variable = [&](int f) { return f >= first_ && f < last_; };
  // Value of frame f (absolute index).
  auto val = [&](int f, int i) {
    if (variable(f)) return x[static_cast<size_t>(fv_) * (f - first_) + i];
    const TakeFrame& fr = (*frames_)[static_cast<size_t>(f)];
    return i < np_ ? fr.pose[static_cast<size_t>(i)] : fr.trans[i - np_];
  };
  const int* cp = pattern_.colptr.data() + static_cast<size_t>(fv_) * v;
  double* g = grad ? grad + static_cast<size_t>(fv_) * v : nullptr;
  double e = 0.0;
  // The term over frames fs[0..nterms) (ascending, F among them).
  auto add = [&](int nterms, const int* fs, const double* coef, double lambda_pose, double lambda_trans,
                 double rate) {
    int qf = 0;
    while (fs[qf] != F) ++qf;
    int first_var = 0;
    while (!variable(fs[first_var])) ++first_var;
    const bool counts = fs[first_var] == F;
    for (int i = 0; i < fv_; ++i) {
      const double lambda = i < np_ ? lambda_pose : lambda_trans;
      if (lambda <= 0.0) continue;
      // Radians for the pose, mm for the translation.
      const double s = rate * (i < np_ ? 1.0 : kMm);
      double r = 0.0;
      for (int q = 0; q < nterms; ++q) r += coef[q] * val(fs[q], i);
      r *= s;
      if (counts) e += lambda * r * r;
      if (!g) continue;
      g[i] += 2.0 * lambda * r * s * coef[qf];
      // Column (F, i): rows (fs[q], i) for the variable frames fs[q] >= F.
      for (int q = qf; q < nterms; ++q) {
        if (!variable(fs[q])) continue;
        const int d = fs[q] - F;
        const int at = d == 0 ? cp[i] : cp[i] + ff_count_[static_cast<size_t>(i)] + d - 1;
        hvals[at] += 2.0 * lambda * s * s * coef[q] * coef[qf];
      }
    }
  };
  const double fps = o_.fps;
  auto cut = [&](int f) { return (*frames_)[static_cast<size_t>(f)].cut_before; };  // between f - 1 and f
  for (int f = std::max(lo, F - 1); f <= F && f + 1 < hi; ++f) {
    if (cut(f + 1)) continue;
    const int fs[2] = {f, f + 1};
    const double c[2] = {-1.0, 1.0};
    add(2, fs, c, o_.pose_velocity, o_.trans_velocity, fps);
  }
  for (int f = std::max(lo, F - 2); f <= F && f + 2 < hi; ++f) {
    if (cut(f + 1) || cut(f + 2)) continue;
    const int fs[3] = {f, f + 1, f + 2};
    const double c[3] = {1.0, -2.0, 1.0};
    add(3, fs, c, o_.pose_acceleration, o_.trans_acceleration, fps * fps);
  }
  return e;
}

}  // namespace mvfit::take
