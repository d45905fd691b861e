#include "keypoint_offsets.hpp"

#include <cmath>
#include <limits>

#include "metrics.hpp"
#include "report.hpp"

namespace shelf {

namespace {

constexpr double kMinConf = 0.3;

std::string xyz(double x, double y, double z) {
  return fmt("%+.0f", 1000 * x) + ", " + fmt("%+.0f", 1000 * y) + ", " + fmt("%+.0f", 1000 * z);
}

// Offsets of the fitted keypoints towards the triangulated ones: a joint map
// with one entry per keypoint, the triangulation standing in for the truth.
Offsets detection_offsets(const mvfit_model* model, const mvfit_layout* layout, const std::vector<FrameOut>& frames,
                          const std::vector<std::string>& names) {
  std::vector<std::string> refs;
  std::vector<const char*> truth, pts;
  for (const auto& n : names) refs.push_back("keypoint:" + n);
  for (size_t k = 0; k < names.size(); ++k) truth.push_back(names[k].c_str()), pts.push_back(refs[k].c_str());
  mvfit_joint_map* m = nullptr;
  check(mvfit_joint_map_new(&m, "detections", truth.data(), pts.data(), nullptr, names.size()), "map");
  Map map(m);
  std::vector<const FrameOut*> fitted;
  std::vector<const double*> tri;
  for (const FrameOut& fo : frames)
    if (fo.fitted) {
      fitted.push_back(&fo);
      tri.push_back(fo.tri.data());
    }
  // The median: a few gross triangulation errors (a swapped ear) must not move it.
  return learn_from(model, layout, m, fitted, tri, names, true, "detections");
}

}  // namespace

std::string keypoint_offset_table(const mvfit_model* model, const mvfit_layout* layout, const mvfit_rig* rig,
                                  const std::vector<FrameOut>& frames, const std::vector<std::vector<double>>& kp2d) {
  uint32_t K = 0;
  check(mvfit_layout_num_keypoints(&K, layout), "layout");
  size_t V = 0;
  check(mvfit_rig_camera_count(&V, rig), "rig");
  std::vector<std::string> names;
  for (uint32_t k = 0; k < K; ++k) {
    const char* n = nullptr;
    check(mvfit_layout_keypoint_name(&n, layout, k), "layout");
    names.emplace_back(n);
  }
  std::vector<std::vector<double>> fit_px(K), tri_px(K);
  std::vector<Mean3> body(K);
  std::vector<double> px(2 * K), tpx(2 * K);
  for (size_t i = 0; i < frames.size(); ++i) {
    const FrameOut& fo = frames[i];
    if (!fo.fitted) continue;
    const double* kp = fo.points.data() + 72;
    for (uint32_t k = 0; k < K; ++k) body[k].add(in_body_frame(fo.pose, &fo.tri[3 * k], kp + 3 * k).data());
    std::vector<double> fit_pts(kp, kp + 3 * K), tri_pts = fo.tri;
    for (double& x : fit_pts) if (!std::isfinite(x)) x = 0;  // rows skipped below
    for (double& x : tri_pts) if (!std::isfinite(x)) x = 0;
    for (size_t v = 0; v < V; ++v) {
      check(mvfit_rig_project(px.data(), nullptr, rig, v, fit_pts.data(), K), "project");
      check(mvfit_rig_project(tpx.data(), nullptr, rig, v, tri_pts.data(), K), "project");
      for (uint32_t k = 0; k < K; ++k) {
        const double* o = &kp2d[i][(v * K + k) * 3];
        if (!(o[2] >= kMinConf)) continue;
        if (std::isfinite(kp[3 * k])) fit_px[k].push_back(std::hypot(px[2 * k] - o[0], px[2 * k + 1] - o[1]));
        if (std::isfinite(fo.tri[3 * k])) tri_px[k].push_back(std::hypot(tpx[2 * k] - o[0], tpx[2 * k + 1] - o[1]));
      }
    }
  }
  const Offsets off = detection_offsets(model, layout, frames, names);
  // Median 3D distance detection - fitted keypoint, without and with the offset.
  std::vector<std::vector<double>> before(K), after(K);
  for (const FrameOut& fo : frames) {
    if (!fo.fitted) continue;
    std::vector<double> moved(fo.points.size());
    const size_t n = moved.size() / 3;
    check(mvfit_offsets_apply(moved.data(), n, nullptr, off.get(), model, layout, fo.pose, fo.points.data(), n), "apply");
    for (uint32_t k = 0; k < K; ++k) {
      const double* t = &fo.tri[3 * k];
      const double* a = &fo.points[72 + 3 * k];
      const double* b = &moved[72 + 3 * k];
      before[k].push_back(std::hypot(t[0] - a[0], t[1] - a[1], t[2] - a[2]));
      after[k].push_back(std::hypot(t[0] - b[0], t[1] - b[1], t[2] - b[2]));
    }
  }
  Table t({"keypoint", "fitted: median reprojection (px)", "triangulated: median reprojection (px)",
           "detections − fitted, body frame (mean x, y, z mm)", "frame joint",
           "in the frame joint's axes (median x, y, z mm)", "median distance without → with it (mm)"});
  for (uint32_t k = 0; k < K; ++k) {
    mvfit_offset_info info;
    info.version = MVFIT_OFFSET_INFO_VERSION;
    check(mvfit_offsets_get(&info, off.get(), k), "offset");
    const char* fj = "";
    mvfit_model_joint_name(model, info.frame_joint, &fj);
    t.row({names[k], fmt("%.1f", median(fit_px[k])), fmt("%.1f", median(tri_px[k])),
           xyz(body[k].get(0), body[k].get(1), body[k].get(2)), fj,
           info.samples ? xyz(info.offset[0], info.offset[1], info.offset[2]) : "—",
           fmt("%.0f", 1000 * median(before[k])) + " → " + fmt("%.0f", 1000 * median(after[k]))});
  }
  return t.str();
}

}  // namespace shelf
