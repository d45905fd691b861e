// The report's bounded summaries (src/cli): RunningMedian is the exact median
// while it keeps every value and within its histogram's resolution after;
// ChartBuckets draws what averaging every row over equal buckets draws (the
// report's charts before they were streamed), exactly, for short and long takes.
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "running_median.hpp"
#include "svg_plot.hpp"

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
extern "C" {
#include <cmocka.h>
}

namespace {

void test_median_exact_while_short(void**) {
  std::mt19937 rng(7);
  std::lognormal_distribution<double> px(1.0, 0.6);
  mvcli::RunningMedian rm;
  std::vector<double> all;
  for (int i = 0; i < 4096; ++i) {
    const double v = i % 97 == 5 ? NAN : px(rng);  // skipped, as median() skips them
    rm.add(v);
    all.push_back(v);
    if (i % 512 == 0 || i == 4095) assert_true(rm.median() == mvcli::median(all));  // bit for bit
  }
  assert_true(std::isnan(mvcli::RunningMedian().median()));
}

void test_median_bounded_when_long(void**) {
  std::mt19937 rng(11);
  std::lognormal_distribution<double> px(1.2, 0.8);
  mvcli::RunningMedian rm;
  std::vector<double> all;
  for (int i = 0; i < 100000; ++i) {
    const double v = px(rng) * (i % 3 == 0 ? 0.001 : 1.0);  // spread over many octaves
    rm.add(v);
    all.push_back(v);
  }
  const double exact = mvcli::median(all), got = rm.median();
  // Bins are 2^-8 of their octave wide and the estimate is a bin's middle: at
  // most 2^-9 (0.195 %) of the value off; for an even count the two middle
  // values may sit in two bins, each within that bound.
  assert_true(std::abs(got - exact) <= std::ldexp(exact, -9) * 1.0001);
  assert_int_equal(rm.count(), 100000);
}

// Every row averaged over bucket b = [b*m/n, (b+1)*m/n), NaNs skipped; a take
// of at most n rows as it is.
void reference(std::vector<double>& x, std::vector<double>& y, size_t n) {
  if (x.size() <= n) return;
  std::vector<double> ox, oy;
  const size_t m = x.size();
  for (size_t b = 0; b < n; ++b) {
    double sx = 0, sy = 0;
    size_t cx = 0, cy = 0;
    for (size_t i = b * m / n; i < (b + 1) * m / n; ++i) {
      sx += x[i], ++cx;
      if (std::isfinite(y[i])) sy += y[i], ++cy;
    }
    ox.push_back(sx / static_cast<double>(cx));
    oy.push_back(cy ? sy / static_cast<double>(cy) : NAN);
  }
  x = ox, y = oy;
}

void check_buckets(size_t rows, size_t n) {
  std::mt19937 rng(static_cast<unsigned>(rows));
  std::uniform_real_distribution<float> u(0.f, 10.f);
  mvcli::ChartBuckets cb(rows, n, 2);
  std::vector<double> x, y0, y1;
  for (size_t i = 0; i < rows; ++i) {
    const std::vector<float> ys = {u(rng), i % 7 == 3 ? NAN : u(rng)};
    cb.add(static_cast<double>(100 + 2 * i), ys);
    x.push_back(static_cast<double>(100 + 2 * i));
    y0.push_back(ys[0]);
    y1.push_back(ys[1]);
  }
  std::vector<double> x1 = x;
  reference(x, y0, n);
  reference(x1, y1, n);
  std::vector<double> gx, gy;
  cb.series(0, gx, gy);
  assert_true(gx == x);
  assert_true(gy == y0);
  cb.series(1, gx, gy);
  assert_int_equal(gy.size(), y1.size());
  for (size_t i = 0; i < gy.size(); ++i) assert_true(gy[i] == y1[i] || (std::isnan(gy[i]) && std::isnan(y1[i])));
  assert_true(gx.size() == std::min(rows, n));
}

void test_buckets_as_averaging(void**) {
  check_buckets(1, 1500);
  check_buckets(300, 1500);
  check_buckets(1500, 1500);
  check_buckets(1501, 1500);
  check_buckets(3000, 1500);
  check_buckets(12007, 1500);
}

}  // namespace

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_median_exact_while_short),
      cmocka_unit_test(test_median_bounded_when_long),
      cmocka_unit_test(test_buckets_as_averaging),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
