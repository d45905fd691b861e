// Small SVG charts for report.html: axes with round tick values, lines, dots,
// bars and a legend, as text to inline in the page (no scripts, no network).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace mvcli {

struct Series {
  std::string name, color;
  std::vector<double> x, y;  // NaN y: a gap in the line
  bool dots = false;         // dots instead of a line
};

// A line chart of the series over [x0, x1] x [0 or min, max].
std::string svg_lines(const std::string& title, const std::string& xlabel, const std::string& ylabel,
                      const std::vector<Series>& series, const std::vector<double>& marks_x = {},
                      const std::string& marks_name = "");

// A bar chart: one bar per label (NaN: no bar).
std::string svg_bars(const std::string& title, const std::string& ylabel, const std::vector<std::string>& labels,
                     const std::vector<double>& values, const std::string& color);

// Line charts of a take, built as the frames come, in memory bounded by the
// chart, not the take: rows (frames) 0..rows-1 fall into at most n equal
// buckets (row i in bucket b when b*rows/n <= i < (b+1)*rows/n), each drawn as
// the mean x and the mean of each series' finite y values (NaN: none). A take
// of at most n rows keeps every row as it is.
class ChartBuckets {
 public:
  ChartBuckets(size_t rows, size_t n, size_t series);
  // The next row: x and one y per series. Rows beyond `rows` join the last bucket.
  void add(double x, const std::vector<float>& y);
  // Series s as chart points.
  void series(size_t s, std::vector<double>& x, std::vector<double>& y) const;
  // The bucket the next row goes to.
  size_t next_bucket() const;

 private:
  size_t rows_, n_, series_, row_ = 0;
  std::vector<double> sx_, sy_;  // per bucket; sy_ per bucket and series
  std::vector<uint32_t> cx_, cy_;
};

// Distinct colours for series i of n.
std::string palette(size_t i);

// Text with <, >, & and quotes escaped for HTML and SVG.
std::string escape_html(const std::string& s);

}  // namespace mvcli
