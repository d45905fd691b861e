// Retargeted motion-capture takes as tools/mocap/build.py writes them
// (data/mocap/README.md: names, fps, offsets, pose N x 72, trans N x 3).
#pragma once

#include <array>
#include <string>
#include <vector>

namespace bench {

struct Take {
  std::string name;  // "03_01"
  int fps = 0;
  std::vector<std::array<double, 72>> pose;   // SMPL axis-angle, joint 0 = global orientation
  std::vector<std::array<double, 3>> trans;   // metres
};

// Throws mvfit::Error (io, format, missing, shape) on a bad file.
std::vector<Take> load_takes(const std::string& path);

// Every step-th frame (fps / step), at most max_frames (0: all).
Take resample(const Take& t, int step, int max_frames);

}  // namespace bench
