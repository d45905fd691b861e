#include "svg_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace mvcli {
namespace {

constexpr double kW = 860, kH = 300, kL = 64, kR = 150, kT = 34, kB = 46;  // size and margins

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f", v);
  return b;
}

std::string label(double v) {
  char b[32];
  if (std::abs(v) >= 1000 || v == std::floor(v)) std::snprintf(b, sizeof b, "%.0f", v);
  else std::snprintf(b, sizeof b, "%.3g", v);
  return b;
}

// Round tick step for a span: 1, 2 or 5 times a power of ten, ~6 ticks.
double tick_step(double span) {
  if (!(span > 0)) return 1;
  const double raw = span / 6, p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (raw <= m * p) return m * p;
  return 10 * p;
}

struct Frame {
  double x0, x1, y0, y1;
  double px(double x) const { return kL + (x - x0) / (x1 - x0) * (kW - kL - kR); }
  double py(double y) const { return kT + (1 - (y - y0) / (y1 - y0)) * (kH - kT - kB); }
};

// extra: height below the plot for long, slanted labels.
std::string axes(const Frame& f, const std::string& title, const std::string& xlabel, const std::string& ylabel,
                 bool xticks, double extra = 0) {
  std::string s = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + num(kW) + "\" height=\"" + num(kH + extra) +
                  "\" viewBox=\"0 0 " + num(kW) + " " + num(kH + extra) +
                  "\" font-family=\"sans-serif\" font-size=\"11\">\n";
  s += "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  s += "<text x=\"" + num(kL) + "\" y=\"20\" font-size=\"14\" font-weight=\"bold\">" + escape_html(title) + "</text>\n";
  const double ys = tick_step(f.y1 - f.y0);
  for (double y = std::ceil(f.y0 / ys) * ys; y <= f.y1 + 1e-9 * ys; y += ys) {
    s += "<line x1=\"" + num(kL) + "\" x2=\"" + num(kW - kR) + "\" y1=\"" + num(f.py(y)) + "\" y2=\"" + num(f.py(y)) +
         "\" stroke=\"#ddd\"/>\n";
    s += "<text x=\"" + num(kL - 6) + "\" y=\"" + num(f.py(y) + 4) + "\" text-anchor=\"end\">" + label(y) + "</text>\n";
  }
  if (xticks) {
    const double xs = tick_step(f.x1 - f.x0);
    for (double x = std::ceil(f.x0 / xs) * xs; x <= f.x1 + 1e-9 * xs; x += xs)
      s += "<text x=\"" + num(f.px(x)) + "\" y=\"" + num(kH - kB + 16) + "\" text-anchor=\"middle\">" + label(x) +
           "</text>\n";
  }
  s += "<rect x=\"" + num(kL) + "\" y=\"" + num(kT) + "\" width=\"" + num(kW - kL - kR) + "\" height=\"" +
       num(kH - kT - kB) + "\" fill=\"none\" stroke=\"#888\"/>\n";
  s += "<text x=\"" + num((kL + kW - kR) / 2) + "\" y=\"" + num(kH - 8) + "\" text-anchor=\"middle\">" +
       escape_html(xlabel) + "</text>\n";
  s += "<text transform=\"translate(14 " + num((kT + kH - kB) / 2) + ") rotate(-90)\" text-anchor=\"middle\">" +
       escape_html(ylabel) + "</text>\n";
  return s;
}

std::string legend_entry(size_t i, const std::string& name, const std::string& color, bool dot) {
  const double y = kT + 10 + 16 * static_cast<double>(i), x = kW - kR + 12;
  std::string s = dot ? "<circle cx=\"" + num(x + 8) + "\" cy=\"" + num(y - 4) + "\" r=\"3\" fill=\"" + color + "\"/>\n"
                      : "<line x1=\"" + num(x) + "\" x2=\"" + num(x + 16) + "\" y1=\"" + num(y - 4) + "\" y2=\"" +
                            num(y - 4) + "\" stroke=\"" + color + "\" stroke-width=\"2\"/>\n";
  return s + "<text x=\"" + num(x + 22) + "\" y=\"" + num(y) + "\">" + escape_html(name) + "</text>\n";
}

}  // namespace

std::string escape_html(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '<') o += "&lt;";
    else if (c == '>') o += "&gt;";
    else if (c == '&') o += "&amp;";
    else if (c == '"') o += "&quot;";
    else o += c;
  }
  return o;
}

std::string palette(size_t i) {
  static const char* c[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b",
                            "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};
  return c[i % 10];
}

ChartBuckets::ChartBuckets(size_t rows, size_t n, size_t series)
    : rows_(rows), n_(std::max<size_t>(1, std::min(rows, n))), series_(series) {
  sx_.assign(n_, 0.0);
  cx_.assign(n_, 0);
  sy_.assign(n_ * series_, 0.0);
  cy_.assign(n_ * series_, 0);
}

size_t ChartBuckets::next_bucket() const {
  if (rows_ <= n_) return std::min(row_, n_ - 1);
  size_t b = std::min(row_ * n_ / rows_, n_ - 1);
  while (b + 1 < n_ && (b + 1) * rows_ / n_ <= row_) ++b;
  while (b > 0 && b * rows_ / n_ > row_) --b;
  return b;
}

void ChartBuckets::add(double x, const std::vector<float>& y) {
  const size_t b = next_bucket();
  ++row_;
  sx_[b] += x, ++cx_[b];
  for (size_t s = 0; s < series_ && s < y.size(); ++s)
    if (std::isfinite(y[s])) sy_[b * series_ + s] += y[s], ++cy_[b * series_ + s];
}

void ChartBuckets::series(size_t s, std::vector<double>& x, std::vector<double>& y) const {
  x.clear(), y.clear();
  for (size_t b = 0; b < n_; ++b) {
    if (!cx_[b]) continue;
    x.push_back(sx_[b] / static_cast<double>(cx_[b]));
    const uint32_t c = cy_[b * series_ + s];
    y.push_back(c ? sy_[b * series_ + s] / static_cast<double>(c) : NAN);
  }
}

std::string svg_lines(const std::string& title, const std::string& xlabel, const std::string& ylabel,
                      const std::vector<Series>& series, const std::vector<double>& marks_x, const std::string& marks_name) {
  Frame f{INFINITY, -INFINITY, INFINITY, -INFINITY};
  for (const auto& s : series)
    for (size_t i = 0; i < s.x.size(); ++i) {
      f.x0 = std::min(f.x0, s.x[i]), f.x1 = std::max(f.x1, s.x[i]);
      if (std::isfinite(s.y[i])) f.y0 = std::min(f.y0, s.y[i]), f.y1 = std::max(f.y1, s.y[i]);
    }
  for (double m : marks_x) f.x0 = std::min(f.x0, m), f.x1 = std::max(f.x1, m);
  if (!std::isfinite(f.x0)) f.x0 = 0, f.x1 = 1;
  if (!std::isfinite(f.y0)) f.y0 = 0, f.y1 = 1;
  if (f.y0 > 0 && f.y0 < 0.5 * f.y1) f.y0 = 0;  // errors: from zero
  if (f.x1 <= f.x0) f.x1 = f.x0 + 1;
  if (f.y1 <= f.y0) f.y1 = f.y0 + 1;
  const double pad = 0.05 * (f.y1 - f.y0);
  f.y1 += pad;
  if (f.y0 != 0) f.y0 -= pad;
  std::string s = axes(f, title, xlabel, ylabel, true);
  size_t li = 0;
  for (const auto& sr : series) {
    if (sr.dots) {
      for (size_t i = 0; i < sr.x.size(); ++i)
        if (std::isfinite(sr.y[i]))
          s += "<circle cx=\"" + num(f.px(sr.x[i])) + "\" cy=\"" + num(f.py(sr.y[i])) + "\" r=\"1.6\" fill=\"" +
               sr.color + "\" fill-opacity=\"0.6\"/>\n";
    } else {
      std::string pts;
      auto flush = [&] {
        if (!pts.empty())
          s += "<polyline fill=\"none\" stroke=\"" + sr.color + "\" stroke-width=\"1.3\" points=\"" + pts + "\"/>\n";
        pts.clear();
      };
      for (size_t i = 0; i < sr.x.size(); ++i) {
        if (!std::isfinite(sr.y[i])) {
          flush();
          continue;
        }
        pts += num(f.px(sr.x[i])) + "," + num(f.py(sr.y[i])) + " ";
      }
      flush();
    }
    s += legend_entry(li++, sr.name, sr.color, sr.dots);
  }
  if (!marks_x.empty()) {
    for (double m : marks_x)
      s += "<line x1=\"" + num(f.px(m)) + "\" x2=\"" + num(f.px(m)) + "\" y1=\"" + num(kH - kB - 8) + "\" y2=\"" +
           num(kH - kB) + "\" stroke=\"#d00\"/>\n";
    s += legend_entry(li++, marks_name, "#d00", false);
  }
  return s + "</svg>\n";
}

std::string svg_bars(const std::string& title, const std::string& ylabel, const std::vector<std::string>& labels,
                     const std::vector<double>& values, const std::string& color) {
  double top = 0;
  for (double v : values)
    if (std::isfinite(v)) top = std::max(top, v);
  Frame f{0, static_cast<double>(std::max<size_t>(1, labels.size())), 0, top > 0 ? top * 1.08 : 1};
  std::string s = axes(f, title, "", ylabel, false, 40);
  const double w = (kW - kL - kR) / f.x1;
  for (size_t i = 0; i < labels.size(); ++i) {
    const double x = kL + w * static_cast<double>(i);
    if (std::isfinite(values[i]) && values[i] > 0)
      s += "<rect x=\"" + num(x + 0.15 * w) + "\" y=\"" + num(f.py(values[i])) + "\" width=\"" + num(0.7 * w) +
           "\" height=\"" + num(f.py(0) - f.py(values[i])) + "\" fill=\"" + color + "\"><title>" +
           escape_html(labels[i]) + ": " + label(values[i]) + "</title></rect>\n";
    s += "<text transform=\"translate(" + num(x + 0.5 * w + 3) + " " + num(kH - kB + 8) +
         ") rotate(-50)\" text-anchor=\"end\" font-size=\"9\">" + escape_html(labels[i]) + "</text>\n";
  }
  return s + "</svg>\n";
}

}  // namespace mvcli
