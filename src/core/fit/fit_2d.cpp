#include "core/fit/fit_2d.hpp"

#include <chrono>
#include <cmath>
#include <limits>
#include <string>

#include "core/common/error.hpp"

namespace mvfit::fit {

TriangulateOptions triangulate_options(const FitOptions& o) {
  TriangulateOptions t;
  t.min_confidence = o.min_confidence;
  t.weighted = o.use_confidence;
  t.robust = o.robust_triangulation;
  t.robust_threshold_px = o.robust_threshold_px;
  return t;
}

TriangulatedFrame triangulate_frame(Triangulator& tri, const double* kp, int k) {
  const auto t0 = std::chrono::steady_clock::now();
  // A 2D observation follows triangulate.h's rule: a confidence <= 0 or not
  // finite, or an x/y that is not finite, makes it absent (the Triangulator
  // skips it). Detector output is per view: one odd value in one view must not
  // sink a keypoint the other views see. (3D targets, the caller's own
  // numbers, stay strict: Fitter::fit rejects a NaN with a positive confidence.)
  TriangulatedFrame f;
  f.points = MatX3::Constant(k, 3, std::numeric_limits<double>::quiet_NaN());
  f.conf.assign(static_cast<size_t>(k), 0.0);
  f.view_mask.assign(static_cast<size_t>(k), 0);
  thread_local std::vector<TriPoint> pts;
  pts.resize(static_cast<size_t>(k));
  tri.run(kp, k, pts.data());
  for (int i = 0; i < k; ++i) {
    if (pts[i].status != TriStatus::ok) continue;
    f.points.row(i) = pts[i].X.transpose();
    f.conf[i] = pts[i].confidence;
    f.view_mask[static_cast<size_t>(i)] = pts[i].view_mask;
    ++f.present;
  }
  f.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return f;
}

FitResult fit_2d(Fitter& fitter, Triangulator& tri, const double* kp, int k) {
  if (k != fitter.layout().size())
    fail(Errc::shape, "fit: expected " + std::to_string(fitter.layout().size()) +
                          " keypoints per view (the layout's size), got " + std::to_string(k));
  tri.set_options(triangulate_options(fitter.options()));
  const TriangulatedFrame f = triangulate_frame(tri, kp, k);
  if (f.present < 3)
    fail(Errc::nodata, "fit: only " + std::to_string(f.present) +
                           " keypoints could be triangulated (each needs two views); cannot fit");
  // The reprojection term sees the observations the triangulation used (the
  // views the robust mode kept) of the keypoints it triangulated.
  Observations2D obs;
  const FitOptions& o = fitter.options();
  if (o.stage2.reprojection > 0.0) {
    const int V = tri.num_views();
    obs.num_keypoints = k;
    obs.obs.assign(static_cast<size_t>(3 * V * k), 0.0);
    for (int v = 0; v < V; ++v) obs.cameras.push_back(&tri.camera(v));
    for (int i = 0; i < k; ++i)
      for (int v = 0; v < V; ++v) {
        if (!(f.view_mask[static_cast<size_t>(i)] >> v & 1u)) continue;
        const double* src = kp + (static_cast<size_t>(v) * k + i) * 3;
        double* dst = &obs.obs[(static_cast<size_t>(v) * k + i) * 3];
        dst[0] = src[0];
        dst[1] = src[1];
        dst[2] = src[2];
      }
  }
  FitResult r = fitter.fit(f.points, f.conf, o.stage2.reprojection > 0.0 ? &obs : nullptr);
  r.view_mask = f.view_mask;
  r.triangulation_seconds = f.seconds;
  r.total_seconds += f.seconds;
  return r;
}

}  // namespace mvfit::fit
