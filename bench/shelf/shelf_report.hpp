// The Shelf section of docs/BENCHMARKS.md: runs every variant on every actor
// and writes the tables (Markdown).
#pragma once

#include <string>

namespace shelf {

struct ShelfArgs {
  std::string dir;          // the shelf folder
  long max_frames = 100000; // frames of the take used
  long learn_frames = 150;  // offsets learned on actor 0's frames [0, learn_frames)
  bool sweep = true;        // temporal weights chosen by a sweep on the learning frames
  std::string model;        // body model .npz (empty: the embedded default)
};

std::string shelf_report(const ShelfArgs& a);

}  // namespace shelf
