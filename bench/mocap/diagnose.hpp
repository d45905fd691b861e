// bench_mocap --diagnose: where a detector's noise ends up in the fitted body
// (docs/BENCHMARKS.md, "Realistic motion"). For each run: the error per take;
// each 2D observation classed against the exact projection of the detector's
// point (clean, occluded / low confidence, a gross error: outlier or swapped
// view) and whether the triangulation kept it; the triangulated and the fitted
// keypoints' error per keypoint, split by whether a gross error survived; frames
// with a swapped view against the others; and the fitted joints' error split
// into its per-take mean (a bias no smoothing removes) and what moves from
// frame to frame, with what a centred 3- or 5-frame average of the result
// would give (jitter the temporal terms left).
#pragma once

#include <string>
#include <vector>

#include "mocap_bench.hpp"
#include "report.hpp"

namespace bench {

std::string diagnose(const std::vector<Capture>& captures, const RigSpec& rig, const std::vector<VariantRun>& runs);

}  // namespace bench
