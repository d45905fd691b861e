#include "running_median.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mvcli {

double median(std::vector<double> v) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  size_t m = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + m, v.end());
  double hi = v[m];
  if (v.size() % 2) return hi;
  return 0.5 * (hi + *std::max_element(v.begin(), v.begin() + m));
}

namespace {

// Octaves 2^-20 .. 2^20 (1e-6 .. 1e6: any error in px or mm), 256 buckets
// each; smaller values (and 0) fall in the first bucket, larger in the last.
constexpr int kMinExp = -20, kMaxExp = 20, kSub = 256;
constexpr size_t kBuckets = static_cast<size_t>(kMaxExp - kMinExp) * kSub + 1;  // + 1: below the range

}  // namespace

size_t RunningMedian::bucket(double v) {
  if (!(v >= std::ldexp(1.0, kMinExp))) return 0;
  int e = 0;
  const double m = std::frexp(v, &e);  // v = m * 2^e, m in [0.5, 1)
  if (e - 1 >= kMaxExp) return kBuckets - 1;
  const size_t sub = static_cast<size_t>((2 * m - 1) * kSub);
  return 1 + static_cast<size_t>(e - 1 - kMinExp) * kSub + (sub < kSub ? sub : kSub - 1);
}

double RunningMedian::value(size_t b) {
  if (b == 0) return 0;
  const size_t i = b - 1;
  const int e = kMinExp + static_cast<int>(i / kSub);
  return std::ldexp(1.0 + (static_cast<double>(i % kSub) + 0.5) / kSub, e);
}

void RunningMedian::to_histogram() {
  hist_.assign(kBuckets, 0);
  for (double v : exact_) ++hist_[bucket(v)];
  exact_ = std::vector<double>();
}

void RunningMedian::add(double v) {
  if (!std::isfinite(v)) return;
  ++n_;
  if (hist_.empty()) {
    exact_.push_back(v);
    if (exact_.size() > kExact) to_histogram();
    return;
  }
  ++hist_[bucket(v)];
}

double RunningMedian::median() const {
  if (hist_.empty()) return mvcli::median(exact_);
  // The values of ranks (n-1)/2 and n/2, averaged (as median() does).
  const uint64_t lo = (n_ - 1) / 2, hi = n_ / 2;
  double vlo = std::numeric_limits<double>::quiet_NaN(), vhi = vlo;
  uint64_t seen = 0;
  for (size_t b = 0; b < hist_.size() && std::isnan(vhi); ++b) {
    seen += hist_[b];
    if (std::isnan(vlo) && seen > lo) vlo = value(b);
    if (seen > hi) vhi = value(b);
  }
  return 0.5 * (vlo + vhi);
}

}  // namespace mvcli
