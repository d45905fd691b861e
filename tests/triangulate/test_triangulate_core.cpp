// White-box tests of mvfit::Triangulator on synthetic rigs.
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <new>
#include <random>
#include <vector>

#include "core/common/error.hpp"
#include "core/triangulate/triangulate.hpp"
#include "synth.hpp"

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
extern "C" {
#include <cmocka.h>
}

// Counts heap allocations so the test can check that run() makes none.
static std::atomic<long> g_allocs{0};
void* operator new(std::size_t n) {
  ++g_allocs;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

using namespace mvfit;

namespace {

// Observations [view][3] of X in every camera of the rig (confidence c).
std::vector<double> observe(const Rig& rig, const Eigen::Vector3d& X, double c = 0.9) {
  std::vector<double> obs;
  for (const Camera& cam : rig.cameras()) {
    Eigen::Vector2d px;
    assert_true(cam.project(X, &px));
    obs.insert(obs.end(), {px.x(), px.y(), c});
  }
  return obs;
}

void test_noise_free_2_to_8_views(void**) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  for (int V = 2; V <= 8; ++V) {
    const Rig rig = synth::ring(V);
    Triangulator tri(rig);
    double worst = 0;
    for (int i = 0; i < 200; ++i) {
      const Eigen::Vector3d X(u(rng), u(rng), 1.0 + 2 * u(rng));
      const auto obs = observe(rig, X);
      const TriPoint p = tri.triangulate_keypoint(obs.data(), 3);
      assert_int_equal(static_cast<int>(p.status), static_cast<int>(TriStatus::ok));
      assert_int_equal(p.views_used, V);
      assert_true(p.view_mask == (uint64_t{1} << V) - 1);
      assert_true(std::abs(p.confidence - 0.9) < 1e-12);
      assert_true(p.reproj_error_px < 1e-6);
      worst = std::max(worst, (p.X - X).norm());
    }
    std::printf("%d views: worst error %.3g m\n", V, worst);
    assert_true(worst < 1e-6);
  }
}

void test_missing_stays_missing(void**) {
  const Rig rig = synth::ring(4);
  Triangulator tri(rig);
  auto obs = observe(rig, Eigen::Vector3d(0.1, 0.2, 1.0));
  for (int v = 1; v < 4; ++v) obs[3 * v + 2] = 0;  // only view 0 left
  TriPoint p = tri.triangulate_keypoint(obs.data(), 3);
  assert_int_equal(static_cast<int>(p.status), static_cast<int>(TriStatus::missing));
  assert_true(std::isnan(p.X.x()) && std::isnan(p.X.y()) && std::isnan(p.X.z()));
  assert_true(std::isnan(p.reproj_error_px));
  assert_int_equal(p.views_used, 1);
  // Below min_confidence, NaN coordinates and NaN confidence are absent too.
  obs = observe(rig, Eigen::Vector3d(0.1, 0.2, 1.0), 0.01);
  obs[3 * 1] = NAN;
  obs[3 * 2 + 2] = NAN;
  TriangulateOptions o;
  o.min_confidence = 0.02;
  tri.set_options(o);
  p = tri.triangulate_keypoint(obs.data(), 3);
  assert_int_equal(static_cast<int>(p.status), static_cast<int>(TriStatus::missing));
  o.min_confidence = 0.0;
  o.min_views = 3;
  tri.set_options(o);
  p = tri.triangulate_keypoint(obs.data(), 3);  // views 0 and 3 only, 3 required
  assert_int_equal(static_cast<int>(p.status), static_cast<int>(TriStatus::missing));
  assert_int_equal(p.views_used, 2);
}

void test_degenerate_one_centre(void**) {
  // Two cameras at the same place, looking in different directions.
  Rig rig;
  rig.add(synth::look_at(Eigen::Vector3d(4, 0, 1.5), Eigen::Vector3d(0, 0, 1), "a", 0));
  rig.add(synth::look_at(Eigen::Vector3d(4, 0, 1.5), Eigen::Vector3d(0, 0.8, 1.2), "b", 1));
  Triangulator tri(rig);
  const auto obs = observe(rig, Eigen::Vector3d(0.2, 0.3, 1.1));
  const TriPoint p = tri.triangulate_keypoint(obs.data(), 3);
  assert_int_equal(static_cast<int>(p.status), static_cast<int>(TriStatus::degenerate));
  assert_true(std::isnan(p.X.x()));
}

void test_degenerate_coincident_rays(void**) {
  // The point lies on the line through both centres: the rays coincide.
  Rig rig;
  rig.add(synth::look_at(Eigen::Vector3d(4, 0, 1.0), Eigen::Vector3d(0, 0, 1), "a", 0));
  rig.add(synth::look_at(Eigen::Vector3d(6, 0, 1.0), Eigen::Vector3d(0, 0, 1), "b", 2));
  Triangulator tri(rig);
  auto obs = observe(rig, Eigen::Vector3d(0, 0, 1.0));
  TriPoint p = tri.triangulate_keypoint(obs.data(), 3);
  assert_int_equal(static_cast<int>(p.status), static_cast<int>(TriStatus::degenerate));
  // Near-parallel (0.3 degree apart) is flagged too, with the default 1 degree.
  obs = observe(rig, Eigen::Vector3d(0, 0.06, 1.0));
  p = tri.triangulate_keypoint(obs.data(), 3);
  assert_int_equal(static_cast<int>(p.status), static_cast<int>(TriStatus::degenerate));
  TriangulateOptions o;
  o.min_ray_angle_deg = 0.1;  // and accepted when the caller allows it
  tri.set_options(o);
  p = tri.triangulate_keypoint(obs.data(), 3);
  assert_int_equal(static_cast<int>(p.status), static_cast<int>(TriStatus::ok));
  assert_true((p.X - Eigen::Vector3d(0, 0.06, 1.0)).norm() < 1e-6);
}

void test_behind_camera(void**) {
  // Observations consistent with a point behind camera 1 (its mirror image
  // through the centre projects to the same pixel): the algebra is satisfied,
  // the geometry is not.
  const Rig rig = synth::ring(3);
  TriangulateOptions plain;
  plain.robust = false;
  Triangulator tri(rig, plain);
  const Eigen::Vector3d X = rig[1].centre() + 1.5 * (rig[1].centre() - Eigen::Vector3d(0, 0, 1.0)).normalized();
  std::vector<double> obs;
  for (const Camera& cam : rig.cameras()) {
    const Eigen::Vector3d Xc = cam.to_camera(X);
    const Eigen::Vector2d px = cam.normalized_to_pixel(Eigen::Vector2d(Xc.x() / Xc.z(), Xc.y() / Xc.z()));
    obs.insert(obs.end(), {px.x(), px.y(), 0.9});
  }
  assert_true(rig[1].to_camera(X).z() < 0);
  const TriPoint p = tri.triangulate_keypoint(obs.data(), 3);
  assert_int_equal(static_cast<int>(p.status), static_cast<int>(TriStatus::behind_camera));
  assert_true(std::isnan(p.X.x()));
  // The robust mode (the default) drops the view the point is behind and keeps
  // the two that see it in front.
  Triangulator rob(rig);
  const TriPoint q = rob.triangulate_keypoint(obs.data(), 3);
  assert_int_equal(static_cast<int>(q.status), static_cast<int>(TriStatus::ok));
  assert_int_equal(static_cast<int>(q.view_mask), 0x5);
  assert_true((q.X - X).norm() < 1e-6);
}

// 2 px Gaussian noise per coordinate, 4 views on a ring of radius 4 m, f = 1200 px.
// Derivation of the bound: one view constrains the two directions across its
// ray with sigma_lat = sigma_px * depth / f = 2 * 4 / 1200 = 6.7 mm. With four
// views 90 degrees apart, each horizontal axis is seen across by two views
// (6.7 / sqrt 2 = 4.7 mm) and the vertical by all four (6.7 / 2 = 3.3 mm), so
// the expected RMS 3D error is sqrt(4.7^2 + 4.7^2 + 3.3^2) = 7.5 mm and the mean
// of the norm about 0.92 of that, 6.9 mm. Points off-centre and the lens make
// depths vary by +-15 %; the DLT is close to optimal for this geometry. Bound:
// mean < 1.3 x 7.5 mm = 9.8 mm; and > 0.5 x 6.9 mm so the noise is really there.
void test_noise_4_views(void**) {
  const Rig rig = synth::ring(4);
  Triangulator tri(rig);
  std::mt19937 rng(7);
  std::normal_distribution<double> n(0.0, 2.0);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  double sum = 0;
  const int N = 4000;
  for (int i = 0; i < N; ++i) {
    const Eigen::Vector3d X(u(rng), u(rng), 1.0 + u(rng));
    auto obs = observe(rig, X);
    for (int v = 0; v < 4; ++v) {
      obs[3 * v] += n(rng);
      obs[3 * v + 1] += n(rng);
    }
    const TriPoint p = tri.triangulate_keypoint(obs.data(), 3);
    assert_int_equal(static_cast<int>(p.status), static_cast<int>(TriStatus::ok));
    sum += (p.X - X).norm();
  }
  const double mean = sum / N;
  std::printf("2 px noise, 4 views: mean 3D error %.2f mm (bound 9.8 mm)\n", mean * 1e3);
  assert_true(mean < 9.8e-3);
  assert_true(mean > 0.5 * 6.9e-3);
}

// Paper Fig. 1: a view displaced by 50 px moves the point much less when its
// confidence is low.
double shift_with_confidence(Triangulator& tri, const Rig& rig, double c) {
  const Eigen::Vector3d X(0.1, -0.1, 1.2);
  auto obs = observe(rig, X, 0.9);
  obs[0] += 50.0;
  obs[2] = c;
  const TriPoint p = tri.triangulate_keypoint(obs.data(), 3);
  assert_int_equal(static_cast<int>(p.status), static_cast<int>(TriStatus::ok));
  return (p.X - X).norm();
}

void test_confidence_weighting(void**) {
  const Rig rig = synth::ring(4);
  TriangulateOptions plain;
  plain.robust = false;  // the weighting itself, not the robust mode dropping the 50 px view
  Triangulator tri(rig, plain);
  const double lo = shift_with_confidence(tri, rig, 0.1), hi = shift_with_confidence(tri, rig, 0.9);
  std::printf("50 px displaced view: shift %.2f mm at confidence 0.1, %.2f mm at 0.9\n", lo * 1e3, hi * 1e3);
  // Weights enter A^T A squared: influence ~ 0.01 / (0.01 + 3 * 0.81) vs 1/4.
  assert_true(hi > 5e-3);
  assert_true(lo < 0.1 * hi);
  // The unweighted ablation treats both alike.
  TriangulateOptions o = plain;
  o.weighted = false;
  tri.set_options(o);
  const double ulo = shift_with_confidence(tri, rig, 0.1), uhi = shift_with_confidence(tri, rig, 0.9);
  assert_true(std::abs(ulo - uhi) < 1e-9);
  assert_true(std::abs(uhi - hi) < 1e-9);
}

void test_robust_rejects_outlier(void**) {
  const Rig rig = synth::ring(4);
  TriangulateOptions plain_opts;
  plain_opts.robust = false;  // the default is robust: compare against the plain DLT
  Triangulator tri(rig, plain_opts);
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  const Eigen::Vector3d X(-0.2, 0.15, 0.9);
  auto obs = observe(rig, X, 0.9);
  for (int v = 0; v < 4; ++v) {
    obs[3 * v] += n(rng);
    obs[3 * v + 1] += n(rng);
  }
  obs[3 * 2] += 80.0;  // a confident 80 px outlier in view 2
  obs[3 * 2 + 2] = 0.95;
  const TriPoint plain = tri.triangulate_keypoint(obs.data(), 3);
  TriangulateOptions o;
  o.robust = true;
  tri.set_options(o);
  const TriPoint rob = tri.triangulate_keypoint(obs.data(), 3);
  std::printf("80 px outlier: plain error %.1f mm (%.1f px), robust %.2f mm (%.2f px), mask %#llx\n",
              (plain.X - X).norm() * 1e3, plain.reproj_error_px, (rob.X - X).norm() * 1e3, rob.reproj_error_px,
              static_cast<unsigned long long>(rob.view_mask));
  assert_int_equal(static_cast<int>(rob.status), static_cast<int>(TriStatus::ok));
  assert_true(rob.view_mask == 0xB);  // views 0, 1, 3
  assert_int_equal(rob.views_used, 3);
  assert_true((rob.X - X).norm() < 5e-3);
  assert_true((plain.X - X).norm() > 4 * (rob.X - X).norm());
  // Two views that disagree beyond the threshold cannot be arbitrated.
  o.min_views = 2;
  tri.set_options(o);
  std::vector<double> two = observe(rig, X, 0.9);
  two[3 * 1 + 2] = 0;
  two[3 * 3 + 2] = 0;
  two[0] += 100;
  const TriPoint bad = tri.triangulate_keypoint(two.data(), 3);
  assert_int_equal(static_cast<int>(bad.status), static_cast<int>(TriStatus::inconsistent));
  assert_true(std::isnan(bad.X.x()));
}

void test_run_frame_no_allocation(void**) {
  const Rig rig = synth::ring(4);
  TriangulateOptions o;
  o.robust = true;
  Triangulator tri(rig, o);
  const int K = 25;
  std::vector<double> frame(4 * K * 3);
  std::vector<Eigen::Vector3d> truth;
  for (int k = 0; k < K; ++k) {
    truth.emplace_back(0.02 * k - 0.25, 0.01 * k, 0.2 + 0.06 * k);
    const auto obs = observe(rig, truth.back());
    for (int v = 0; v < 4; ++v)
      for (int c = 0; c < 3; ++c) frame[static_cast<size_t>((v * K + k) * 3 + c)] = obs[static_cast<size_t>(3 * v + c)];
  }
  frame[(2 * K + 7) * 3 + 2] = 0;  // keypoint 7 unseen in view 2
  std::vector<TriPoint> out(K);
  const long before = g_allocs.load();
  tri.run(frame.data(), K, out.data());
  const long allocs = g_allocs.load() - before;
  assert_int_equal(allocs, 0);
  for (int k = 0; k < K; ++k) {
    assert_int_equal(static_cast<int>(out[static_cast<size_t>(k)].status), 0);
    assert_true((out[static_cast<size_t>(k)].X - truth[static_cast<size_t>(k)]).norm() < 1e-6);
  }
  assert_int_equal(out[7].views_used, 3);
  assert_true(out[7].view_mask == 0xB);
}

void test_options_validated(void**) {
  const Rig rig = synth::ring(2);
  TriangulateOptions o;
  o.min_views = 1;
  try {
    Triangulator t(rig, o);
    fail_msg("min_views 1 accepted");
  } catch (const Error& e) {
    assert_int_equal(static_cast<int>(e.code()), static_cast<int>(Errc::inval));
  }
  try {
    Triangulator t{Rig()};
    fail_msg("empty rig accepted");
  } catch (const Error& e) {
    assert_int_equal(static_cast<int>(e.code()), static_cast<int>(Errc::inval));
  }
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_noise_free_2_to_8_views), cmocka_unit_test(test_missing_stays_missing),
      cmocka_unit_test(test_degenerate_one_centre),   cmocka_unit_test(test_degenerate_coincident_rays),
      cmocka_unit_test(test_behind_camera),           cmocka_unit_test(test_noise_4_views),
      cmocka_unit_test(test_confidence_weighting),    cmocka_unit_test(test_robust_rejects_outlier),
      cmocka_unit_test(test_run_frame_no_allocation), cmocka_unit_test(test_options_validated),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
