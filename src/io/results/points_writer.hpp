// Named 3D points per frame as text tables, written frame by frame:
//  - OpenSim's marker file (.trc), its header exactly as OpenSim's
//    TRCFileAdapter reads it (PathFileType, the 8 metadata keys in order,
//    Frame#/Time/names, X1 Y1 Z1 ...), tab-separated, a missing point as three
//    empty fields (OpenSim reads NaN), every row ending in a tab as OpenSim's
//    own writer does so a missing last marker keeps the row's length;
//  - CSV: "frame,time,<name>_x,<name>_y,<name>_z,...", a missing point empty.
#pragma once

#include <memory>
#include <string>
#include <vector>

namespace mvfit::io {

class StreamFile;

enum class PointsFormat { trc = 0, csv = 1 };

struct PointsOptions {
  bool z_up = false;        // a Z-up world written Y-up: (x, y, z) -> (y, z, x), Pose2Sim's TRC axes
  double fps = 30.0;        // time = frame / fps; the TRC's DataRate and CameraRate
  bool millimetres = false; // units: m (default) or mm
};

class PointsWriter {
 public:
  // names: unique, non-empty, without whitespace, commas or quotes (they become
  // column labels). Nothing is written at path before finish().
  PointsWriter(const std::string& path, PointsFormat format, std::vector<std::string> names,
               const PointsOptions& options);
  ~PointsWriter();
  // One row: frame number (strictly increasing) and points [names.size()][3]
  // in metres, a point with any NaN coordinate being missing (Inf is an error).
  void add(int64_t frame, const double* points);
  void finish();  // Errc::inval when no row was added (a TRC needs one)
  int64_t rows() const { return rows_; }
  int64_t last() const { return last_; }  // the last row's frame (rows() > 0)

 private:
  PointsFormat format_;
  std::vector<std::string> names_;
  PointsOptions opt_;
  std::unique_ptr<StreamFile> file_;
  int64_t rows_ = 0, first_ = 0, last_ = 0;
};

}  // namespace mvfit::io
