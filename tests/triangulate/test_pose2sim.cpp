// Real data: the Pose2Sim demo capture (../shared/data/pose2sim-demo). Four
// cameras, 100 frames of OpenPose BODY_25B detections. Skips when absent.
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "core/common/error.hpp"
#include "core/triangulate/triangulate.hpp"
#include "io/calib/calib.hpp"

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
extern "C" {
#include <cmocka.h>
}

#include "common/shared_data.hpp"

using namespace mvfit;

namespace {

const std::string kDemo = std::string(MVFIT_SHARED_DATA) + "/pose2sim-demo";
constexpr int K = 25, V = 4, F = 100;
enum { NOSE = 0, LSHO = 5, RSHO = 6, LHIP = 11, RHIP = 12, HEADTOP = 18, LHEEL = 21, RHEEL = 24 };

#define NEED_DATA() MVFIT_SKIP_WITHOUT_SHARED_DATA("pose2sim-demo/calibration/Calib_qualisys.toml")

// frame[view][keypoint][x, y, c] of the person with the highest mean confidence
// in each view (the demo has a background person in some frames).
std::vector<double> read_frame(int f) {
  std::vector<double> frame(V * K * 3, 0.0);
  for (int v = 0; v < V; ++v) {
    char path[512];
    std::snprintf(path, sizeof path, "%s/S00_P00_T01_BalancingTrial/pose/cam%02d_json/cam%02d.%04d.json",
                  kDemo.c_str(), v + 1, v + 1, f);
    std::ifstream in(path);
    if (!in) continue;  // a missing file is a missing observation
    const auto j = nlohmann::json::parse(in);
    double best = -1;
    for (const auto& p : j.at("people")) {
      const auto& kp = p.at("pose_keypoints_2d");
      if (kp.size() != K * 3) continue;
      double mean = 0;
      for (int k = 0; k < K; ++k) mean += kp[static_cast<size_t>(3 * k + 2)].get<double>() / K;
      if (mean <= best) continue;
      best = mean;
      for (int k = 0; k < K * 3; ++k) frame[static_cast<size_t>(v * K * 3 + k)] = kp[static_cast<size_t>(k)].get<double>();
    }
  }
  return frame;
}

const std::vector<std::vector<double>>& frames() {
  static std::vector<std::vector<double>> all = [] {
    std::vector<std::vector<double>> a;
    for (int f = 0; f < F; ++f) a.push_back(read_frame(f));
    return a;
  }();
  return all;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? NAN : v[v.size() / 2];
}

struct Stats {
  int frames_ok = 0;        // frames with >= 20 of 25 keypoints triangulated
  long points = 0;
  double median_err = NAN, mean_err = NAN;
};

Stats run_all(const Rig& rig, const TriangulateOptions& o, std::vector<std::vector<TriPoint>>* out = nullptr) {
  Triangulator tri(rig, o);
  Stats s;
  std::vector<double> errs;
  for (const auto& fr : frames()) {
    std::vector<TriPoint> pts(K);
    tri.run(fr.data(), K, pts.data());
    int ok = 0;
    for (const auto& p : pts)
      if (p.status == TriStatus::ok) {
        ++ok;
        errs.push_back(p.reproj_error_px);
      }
    s.frames_ok += ok >= 20;
    if (out) out->push_back(pts);
  }
  s.points = static_cast<long>(errs.size());
  s.median_err = median(errs);
  double sum = 0;
  for (double e : errs) sum += e;
  s.mean_err = sum / static_cast<double>(errs.size());
  return s;
}

// All four cameras load from the TOML and from the .qca and agree. Tolerances:
// the TOML was converted from this .qca (Pose2Sim), so rotations agree to
// rounding (1e-9), translations to 1e-6 m, focal lengths to 1e-3 px and the
// principal point to 0.02 px (the TOML's cx is 1/64 px smaller: a different
// pixel-origin convention in that converter), distortion to 1e-12.
void test_toml_and_qca_agree(void**) {
  NEED_DATA();
  const Rig a = calib::load(kDemo + "/calibration/Calib_qualisys.toml");
  const Rig b = calib::load(kDemo + "/calibration/Calib.qca.txt");
  assert_int_equal(a.size(), 4);
  assert_int_equal(b.size(), 4);
  for (int i = 0; i < 4; ++i) {
    const Camera &p = a[i], &q = b[i];
    assert_string_equal(p.name.c_str(), q.name.c_str());
    assert_int_equal(p.width, 1088);
    assert_int_equal(p.height, 1920);
    assert_int_equal(q.width, p.width);
    assert_int_equal(q.height, p.height);
    assert_true((p.R - q.R).cwiseAbs().maxCoeff() < 1e-9);
    assert_true((p.t - q.t).norm() < 1e-6);
    assert_true((p.centre() - q.centre()).norm() < 1e-6);
    assert_true(std::abs(p.fx - q.fx) < 1e-3 && std::abs(p.fy - q.fy) < 1e-3);
    assert_true(std::abs(p.cx - q.cx) < 0.02 && std::abs(p.cy - q.cy) < 0.02);
    for (int k = 0; k < 8; ++k) assert_true(std::abs(p.dist[static_cast<size_t>(k)] - q.dist[static_cast<size_t>(k)]) < 1e-12);
  }
}

void test_balancing_trial(void**) {
  NEED_DATA();
  const Rig rig = calib::load(kDemo + "/calibration/Calib_qualisys.toml");
  TriangulateOptions o;
  o.robust = false;
  std::vector<std::vector<TriPoint>> pts;
  const Stats plain = run_all(rig, o);
  o.robust = true;
  const Stats rob = run_all(rig, o, &pts);
  std::printf("balancing trial, %d frames: plain %ld points, median reprojection %.2f px (mean %.2f); "
              "robust %ld points, median %.2f px (mean %.2f)\n",
              F, plain.points, plain.median_err, plain.mean_err, rob.points, rob.median_err, rob.mean_err);
  assert_int_equal(plain.frames_ok, F);  // every frame triangulates
  assert_true(rob.frames_ok >= F - 2);
  assert_true(plain.median_err < 15.0);  // OpenPose joints disagree across views by a few cm
  assert_true(rob.median_err < plain.median_err);
  assert_true(rob.median_err < 10.0);

  // Left is on the person's left and the height is plausible, in every frame
  // (robust results: in plain mode a wrong nose detection in one view drags the
  // nose ~1 m off in 7 frames).
  int lr_ok = 0, height_ok = 0, n = 0;
  double hmin = 1e9, hmax = 0;
  for (const auto& f : pts) {
    auto ok = [&](int k) { return f[static_cast<size_t>(k)].status == TriStatus::ok; };
    if (!(ok(NOSE) && ok(LSHO) && ok(RSHO) && ok(HEADTOP) && ok(LHEEL) && ok(RHEEL) && ok(LHIP) && ok(RHIP))) continue;
    ++n;
    auto X = [&](int k) { return f[static_cast<size_t>(k)].X; };
    const Eigen::Vector3d heels = 0.5 * (X(LHEEL) + X(RHEEL));
    const Eigen::Vector3d up = (X(HEADTOP) - heels).normalized();
    const Eigen::Vector3d mid_sho = 0.5 * (X(LSHO) + X(RSHO));
    Eigen::Vector3d fwd = X(NOSE) - mid_sho;
    fwd -= fwd.dot(up) * up;  // facing direction, horizontal
    const Eigen::Vector3d left = up.cross(fwd);  // facing +y with +z up, left is -x
    lr_ok += (X(LSHO) - X(RSHO)).dot(left) > 0 && (X(LHIP) - X(RHIP)).dot(left) > 0;
    const double h = (X(HEADTOP) - heels).norm();
    hmin = std::min(hmin, h);
    hmax = std::max(hmax, h);
    height_ok += h > 1.4 && h < 2.0;
  }
  std::printf("left/right correct in %d of %d frames; head top to heels %.2f..%.2f m\n", lr_ok, n, hmin, hmax);
  assert_true(n >= 85);  // frames where all eight keypoints survive the robust mode
  assert_int_equal(lr_ok, n);
  assert_int_equal(height_ok, n);
}

// Which distortion is right: the .qca's raw coefficients or the TOML's (/64)?
// Reproject the demo's detections with each (same views, same everything else).
void test_qca_distortion_scale(void**) {
  NEED_DATA();
  const Rig div64 = calib::load(kDemo + "/calibration/Calib.qca.txt");
  std::vector<Camera> raw_c = div64.cameras(), none_c = div64.cameras();
  for (auto& c : raw_c)
    for (double& d : c.dist) d *= 64;
  for (auto& c : none_c) {
    c.model = Distortion::none;
    c.dist.fill(0);
  }
  const Rig raw(raw_c), none(none_c);
  TriangulateOptions o;
  o.robust = true;
  const Stats a = run_all(div64, o), b = run_all(raw, o), c = run_all(none, o);
  std::printf("robust, mean / median reprojection: /64 %.4f / %.4f px, raw %.4f / %.4f px, none %.4f / %.4f px\n",
              a.mean_err, a.median_err, b.mean_err, b.median_err, c.mean_err, c.median_err);
  TriangulateOptions p;
  p.robust = false;
  const Stats pa = run_all(div64, p), pb = run_all(raw, p), pc = run_all(none, p);
  std::printf("plain,  mean / median reprojection: /64 %.4f / %.4f px, raw %.4f / %.4f px, none %.4f / %.4f px\n",
              pa.mean_err, pa.median_err, pb.mean_err, pb.median_err, pc.mean_err, pc.median_err);
  // The finding documented in docs/calibration.md: the /64 coefficients fit the
  // detections (slightly) better than the raw ones, in both modes.
  assert_true(a.mean_err < b.mean_err);
  assert_true(pa.mean_err < pb.mean_err);
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_toml_and_qca_agree),
      cmocka_unit_test(test_balancing_trial),
      cmocka_unit_test(test_qca_distortion_scale),
  };
  return mvfit_test_exit(cmocka_run_group_tests(tests, nullptr, nullptr));
}
