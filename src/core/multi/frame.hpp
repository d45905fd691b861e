// One frame of multi-person 2D detections as the association reads it: for
// each view, its people, each K x [x, y, confidence] (pixels), stored view
// after view in one buffer (borrowed, never copied).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "core/common/error.hpp"

namespace mvfit::multi {

struct Frame2D {
  int num_keypoints = 0;
  const double* keypoints = nullptr;  // total() x K x 3
  std::vector<int> first;             // num_views + 1 entries: detections of view v are [first[v], first[v+1])

  int num_views() const { return first.empty() ? 0 : static_cast<int>(first.size()) - 1; }
  int total() const { return first.empty() ? 0 : first.back(); }
  int view_of(int d) const {
    int v = 0;
    while (first[static_cast<size_t>(v) + 1] <= d) ++v;
    return v;
  }
  const double* detection(int d) const { return keypoints + static_cast<size_t>(d) * 3 * static_cast<size_t>(num_keypoints); }

  // From per-view person counts. Throws Errc::inval (a count too large, keypoints NULL with people).
  static Frame2D from_counts(const double* keypoints, const size_t* num_people, size_t num_views, size_t num_keypoints) {
    Frame2D f;
    f.num_keypoints = static_cast<int>(num_keypoints);
    f.keypoints = keypoints;
    f.first.assign(num_views + 1, 0);
    size_t total = 0;
    for (size_t v = 0; v < num_views; ++v) {
      const size_t n = num_people ? num_people[v] : 0;
      if (n > 1000000 || total + n > 1000000)
        fail(Errc::inval, "view " + std::to_string(v) + ": " + std::to_string(n) + " people (at most 10^6 per frame)");
      total += n;
      f.first[v + 1] = static_cast<int>(total);
    }
    if (total > 0 && !keypoints) fail(Errc::inval, "keypoints must not be NULL when people are given");
    return f;
  }
};

}  // namespace mvfit::multi
