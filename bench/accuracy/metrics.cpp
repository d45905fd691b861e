#include "metrics.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

namespace bench {

double mean_error_mm(const mvfit::MatX3& a, const mvfit::MatX3& b, const std::vector<bool>& mask) {
  double sum = 0;
  int n = 0;
  for (int i = 0; i < a.rows(); ++i) {
    if (!mask.empty() && !mask[static_cast<size_t>(i)]) continue;
    if (!a.row(i).allFinite() || !b.row(i).allFinite()) continue;
    sum += (a.row(i) - b.row(i)).norm();
    ++n;
  }
  return n ? 1e3 * sum / n : std::numeric_limits<double>::quiet_NaN();
}

double pa_error_mm(const mvfit::MatX3& a, const mvfit::MatX3& b) {
  const Eigen::Matrix3Xd src = a.transpose(), dst = b.transpose();
  const Eigen::Matrix4d T = Eigen::umeyama(src, dst, true);
  const Eigen::Matrix3Xd aligned = (T.topLeftCorner<3, 3>() * src).colwise() + T.topRightCorner<3, 1>();
  return 1e3 * (aligned - dst).colwise().norm().mean();
}

double percentile(std::vector<double> v, double q) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const double pos = q * (v.size() - 1);
  const size_t i = static_cast<size_t>(std::floor(pos));
  const size_t j = std::min(v.size() - 1, i + 1);
  return v[i] + (pos - i) * (v[j] - v[i]);
}

double median(std::vector<double> v) { return percentile(std::move(v), 0.5); }

double mean(const std::vector<double>& v) {
  double s = 0;
  int n = 0;
  for (double x : v)
    if (std::isfinite(x)) {
      s += x;
      ++n;
    }
  return n ? s / n : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace bench
