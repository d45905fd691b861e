// The median of a stream of non-negative numbers (errors in px or mm) in
// bounded memory: exact while few (every value kept, as median() computes it),
// then from a histogram of relative resolution 2^-8 (the median of a long
// take is then within 0.2 % of the exact one; 40 KB), so a 100 000-frame take
// costs what a 5 000-frame one does.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace mvcli {

double median(std::vector<double> v);  // NaN for an empty vector; NaNs skipped

class RunningMedian {
 public:
  void add(double v);  // NaN and infinities are skipped
  double median() const;  // NaN when empty
  uint64_t count() const { return n_; }

 private:
  static constexpr size_t kExact = 4096;  // values kept before the histogram
  void to_histogram();
  static size_t bucket(double v);
  static double value(size_t b);  // the middle of bucket b
  std::vector<double> exact_;
  std::vector<uint32_t> hist_;  // empty while exact
  uint64_t n_ = 0;
};

}  // namespace mvcli
