// White-box tests of mvfit::Camera: projection Jacobians against finite
// differences, undistortion round trips over the whole image, Rodrigues.
#include <cmath>
#include <cstdio>
#include <vector>

#include "core/camera/rig.hpp"
#include "core/camera/rotation.hpp"
#include "core/common/error.hpp"

// cmocka last: its fail() macro would clash with mvfit::fail.
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
extern "C" {
#include <cmocka.h>
}

using namespace mvfit;

namespace {

Camera base(int w, int h, double f) {
  Camera c;
  c.name = "c";
  c.width = w;
  c.height = h;
  c.fx = f;
  c.fy = f * 1.002;
  c.cx = w / 2.0 + 3.7;
  c.cy = h / 2.0 - 5.1;
  c.R = rodrigues_to_matrix(Eigen::Vector3d(0.1, -0.2, 0.05));
  c.t = Eigen::Vector3d(0.1, -0.05, 3.0);
  return c;
}

// Distortion sets covering every model, each invertible over its image.
std::vector<Camera> cameras() {
  std::vector<Camera> out;
  Camera c = base(1088, 1920, 1680);  // the Pose2Sim demo's geometry, no distortion
  out.push_back(c);
  c.model = Distortion::opencv;  // Qualisys raw coefficients, 4 terms
  c.dist = {-0.046183, 0.139983, 0.000608, 0.00069, 0, 0, 0, 0};
  out.push_back(c);
  c = base(1920, 1080, 1000);  // strong barrel, 5 terms, skew
  c.skew = 0.8;
  c.model = Distortion::opencv;
  c.dist = {-0.28, 0.09, 0.001, -0.0015, -0.012, 0, 0, 0};
  out.push_back(c);
  c = base(1280, 800, 700);  // rational model, 8 terms
  c.model = Distortion::opencv;
  c.dist = {0.8, -0.1, 0.0005, 0.0003, 0.02, 1.1, 0.05, 0.01};
  out.push_back(c);
  c = base(1280, 1024, 780);  // fisheye, ~120 degree diagonal field of view
  c.model = Distortion::fisheye;
  c.dist = {0.02, -0.005, 0.001, -0.0002, 0, 0, 0, 0};
  out.push_back(c);
  return out;
}

void test_projection_jacobian(void**) {
  for (const Camera& c : cameras()) {
    validate(c);
    for (int i = 0; i < 50; ++i) {
      // Points in front of the camera, spread over the field of view.
      const Eigen::Vector3d Xc(std::sin(i * 1.3) * 1.2, std::cos(i * 0.7) * 1.5, 2.0 + 0.05 * i);
      const Eigen::Vector3d X = c.R.transpose() * (Xc - c.t);
      Eigen::Vector2d px;
      Mat23 J;
      assert_true(c.project(X, &px, &J));
      for (int k = 0; k < 3; ++k) {
        const double h = 1e-6;
        Eigen::Vector3d a = X, b = X;
        a(k) += h;
        b(k) -= h;
        Eigen::Vector2d pa, pb;
        assert_true(c.project(a, &pa));
        assert_true(c.project(b, &pb));
        const Eigen::Vector2d fd = (pa - pb) / (2 * h);
        const double err = (fd - J.col(k)).norm() / std::max(1.0, J.col(k).norm());
        if (err > 1e-6) fail_msg("camera %d, point %d, axis %d: |J - fd| / |J| = %g", static_cast<int>(c.model), i, k, err);
      }
    }
  }
}

void test_distortion_jacobian(void**) {
  for (const Camera& c : cameras()) {
    for (int i = 0; i < 40; ++i) {
      const Eigen::Vector2d x(0.6 * std::sin(i * 0.9), 0.5 * std::cos(i * 1.7));
      Eigen::Matrix2d J;
      c.distort(x, &J);
      for (int k = 0; k < 2; ++k) {
        const double h = 1e-7;
        Eigen::Vector2d a = x, b = x;
        a(k) += h;
        b(k) -= h;
        const Eigen::Vector2d fd = (c.distort(a) - c.distort(b)) / (2 * h);
        assert_true((fd - J.col(k)).norm() < 1e-6 * std::max(1.0, J.col(k).norm()));
      }
    }
  }
}

void test_behind_camera_not_projected(void**) {
  const Camera c = cameras()[1];
  Eigen::Vector2d px;
  assert_false(c.project(c.R.transpose() * (Eigen::Vector3d(0.1, 0.1, -1.0) - c.t), &px));
}

// Every pixel of a grid covering the image (edges and corners included)
// undistorts, and re-distorting gives the pixel back to < 1e-6 px.
void test_undistort_round_trip(void**) {
  for (const Camera& c : cameras()) {
    double worst = 0;
    int n = 0;
    const int steps = 64;
    for (int iy = 0; iy <= steps; ++iy)
      for (int ix = 0; ix <= steps; ++ix) {
        const Eigen::Vector2d px(-0.5 + (c.width) * ix / double(steps), -0.5 + (c.height) * iy / double(steps));
        Eigen::Vector2d xn;
        if (!c.undistort(px, &xn)) fail_msg("model %d: pixel (%g, %g) did not undistort", static_cast<int>(c.model), px.x(), px.y());
        worst = std::max(worst, (c.normalized_to_pixel(xn) - px).norm());
        ++n;
      }
    std::printf("model %d, %dx%d: %d pixels, worst round trip %.3g px\n", static_cast<int>(c.model), c.width, c.height, n, worst);
    assert_true(worst < 1e-6);
  }
}

// OpenCV's cv::undistortPoints default (5 fixed-point iterations) falls short of
// 1e-6 px in the corners of a strongly distorted image; ours does not. This
// documents why Newton is used (and that the test above is not trivial).
void test_fixed_point_would_not_do(void**) {
  const Camera c = cameras()[2];
  const Eigen::Vector2d px(0, 0);  // a corner
  const Eigen::Vector2d target = c.from_pixel(px);
  Eigen::Vector2d x = target;
  const auto& d = c.dist;
  for (int it = 0; it < 5; ++it) {  // OpenCV's iteration (cvUndistortPointsInternal)
    const double r2 = x.squaredNorm();
    const double icdist = 1 / (1 + ((d[4] * r2 + d[1]) * r2 + d[0]) * r2);
    const double dx = 2 * d[2] * x.x() * x.y() + d[3] * (r2 + 2 * x.x() * x.x());
    const double dy = d[2] * (r2 + 2 * x.y() * x.y()) + 2 * d[3] * x.x() * x.y();
    x = Eigen::Vector2d((target.x() - dx) * icdist, (target.y() - dy) * icdist);
  }
  const double fixed_err = (c.normalized_to_pixel(x) - px).norm();
  Eigen::Vector2d xn;
  assert_true(c.undistort(px, &xn));
  std::printf("corner: 5 fixed-point iterations %.3g px, Newton %.3g px\n", fixed_err,
              (c.normalized_to_pixel(xn) - px).norm());
  assert_true(fixed_err > 1e-6);
  assert_true((c.normalized_to_pixel(xn) - px).norm() < 1e-9);
}

void test_rodrigues(void**) {
  const Eigen::Vector3d rs[] = {{0, 0, 0}, {1e-10, -2e-10, 3e-11}, {1e-5, 2e-5, -1e-5}, {0.3, -1.2, 0.4},
                                {M_PI - 1e-9, 0, 0}, {0, 0, M_PI}, {1.6882754799999993, 1.0483220499999997, -0.41955852000000016}};
  for (const auto& r : rs) {
    const Eigen::Matrix3d R = rodrigues_to_matrix(r);
    assert_true(is_rotation(R, 1e-12));
    const Eigen::Matrix3d R2 = rodrigues_to_matrix(matrix_to_rodrigues(R));
    assert_true((R - R2).cwiseAbs().maxCoeff() < 1e-12);
    if (r.norm() < M_PI - 1e-6) assert_true((matrix_to_rodrigues(R) - r).norm() < 1e-12);
  }
  // Against the closed form for a rotation about z.
  const Eigen::Matrix3d Rz = rodrigues_to_matrix(Eigen::Vector3d(0, 0, 0.5));
  assert_true(std::abs(Rz(0, 0) - std::cos(0.5)) < 1e-15 && std::abs(Rz(1, 0) - std::sin(0.5)) < 1e-15);
}

void test_centre(void**) {
  const Camera c = cameras()[0];
  assert_true(c.to_camera(c.centre()).norm() < 1e-14);
}

void expect(Errc code, const Camera& c) {
  try {
    validate(c);
    fail_msg("validate accepted a bad camera");
  } catch (const Error& e) {
    assert_int_equal(static_cast<int>(e.code()), static_cast<int>(code));
  }
}

void test_validate(void**) {
  Camera c = cameras()[1];
  Camera b = c;
  b.fx = 0;
  expect(Errc::inval, b);
  b = c;
  b.cy = NAN;
  expect(Errc::nonfinite, b);
  b = c;
  b.R(0, 0) = 1.1;
  expect(Errc::inval, b);
  b = c;
  b.R = -b.R;  // det -1
  expect(Errc::inval, b);
  b = c;
  b.name = "";
  expect(Errc::inval, b);
  b = c;
  b.model = Distortion::none;
  expect(Errc::inval, b);  // coefficients with model none
  Rig rig;
  rig.add(c);
  try {
    rig.add(c);
    fail_msg("duplicate name accepted");
  } catch (const Error& e) {
    assert_int_equal(static_cast<int>(e.code()), static_cast<int>(Errc::inval));
  }
  assert_int_equal(rig.find("c"), 0);
  assert_int_equal(rig.find("x"), -1);
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_projection_jacobian),  cmocka_unit_test(test_distortion_jacobian),
      cmocka_unit_test(test_behind_camera_not_projected), cmocka_unit_test(test_undistort_round_trip),
      cmocka_unit_test(test_fixed_point_would_not_do), cmocka_unit_test(test_rodrigues),
      cmocka_unit_test(test_centre),                cmocka_unit_test(test_validate),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
