// Shared by the fitter's C API suites (test_fit_capi, test_fit_options): the
// default body (g_model, made by the suite's group setup), a hand-made truth,
// a ring of cameras and exact projections of the 24 joints.
#pragma once

#include <cmath>
#include <cstdio>
#include <cstring>
#include <vector>

#include <mvfit/mvfit.h>

// Include after <cmocka.h>.
namespace fit_capi {

inline mvfit_model* g_model = nullptr;

inline int group_setup(void**) { return mvfit_model_new_default(&g_model); }
inline int group_teardown(void**) {
  mvfit_model_free(g_model);
  g_model = nullptr;
  return 0;
}

// A hand-made pose (walking, arms down, yawed) and shape.
inline void truth(double pose[72], double betas[10], double trans[3], double yaw) {
  std::memset(pose, 0, 72 * sizeof(double));
  pose[1] = yaw;
  pose[3 * 1 + 0] = -0.4;   // left hip flexion
  pose[3 * 2 + 0] = 0.25;   // right hip extension
  pose[3 * 4 + 0] = 0.3;    // knees
  pose[3 * 5 + 0] = 0.7;
  pose[3 * 16 + 2] = -1.2;  // arms down
  pose[3 * 17 + 2] = 1.2;
  pose[3 * 18 + 1] = -0.5;  // elbows
  pose[3 * 19 + 1] = 0.4;
  const double b[10] = {0.8, -0.5, 0.3, 0.0, 0.4, -0.2, 0.1, 0.0, -0.3, 0.2};
  std::memcpy(betas, b, sizeof b);
  trans[0] = 0.2;
  trans[1] = 0.0;
  trans[2] = -0.3;
}

inline void joints_of(const double* betas, const double* pose, const double* trans, double out[72]) {
  assert_int_equal(mvfit_model_forward(g_model, betas, 10, pose, trans, nullptr, 0, out, 72), 0);
}

inline double mean_dist(const double* a, const double* b, int n) {
  double s = 0;
  for (int i = 0; i < n; ++i)
    s += std::sqrt(std::pow(a[3 * i] - b[3 * i], 2) + std::pow(a[3 * i + 1] - b[3 * i + 1], 2) +
                   std::pow(a[3 * i + 2] - b[3 * i + 2], 2));
  return s / n;
}

inline mvfit_rig* make_rig(int views) {
  std::vector<mvfit_camera_desc> cams(static_cast<size_t>(views));
  for (int v = 0; v < views; ++v) {
    mvfit_camera_desc& c = cams[v];
    mvfit_camera_desc_init(&c);
    std::snprintf(c.name, sizeof c.name, "cam%d", v);
    c.width = 1920;
    c.height = 1080;
    c.fx = c.fy = 1400;
    c.cx = 960;
    c.cy = 540;
    const double a = 2 * M_PI * v / views + 0.3;
    const double C[3] = {4 * std::sin(a), 1.4, 4 * std::cos(a)};
    double z[3] = {-C[0], 0.9 - C[1], -C[2]};
    const double zn = std::sqrt(z[0] * z[0] + z[1] * z[1] + z[2] * z[2]);
    for (double& q : z) q /= zn;
    // x = (0,-1,0) x z, y = z x x
    double x[3] = {-z[2], 0, z[0]};
    const double xn = std::sqrt(x[0] * x[0] + x[2] * x[2]);
    x[0] /= xn;
    x[2] /= xn;
    const double y[3] = {z[1] * x[2] - z[2] * x[1], z[2] * x[0] - z[0] * x[2], z[0] * x[1] - z[1] * x[0]};
    for (int k = 0; k < 3; ++k) {
      c.rotation[k] = x[k];
      c.rotation[3 + k] = y[k];
      c.rotation[6 + k] = z[k];
    }
    for (int r = 0; r < 3; ++r)
      c.translation[r] = -(c.rotation[3 * r] * C[0] + c.rotation[3 * r + 1] * C[1] + c.rotation[3 * r + 2] * C[2]);
  }
  mvfit_rig* rig = nullptr;
  assert_int_equal(mvfit_rig_new(&rig, cams.data(), cams.size()), 0);
  return rig;
}

// [view][n][x, y, c] for n points (the 24 joints by default), confidence 0.9.
inline std::vector<double> project(mvfit_rig* rig, int views, const double* points, int n = 24) {
  std::vector<double> obs(static_cast<size_t>(views) * n * 3), px(2 * static_cast<size_t>(n));
  for (int v = 0; v < views; ++v) {
    assert_int_equal(mvfit_rig_project(px.data(), nullptr, rig, v, points, n), 0);
    for (int j = 0; j < n; ++j) {
      obs[(v * n + j) * 3 + 0] = px[2 * j];
      obs[(v * n + j) * 3 + 1] = px[2 * j + 1];
      obs[(v * n + j) * 3 + 2] = 0.9;
    }
  }
  return obs;
}

// get_param succeeds and returns exactly want.
inline void expect_param(const mvfit_fitter* f, int id, double want) {
  double v = 0.0;
  assert_int_equal(mvfit_fitter_get_param(&v, f, id), 0);
  assert_true(v == want);
}

}  // namespace fit_capi
