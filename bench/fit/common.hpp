// Helpers shared by bench_fit's whole-frame configurations (bench_fit.cpp)
// and its --parts timings (parts.cpp).
#pragma once

#include <algorithm>
#include <cmath>
#include <ctime>
#include <vector>

#include "core/fit/fitter.hpp"
#include "core/layout/layout.hpp"
#include "fit/synth.hpp"

namespace mvfit::bench_fit {

// CPU time of this thread: the machine may be shared.
inline double cpu_now() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

inline double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// A smooth take: interpolate between consecutive base poses, 30 frames each.
inline std::vector<synth::Truth> make_sequence(int frames) {
  const std::vector<synth::Truth> keys = synth::make_truths(static_cast<int>(synth::bases().size()), 5);
  std::vector<synth::Truth> out;
  for (int f = 0; f < frames; ++f) {
    const int seg = (f / 30) % static_cast<int>(keys.size() - 1);
    const double a = (f % 30) / 30.0;
    synth::Truth t = keys[static_cast<size_t>(seg)];
    const synth::Truth& b = keys[static_cast<size_t>(seg + 1)];
    for (int i = 3; i < 72; ++i) t.pose[i] = (1 - a) * t.pose[i] + a * b.pose[i];
    t.pose[0] = 0;
    t.pose[1] = 0.02 * f;  // slowly turning
    t.pose[2] = 0;
    t.betas = keys[0].betas;  // one person
    t.trans[0] = 0.3 * std::sin(0.01 * f);
    t.trans[1] = 0.0;
    t.trans[2] = 0.3 * std::cos(0.01 * f);
    out.push_back(t);
  }
  return out;
}

// The pose prior every configuration uses (--prior learned|builtin; default:
// the fitter's, learned_pose_prior()).
inline std::shared_ptr<const fit::PosePrior>& bench_prior() {
  static std::shared_ptr<const fit::PosePrior> p = fit::learned_pose_prior();
  return p;
}

// bench_fit --parts (parts.cpp): returns the exit code.
int run_parts(const Model& m, const fit::FitLayout& layout, const fit::FitOptions& base);

}  // namespace mvfit::bench_fit
