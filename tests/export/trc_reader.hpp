// An independent reader of OpenSim marker files (.trc) for the tests, checking
// what OpenSim's TRCFileAdapter checks (opensim-core, OpenSim/Common): line 1
// starts with PathFileType; line 2 holds exactly DataRate CameraRate NumFrames
// NumMarkers Units OrigDataRate OrigDataStartFrame OrigNumFrames; line 4 holds
// Frame#, Time and NumMarkers labels; line 5 X1 Y1 Z1 ... in order; blank lines
// before the data are skipped; each data row, split at tabs keeping empty
// fields (a trailing tab adds none), has 2 + 3 * NumMarkers fields; an empty
// field reads as NaN.
#pragma once

#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace trctest {

struct Trc {
  std::map<std::string, std::string> meta;
  std::vector<std::string> markers;
  std::vector<long> frame;
  std::vector<double> time;
  std::vector<std::vector<double>> data;  // per row: 3 * markers, NaN where empty
};

// Splits at any of delims; drop_empty as OpenSim's header lines do.
inline std::vector<std::string> split(const std::string& s, const std::string& delims, bool drop_empty) {
  std::vector<std::string> out;
  size_t start = 0, end;
  while ((end = s.find_first_of(delims, start)) != std::string::npos) {
    out.push_back(s.substr(start, end - start));
    start = end + 1;
  }
  if (s.size() > start) out.push_back(s.substr(start));
  if (drop_empty) {
    std::vector<std::string> kept;
    for (auto& t : out)
      if (!t.empty()) kept.push_back(t);
    return kept;
  }
  return out;
}

inline Trc read_trc(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot read");
  std::string line;
  auto next = [&]() {
    if (!std::getline(in, line)) throw std::runtime_error("unexpected end of file");
    return line;
  };
  Trc t;
  if (split(next(), " \t\r", true).at(0) != "PathFileType") throw std::runtime_error("no PathFileType");
  const std::vector<std::string> keys = split(next(), "\t\r", true), values = split(next(), "\t\r", true);
  const std::vector<std::string> want{"DataRate", "CameraRate", "NumFrames", "NumMarkers", "Units", "OrigDataRate",
                                      "OrigDataStartFrame", "OrigNumFrames"};
  if (keys != want) throw std::runtime_error("metadata keys differ from OpenSim's");
  if (values.size() != keys.size()) throw std::runtime_error("metadata values and keys differ in number");
  for (size_t i = 0; i < keys.size(); ++i) t.meta[keys[i]] = values[i];
  const size_t n = std::stoul(t.meta["NumMarkers"]);
  std::vector<std::string> labels = split(next(), "\t\r", true);
  if (labels.size() != n + 2 || labels[0] != "Frame#" || labels[1] != "Time")
    throw std::runtime_error("column labels: expected Frame#, Time and " + std::to_string(n) + " markers");
  t.markers.assign(labels.begin() + 2, labels.end());
  const std::vector<std::string> xyz = split(next(), "\t\r", true);
  for (size_t i = 1; i <= n; ++i)
    for (size_t c = 0; c < 3; ++c)
      if (xyz.at(3 * (i - 1) + c) != std::string(1, "XYZ"[c]) + std::to_string(i))
        throw std::runtime_error("component labels differ from X1 Y1 Z1 ...");
  bool data = false;
  while (std::getline(in, line)) {
    std::vector<std::string> row = split(line, "\t\r", false);
    if (!data && (row.empty() || row[0].empty())) continue;  // blank lines before the data
    if (row.empty()) break;                                  // a blank line ends the data
    data = true;
    if (row.size() != 2 + 3 * n)
      throw std::runtime_error("a row has " + std::to_string(row.size()) + " fields, expected " + std::to_string(2 + 3 * n));
    t.frame.push_back(std::stol(row[0]));
    t.time.push_back(std::stod(row[1]));
    std::vector<double> v(3 * n);
    for (size_t i = 0; i < 3 * n; ++i)
      v[i] = row[2 + i].empty() ? std::numeric_limits<double>::quiet_NaN() : std::stod(row[2 + i]);
    t.data.push_back(v);
  }
  if (t.data.size() != std::stoul(t.meta["NumFrames"])) throw std::runtime_error("NumFrames differs from the rows");
  return t;
}

}  // namespace trctest
