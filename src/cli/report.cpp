#include "report.hpp"

#include <mvfit/mvfit.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>

#include "names.hpp"
#include "running_median.hpp"
#include "svg_plot.hpp"

namespace mvcli {
namespace {

// Points per line in the charts (a long take is averaged over buckets).
constexpr size_t kChartPoints = 1500;

std::string fmt(double v, const char* f = "%.2f") {
  if (!std::isfinite(v)) return "";
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

std::string csv_quote(const std::string& s) {
  std::string o = "\"";
  for (char c : s) o += c == '"' ? std::string("\"\"") : std::string(1, c);
  return o + "\"";
}

}  // namespace

struct Report::Impl {
  const Capture& cap;
  ReportInputs in;
  std::vector<std::string> kp_names;
  std::vector<size_t> tracked;  // keypoints whose trajectories are drawn
  // report_frames.csv, a row per frame as it comes.
  std::string frames_path;
  std::ofstream frames;
  // The charts, bucketed (ChartBuckets): per camera, the mean keypoint error,
  // then each tracked keypoint's triangulated and fitted x, y, z.
  ChartBuckets chart;
  std::vector<float> ys;
  std::vector<RunningMedian> cam_median;  // per camera, over frames
  // Skipped frames: a chart mark per bucket, and per reason the count and the
  // first kListed frames (report_frames.csv has every one).
  std::vector<double> skipped_x;
  size_t last_mark = SIZE_MAX;
  struct Skips {
    long count = 0;
    std::vector<long> first;
  };
  std::map<std::string, Skips> skipped;
  static constexpr size_t kListed = 40, kReasons = 64;
  // Per keypoint: fitted vs triangulated (mm), reprojection (px).
  std::vector<double> err_sum, err_sq, err_max, rep_sum;
  std::vector<long> err_n, rep_n, tri_n;

  Impl(const Capture& c, const mvfit_layout* layout, const ReportInputs& i, const OutputDir& out)
      : cap(c), in(i), chart(c.frame_numbers.size(), kChartPoints, 0) {
    const size_t K = static_cast<size_t>(c.num_keypoints), V = c.cameras.size();
    for (size_t k = 0; k < K; ++k) {
      const char* n = "";
      check(mvfit_layout_keypoint_name(&n, layout, static_cast<uint32_t>(k)), kInternal, "layout");
      kp_names.emplace_back(n);
    }
    // Wrists and ankles (the fastest and most often wrong), whatever the layout calls them.
    for (const char* part : {"wrist", "ankle"})
      for (size_t k = 0; k < K && tracked.size() < 4; ++k)
        if (name_key(kp_names[k]).find(part) != std::string::npos) tracked.push_back(k);
    err_sum.assign(K, 0), err_sq.assign(K, 0), err_max.assign(K, 0), rep_sum.assign(K, 0);
    err_n.assign(K, 0), rep_n.assign(K, 0), tri_n.assign(K, 0);
    chart = ChartBuckets(c.frame_numbers.size(), kChartPoints, V + 1 + 6 * tracked.size());
    cam_median.resize(V);
    frames_path = out.file("report_frames.csv");
    frames.open(frames_path);
    frames << "frame,fitted,skip_reason,keypoints_triangulated,median_reproj_px";
    for (const auto& cam : c.cameras) frames << ",reproj_px_" << cam;
    frames << ",mpjpe_to_triangulation_mm\n";
    if (!frames) die(kOutput, frames_path + ": cannot write");
  }
  size_t track(size_t i, bool fitted, int axis) const {
    return cap.cameras.size() + 1 + 6 * i + (fitted ? 3 : 0) + static_cast<size_t>(axis);
  }
};

Report::Report(const Capture& cap, const mvfit_layout* layout, const ReportInputs& inputs, const OutputDir& out)
    : impl_(std::make_unique<Impl>(cap, layout, inputs, out)) {}

Report::~Report() = default;

void Report::add(const FrameResult& r) {
  Impl& m = *impl_;
  const size_t V = m.cap.cameras.size();
  // Stored as float, as the charts and the CSV have always shown them.
  const float reproj = static_cast<float>(r.reproj_px), mpjpe = static_cast<float>(r.mpjpe_tri_mm);
  m.ys.assign(V + 1 + 6 * m.tracked.size(), NAN);
  for (size_t v = 0; v < V; ++v) {
    m.ys[v] = v < r.reproj_cam_px.size() ? static_cast<float>(r.reproj_cam_px[v]) : NAN;
    m.cam_median[v].add(m.ys[v]);
  }
  m.ys[V] = mpjpe;
  for (size_t i = 0; i < m.tracked.size(); ++i)
    for (int c = 0; c < 3; ++c) {
      m.ys[m.track(i, false, c)] = static_cast<float>(r.points3d[3 * m.tracked[i] + c]);
      m.ys[m.track(i, true, c)] = r.fitted ? static_cast<float>(r.model_kp[3 * m.tracked[i] + c]) : NAN;
    }
  if (!r.skip_reason.empty()) {
    if (m.chart.next_bucket() != m.last_mark) m.skipped_x.push_back(static_cast<double>(r.frame));
    m.last_mark = m.chart.next_bucket();
    auto it = m.skipped.find(r.skip_reason);
    if (it == m.skipped.end())
      it = m.skipped.size() < Impl::kReasons ? m.skipped.emplace(r.skip_reason, Impl::Skips()).first
                                              : m.skipped.emplace("(other reasons)", Impl::Skips()).first;
    it->second.count++;
    if (it->second.first.size() < Impl::kListed) it->second.first.push_back(r.frame);
  }
  m.chart.add(static_cast<double>(r.frame), m.ys);
  m.frames << r.frame << "," << (r.fitted ? 1 : 0) << "," << (r.skip_reason.empty() ? "" : csv_quote(r.skip_reason))
           << "," << r.triangulated << "," << fmt(reproj, "%.3f");
  for (size_t v = 0; v < V; ++v) m.frames << "," << fmt(m.ys[v], "%.3f");
  m.frames << "," << fmt(mpjpe, "%.3f") << "\n";
  for (size_t k = 0; k < r.tri.size(); ++k) {
    m.tri_n[k] += r.tri[k].status == MVFIT_TRI_OK;
    if (k < r.kp_err_mm.size() && std::isfinite(r.kp_err_mm[k])) {
      const double e = r.kp_err_mm[k];
      m.err_sum[k] += e, m.err_sq[k] += e * e, m.err_max[k] = std::max(m.err_max[k], e), ++m.err_n[k];
    }
    if (k < r.kp_reproj_px.size() && std::isfinite(r.kp_reproj_px[k])) m.rep_sum[k] += r.kp_reproj_px[k], ++m.rep_n[k];
  }
}

void Report::write(const OutputDir& out, const Summary& s, char up) {
  Impl& m = *impl_;
  const size_t V = m.cap.cameras.size(), K = m.kp_names.size();
  const bool fit = m.in.command != "triangulate";

  m.frames.close();
  if (!m.frames) die(kOutput, m.frames_path + ": cannot write");
  std::vector<double> mean_err(K, NAN), mean_rep(K, NAN);
  {
    const std::string p = out.file("report_keypoints.csv");
    std::ofstream f(p);
    f << "keypoint,frames_triangulated,frames_compared,mean_error_mm,rms_error_mm,max_error_mm,mean_reproj_px\n";
    for (size_t k = 0; k < K; ++k) {
      const double n = static_cast<double>(m.err_n[k]);
      if (m.err_n[k]) mean_err[k] = m.err_sum[k] / n;
      if (m.rep_n[k]) mean_rep[k] = m.rep_sum[k] / static_cast<double>(m.rep_n[k]);
      f << m.kp_names[k] << "," << m.tri_n[k] << "," << m.err_n[k] << "," << fmt(mean_err[k], "%.3f") << ","
        << fmt(m.err_n[k] ? std::sqrt(m.err_sq[k] / n) : NAN, "%.3f") << "," << fmt(m.err_n[k] ? m.err_max[k] : NAN, "%.3f")
        << "," << fmt(mean_rep[k], "%.3f") << "\n";
    }
    if (!f) die(kOutput, p + ": cannot write");
  }

  // The page.
  std::string h = "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>mvfit report</title>\n"
                  "<style>body{font-family:sans-serif;margin:24px;max-width:900px;color:#222}"
                  "table{border-collapse:collapse;margin:8px 0}td,th{border:1px solid #ccc;padding:3px 8px;text-align:left}"
                  "th{background:#f3f3f3}h2{margin-top:28px}.note{color:#666;font-size:90%}</style></head><body>\n";
  h += "<h1>mvfit " + escape_html(m.in.command) + " report</h1>\n<table>\n";
  auto row = [&](const std::string& k, const std::string& v) {
    if (!v.empty()) h += "<tr><th>" + escape_html(k) + "</th><td>" + escape_html(v) + "</td></tr>\n";
  };
  row("mvfit", mvfit_version_string());
  row("calibration", m.in.calib);
  row("keypoints", m.in.keypoints);
  row("layout", m.in.layout);
  row("model", m.in.model);
  row("offsets", m.in.offsets);
  row("markers", m.in.markers);
  if (fit) row("take refinement", m.in.refine ? "on" : "off (--no-refine)");
  row("frames", std::to_string(s.frames) + ": " + std::to_string(s.fitted) + (fit ? " fitted, " : " triangulated, ") +
                    std::to_string(s.skipped) + " skipped");
  if (fit) {
    row("median reprojection error", fmt(s.median_reproj_px) + " px");
    row("median error to the triangulation", fmt(s.median_mpjpe_tri_mm, "%.1f") + " mm");
  }
  row("speed", fmt(s.fps, "%.1f") + " frames/s on " + std::to_string(s.threads) + " threads (" + fmt(s.seconds) + " s)");
  h += "</table>\n";

  const std::vector<double>& skipped_x = m.skipped_x;
  if (fit) {
    h += "<h2>Reprojection error per camera</h2>\n<p class=\"note\">Per frame, the median over its keypoints of the "
         "distance between the fitted keypoints projected into the camera and that camera's detections "
         "(confidence &ge; 0.3). A camera whose line stands above the others is miscalibrated or sees another "
         "person; red ticks mark skipped frames.</p>\n";
    std::vector<Series> ss;
    for (size_t v = 0; v < V; ++v) {
      Series sr{m.cap.cameras[v], palette(v), {}, {}, false};
      m.chart.series(v, sr.x, sr.y);
      ss.push_back(std::move(sr));
    }
    h += svg_lines("Reprojection error per camera", "frame", "px", ss, skipped_x, "skipped");
    h += "<table><tr><th>camera</th><th>keypoint folder</th><th>median over frames (px)</th></tr>\n";
    for (size_t v = 0; v < V; ++v)
      h += "<tr><td>" + escape_html(m.cap.cameras[v]) + "</td><td>" +
           escape_html(v < m.cap.folders.size() ? m.cap.folders[v] : "") + "</td><td>" + fmt(m.cam_median[v].median()) +
           "</td></tr>\n";
    h += "</table>\n";

    h += "<h2>Error per keypoint</h2>\n<p class=\"note\">Mean distance between each fitted keypoint and its "
         "triangulation, and its mean reprojection error, over the frames where both exist. Keypoints that sit "
         "elsewhere on the body than the detector puts them stand out here (docs/offsets.md).</p>\n";
    h += svg_bars("Fitted vs triangulated keypoints: mean distance", "mm", m.kp_names, mean_err, "#1f77b4");
    h += svg_bars("Reprojection error per keypoint: mean", "px", m.kp_names, mean_rep, "#ff7f0e");

    h += "<h2>Fitted against triangulated keypoints</h2>\n";
    Series err{"mean over keypoints", "#1f77b4", {}, {}, false};
    m.chart.series(V, err.x, err.y);
    h += svg_lines("Distance of the fitted keypoints to the triangulation", "frame", "mm", {err}, skipped_x, "skipped");
    if (!m.tracked.empty()) {
      const int axis = up == 'z' ? 2 : 1;
      std::vector<Series> ts;
      for (size_t i = 0; i < m.tracked.size(); ++i) {
        Series t{m.kp_names[m.tracked[i]] + " triangulated", palette(i), {}, {}, true};
        Series f{m.kp_names[m.tracked[i]] + " fitted", palette(i), {}, {}, false};
        m.chart.series(m.track(i, false, axis), t.x, t.y);
        m.chart.series(m.track(i, true, axis), f.x, f.y);
        ts.push_back(std::move(t));
        ts.push_back(std::move(f));
      }
      h += svg_lines(std::string("Height (") + up + ") of wrists and ankles", "frame", "m", ts);
    }
  }

  h += "<h2>Skipped frames</h2>\n";
  if (m.skipped.empty()) {
    h += "<p>None.</p>\n";
  } else {
    h += "<table><tr><th>why</th><th>frames</th><th>which</th></tr>\n";
    for (const auto& [why, sk] : m.skipped) {
      std::string list;
      for (size_t i = 0; i < sk.first.size(); ++i) list += (i ? ", " : "") + std::to_string(sk.first[i]);
      if (sk.count > static_cast<long>(sk.first.size())) list += ", ... (report_frames.csv has them all)";
      h += "<tr><td>" + escape_html(why) + "</td><td>" + std::to_string(sk.count) + "</td><td>" + list + "</td></tr>\n";
    }
    h += "</table>\n";
  }
  h += "<p class=\"note\">The numbers of every chart are in report_frames.csv and report_keypoints.csv.</p>\n"
       "</body></html>\n";
  const std::string p = out.file("report.html");
  std::ofstream f(p);
  f << h;
  if (!f) die(kOutput, p + ": cannot write");
}

}  // namespace mvcli
