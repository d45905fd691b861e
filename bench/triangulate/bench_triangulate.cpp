// Times a frame of 25 keypoints x 4 distorted views (2 px noise, one confident
// 60 px outlier every 5th keypoint so the robust mode has work to do).
// Prints the median and 90th percentile over many frames, per mode.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <random>
#include <vector>

#include "core/triangulate/triangulate.hpp"
#include "mvfit/mvfit.h"
#include "triangulate/synth.hpp"

namespace {

constexpr int K = 25, V = 4, kFrames = 2000, kReps = 20;

std::vector<std::vector<double>> make_frames(const mvfit::Rig& rig) {
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0.0, 2.0);
  std::uniform_real_distribution<double> u(-0.4, 0.4);
  std::vector<std::vector<double>> frames;
  for (int f = 0; f < kFrames; ++f) {
    std::vector<double> fr(V * K * 3);
    for (int k = 0; k < K; ++k) {
      const Eigen::Vector3d X(u(rng), u(rng), 1.0 + 2 * u(rng));
      for (int v = 0; v < V; ++v) {
        Eigen::Vector2d px;
        rig[v].project(X, &px);
        double* o = &fr[static_cast<size_t>((v * K + k) * 3)];
        o[0] = px.x() + noise(rng) + (k % 5 == 0 && v == f % V ? 60.0 : 0.0);
        o[1] = px.y() + noise(rng);
        o[2] = 0.5 + 0.5 * std::abs(u(rng));
      }
    }
    frames.push_back(fr);
  }
  return frames;
}

template <class F>
void report(const char* name, F&& run_frame) {
  std::vector<double> us;
  for (int f = 0; f < kFrames; ++f) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int r = 0; r < kReps; ++r) run_frame(f);
    const auto t1 = std::chrono::steady_clock::now();
    us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count() / kReps);
  }
  std::sort(us.begin(), us.end());
  std::printf("%-28s median %7.2f us/frame, p90 %7.2f us/frame (%d frames x %d reps)\n", name, us[us.size() / 2],
              us[us.size() * 9 / 10], kFrames, kReps);
}

}  // namespace

int main() {
  const mvfit::Rig rig = synth::ring(V);
  const auto frames = make_frames(rig);
  std::printf("triangulation: %d keypoints x %d views per frame, OpenCV 5-coefficient / fisheye / rational lenses\n", K, V);
  std::vector<mvfit::TriPoint> out(K);
  for (int robust = 0; robust < 2; ++robust) {
    mvfit::TriangulateOptions o;
    o.robust = robust != 0;
    mvfit::Triangulator tri(rig, o);
    report(robust ? "core, robust" : "core, plain", [&](int f) { tri.run(frames[static_cast<size_t>(f)].data(), K, out.data()); });
  }
  // The same through the C API's reusable handle.
  std::vector<mvfit_camera_desc> descs(V);
  for (int v = 0; v < V; ++v) {
    const mvfit::Camera& c = rig[v];
    mvfit_camera_desc_init(&descs[static_cast<size_t>(v)]);
    mvfit_camera_desc& d = descs[static_cast<size_t>(v)];
    std::snprintf(d.name, sizeof d.name, "%s", c.name.c_str());
    d.width = c.width; d.height = c.height;
    d.fx = c.fx; d.fy = c.fy; d.cx = c.cx; d.cy = c.cy; d.skew = c.skew;
    d.distortion_model = static_cast<int32_t>(c.model);
    for (int i = 0; i < 8; ++i) d.distortion[i] = c.dist[static_cast<size_t>(i)];
    for (int i = 0; i < 9; ++i) d.rotation[i] = c.R(i / 3, i % 3);
    for (int i = 0; i < 3; ++i) d.translation[i] = c.t(i);
  }
  mvfit_rig* crig = nullptr;
  if (mvfit_rig_new(&crig, descs.data(), V) != MVFIT_OK) {
    std::fprintf(stderr, "mvfit_rig_new: %s\n", mvfit_error_last()->message);
    return 1;
  }
  std::vector<double> pts(3 * K);
  std::vector<mvfit_triangulated_info> info(K);
  for (int robust = 0; robust < 2; ++robust) {
    mvfit_triangulate_options o = MVFIT_TRIANGULATE_OPTIONS_INIT;
    o.robust = robust;
    mvfit_triangulator* tri = nullptr;
    mvfit_triangulator_new(&tri, crig, &o);
    report(robust ? "C API handle, robust" : "C API handle, plain", [&](int f) {
      mvfit_triangulator_run(pts.data(), info.data(), K, tri, frames[static_cast<size_t>(f)].data(), V, K);
    });
    mvfit_triangulator_free(tri);
  }
  mvfit_rig_free(crig);
  return 0;
}
