// Shared helpers for the model suites: random parameters, comparisons.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include "common/random_model.hpp"
#include "core/model/kinematics.hpp"

namespace mvfit::testing {

// Random axis-angle with norm `angle`.
inline void random_axis_angle(TestRng& rng, double angle, double* out) {
  double a[3], s = 0;
  do {
    s = 0;
    for (double& x : a) {
      x = rng.uniform(-1.0, 1.0);
      s += x * x;
    }
  } while (s < 1e-4 || s > 1.0);
  s = std::sqrt(s);
  for (int c = 0; c < 3; ++c) out[c] = a[c] / s * angle;
}

inline std::vector<double> random_pose(TestRng& rng, double max_angle, int num_joints = kSmplJoints) {
  std::vector<double> p(3 * static_cast<size_t>(num_joints));
  for (int k = 0; k < num_joints; ++k) random_axis_angle(rng, rng.uniform(0, max_angle), &p[3 * k]);
  return p;
}

inline std::vector<double> random_vec(TestRng& rng, int n, double scale) {
  std::vector<double> v(n);
  for (double& x : v) x = scale * rng.uniform(-1.0, 1.0);
  return v;
}

inline double max_abs_diff(const double* a, const double* b, size_t n) {
  double m = 0;
  for (size_t i = 0; i < n; ++i) m = std::max(m, std::abs(a[i] - b[i]));
  return m;
}

// Is joint a an ancestor of (or equal to) joint k?
inline bool at_or_below(const std::vector<int>& parents, int k, int a) {
  for (int j = k; j >= 0; j = parents[j])
    if (j == a) return true;
  return false;
}

}  // namespace mvfit::testing
