// Small SVG charts for report.html: axes with round tick values, lines, dots,
// bars and a legend, as text to inline in the page (no scripts, no network).
#pragma once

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

// At most n points: x and y averaged over equal buckets (NaNs skipped).
void downsample(std::vector<double>& x, std::vector<double>& y, size_t n);

// Distinct colours for series i of n.
std::string palette(size_t i);

// Text with <, >, & and quotes escaped for HTML and SVG.
std::string escape_html(const std::string& s);

}  // namespace mvcli
