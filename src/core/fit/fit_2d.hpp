// Fitting from multi-view 2D keypoints: confidence-weighted triangulation
// (core/triangulate, robust mode optional), then Fitter::fit on the result.
#pragma once

#include <cstdint>
#include <vector>

#include "core/fit/fitter.hpp"
#include "core/triangulate/triangulate.hpp"

namespace mvfit::fit {

struct TriangulatedFrame {
  MatX3 points;               // K x 3 (NaN where missing)
  std::vector<double> conf;   // K, 0 where missing
  std::vector<uint64_t> view_mask;  // K: views the triangulation used (bit v)
  int present = 0;
  double seconds = 0.0;
};

// The triangulator's options from the fitter's (confidence weighting, robust
// mode, thresholds).
TriangulateOptions triangulate_options(const FitOptions& o);

// keypoints: [view][keypoint][x, y, c] for tri.num_views() views and
// num_keypoints keypoints. An observation with a confidence <= 0 or not finite,
// or a non-finite x/y, is absent in its view (as in mvfit_triangulate).
TriangulatedFrame triangulate_frame(Triangulator& tri, const double* keypoints, int num_keypoints);

// Triangulates, then fits. Throws like Fitter::fit (nodata when fewer than 3
// keypoints are seen by two views, e.g. with one camera).
FitResult fit_2d(Fitter& fitter, Triangulator& tri, const double* keypoints, int num_keypoints);

}  // namespace mvfit::fit
