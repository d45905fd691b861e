#include "io/results/points_writer.hpp"

#include <cmath>
#include <filesystem>
#include <set>

#include "core/common/error.hpp"
#include "io/results/stream_file.hpp"

namespace mvfit::io {

PointsWriter::PointsWriter(const std::string& path, PointsFormat format, std::vector<std::string> names,
                           const PointsOptions& options)
    : format_(format), names_(std::move(names)), opt_(options) {
  if (format != PointsFormat::trc && format != PointsFormat::csv) fail(Errc::inval, "points: unknown format");
  if (names_.empty()) fail(Errc::inval, "points: no point names");
  if (!(opt_.fps > 0) || !std::isfinite(opt_.fps)) fail(Errc::inval, "points: fps must be finite and > 0");
  std::set<std::string> seen;
  for (const auto& n : names_) {
    if (n.empty() || n.find_first_of(" \t\r\n,\"'") != std::string::npos)
      fail(Errc::inval, "points: name '" + n + "' is empty or has whitespace, a comma or a quote");
    if (!seen.insert(n).second) fail(Errc::inval, "points: name '" + n + "' appears twice");
  }
  file_ = std::make_unique<StreamFile>(path);
}

PointsWriter::~PointsWriter() = default;

void PointsWriter::add(int64_t frame, const double* points) {
  if (rows_ > 0 && frame <= last_)
    fail(Errc::inval, "points: frame " + std::to_string(frame) + " after frame " + std::to_string(last_) +
                          " (frames must increase)");
  const double unit = opt_.millimetres ? 1000.0 : 1.0;
  const bool trc = format_ == PointsFormat::trc;
  const char sep = trc ? '\t' : ',';
  std::string line = trc ? std::to_string(frame) + "\t" + strprintf("%.6f", frame / opt_.fps)
                         : std::to_string(frame) + "," + strprintf("%.6f", frame / opt_.fps);
  for (size_t i = 0; i < names_.size(); ++i) {
    const double* p = points + 3 * i;
    bool missing = false;
    for (int c = 0; c < 3; ++c) {
      if (std::isinf(p[c])) fail(Errc::nonfinite, "points: " + names_[i] + " of frame " + std::to_string(frame) + " is infinite");
      missing = missing || std::isnan(p[c]);
    }
    double q[3] = {p[0], p[1], p[2]};
    if (opt_.z_up) q[0] = p[1], q[1] = p[2], q[2] = p[0];
    for (int c = 0; c < 3; ++c) {
      line += sep;
      // 0.1 micrometre in metres, 0.1 micrometre in millimetres.
      if (!missing) line += strprintf(opt_.millimetres ? "%.4f" : "%.7f", q[c] * unit);
    }
  }
  if (trc) line += '\t';  // as OpenSim writes it: a missing last marker keeps the row's length
  line += '\n';
  file_->write(line);
  if (rows_ == 0) first_ = frame;
  last_ = frame;
  ++rows_;
}

void PointsWriter::finish() {
  if (rows_ == 0) fail(Errc::inval, "points: no frame was added");
  std::string h;
  const size_t n = names_.size();
  if (format_ == PointsFormat::trc) {
    const std::string rate = strprintf("%.6g", opt_.fps);
    h = "PathFileType\t4\t(X/Y/Z)\t" + std::filesystem::path(file_->path()).filename().string() + "\n";
    h += "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\n";
    h += rate + "\t" + rate + "\t" + std::to_string(rows_) + "\t" + std::to_string(n) + "\t" +
         (opt_.millimetres ? "mm" : "m") + "\t" + rate + "\t" + std::to_string(first_) + "\t" +
         std::to_string(last_ - first_ + 1) + "\n";
    h += "Frame#\tTime";
    for (const auto& name : names_) h += "\t" + name + "\t\t";
    h += "\t\n\t";
    for (size_t i = 1; i <= n; ++i) h += strprintf("\tX%zu\tY%zu\tZ%zu", i, i, i);
    h += "\t\n\n";
  } else {
    h = "frame,time";
    for (const auto& name : names_) h += "," + name + "_x," + name + "_y," + name + "_z";
    h += "\n";
  }
  file_->finish(h);
}

}  // namespace mvfit::io
