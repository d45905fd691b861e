#include "core/fit/pose_wrap.hpp"

#include <algorithm>
#include <cmath>

namespace mvfit::fit {

namespace {

constexpr double kPi = 3.14159265358979323846;

double angle(const double* v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

}  // namespace

int joints_beyond_pi(const JointLimits& limits, const double* pose) {
  int n = 0;
  for (int j = 3; j + 2 < limits.size(); j += 3) n += angle(pose + j) > kPi;
  return n;
}

int rewrap_beyond_pi(const JointLimits& limits, double* pose) {
  int n = 0;
  for (int j = 3; j + 2 < limits.size(); j += 3) {
    const double a = angle(pose + j);
    if (!(a > kPi)) continue;
    const double s = 1.0 - 2.0 * kPi / a;  // in (-1, 0) for a in (pi, 2 pi)
    for (int c = j; c < j + 3; ++c) pose[c] = std::clamp(s * pose[c], limits.lower[c], limits.upper[c]);
    ++n;
  }
  return n;
}

}  // namespace mvfit::fit
