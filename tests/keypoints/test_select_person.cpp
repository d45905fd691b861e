// Cross-view person selection: synthetic rigs with a bystander, and the
// Pose2Sim balancing trial (4 cameras x 100 frames, a background person in
// cam01 and cam02).
#include <algorithm>
#include <cmath>
#include <cstring>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "core/camera/rig.hpp"
#include "core/common/error.hpp"
#include "core/triangulate/select_person.hpp"
#include "core/triangulate/triangulate.hpp"
#include "io/calib/calib.hpp"
#include "io/keypoints/keypoint_folders.hpp"

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
extern "C" {
#include <cmocka.h>
}

#include "common/shared_data.hpp"

using namespace mvfit;

namespace {

// Four cameras on a 4 m circle looking at the origin (y down, z forward).
Rig ring_rig(int n) {
  Rig rig;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * M_PI * i / n;
    Camera c;
    c.name = "c" + std::to_string(i);
    c.width = 1000, c.height = 1000;
    c.fx = c.fy = 1000, c.cx = c.cy = 500;
    const Eigen::Vector3d centre(4 * std::sin(a), -1.0, -4 * std::cos(a));
    const Eigen::Vector3d z = (Eigen::Vector3d(0, -1.0, 0) - centre).normalized();
    const Eigen::Vector3d x = Eigen::Vector3d(0, 1, 0).cross(z).normalized();
    const Eigen::Vector3d y = z.cross(x);
    c.R.row(0) = x.transpose(), c.R.row(1) = y.transpose(), c.R.row(2) = z.transpose();
    c.t = -c.R * centre;
    rig.add(c);
  }
  return rig;
}

// A person: K points around `at`, deterministic jitter.
std::vector<Eigen::Vector3d> body(const Eigen::Vector3d& at, int k) {
  std::vector<Eigen::Vector3d> p;
  for (int i = 0; i < k; ++i)
    p.push_back(at + Eigen::Vector3d(0.3 * std::sin(1.7 * i), -1.7 * i / k, 0.2 * std::cos(2.3 * i)));
  return p;
}

Person2D project(const Camera& c, const std::vector<Eigen::Vector3d>& X, double noise_px, int seed) {
  Person2D p;
  for (size_t i = 0; i < X.size(); ++i) {
    Eigen::Vector2d px;
    const bool front = c.project(X[i], &px);
    const double n1 = noise_px * std::sin(12.9898 * (i + 1) * (seed + 3));
    const double n2 = noise_px * std::cos(78.233 * (i + 1) * (seed + 5));
    p.keypoints.push_back(px.x() + n1);
    p.keypoints.push_back(px.y() + n2);
    p.keypoints.push_back(front ? 0.8 : 0.0);
  }
  return p;
}

}  // namespace

// The bystander comes first in two of four views; selection picks the person
// seen consistently by all four, and people[0] would not.
static void test_synthetic_bystander(void**) {
  const Rig rig = ring_rig(4);
  const int k = 12;
  const auto main_p = body({0, 0, 0}, k);
  const auto other = body({1.2, 0, 1.0}, k);
  std::vector<ViewPeople> views(4);
  for (int v = 0; v < 4; ++v) {
    if (v < 2) views[v].push_back(project(rig[v], other, 1.0, v + 10));
    views[v].push_back(project(rig[v], main_p, 1.0, v));
  }
  PersonSelector sel(rig, k);
  const Selection s = sel.select(views, nullptr);
  assert_int_equal(s.views_used, 4);
  assert_int_equal(s.person[0], 1);
  assert_int_equal(s.person[1], 1);
  assert_int_equal(s.person[2], 0);
  assert_int_equal(s.person[3], 0);
  assert_true(s.error_px < 3.0);
  for (int i = 0; i < k; ++i) assert_true((s.points[i] - main_p[i]).norm() < 0.01);
  // The frame buffer holds the chosen people.
  std::vector<double> buf(4 * k * 3);
  fill_frame(views, s.person, k, buf.data());
  assert_true(buf[0] == views[0][1].keypoints[0]);
  assert_true(buf[3 * k * 2] == views[2][0].keypoints[0]);
}

// A view where only the bystander is visible is left out, not filled with him.
static void test_view_without_main_person(void**) {
  const Rig rig = ring_rig(4);
  const int k = 12;
  const auto main_p = body({0, 0, 0}, k);
  const auto other = body({1.2, 0, 1.0}, k);
  std::vector<ViewPeople> views(4);
  views[0].push_back(project(rig[0], other, 0.5, 1));
  for (int v = 1; v < 4; ++v) views[v].push_back(project(rig[v], main_p, 0.5, v));
  PersonSelector sel(rig, k);
  const Selection s = sel.select(views, nullptr);
  assert_int_equal(s.views_used, 3);
  assert_int_equal(s.person[0], -1);
  // Nobody consistent: one view only.
  std::vector<ViewPeople> lone(4);
  lone[2].push_back(project(rig[2], main_p, 0.5, 2));
  const Selection n = sel.select(lone, nullptr);
  assert_false(n.found());
  for (int c : n.person) assert_int_equal(c, -1);
  assert_true(std::isnan(n.error_px));
}

// Two people each seen consistently by all views: tracking keeps the one closest
// to the previous frame even when the other comes first and fits slightly better.
static void test_tracking(void**) {
  const Rig rig = ring_rig(4);
  const int k = 12;
  const auto a = body({0, 0, 0}, k);
  const auto b = body({1.0, 0, -0.8}, k);
  std::vector<ViewPeople> views(4);
  for (int v = 0; v < 4; ++v) {
    views[v].push_back(project(rig[v], b, 0.2, v));        // b: cleaner detections
    views[v].push_back(project(rig[v], a, 2.0, v + 20));   // a: noisier
  }
  PersonSelector sel(rig, k);
  const Selection first = sel.select(views, nullptr);
  for (int c : first.person) assert_int_equal(c, 0);  // untracked: lowest error = b
  Selection prev;
  prev.views_used = 4;
  prev.person.assign(4, 1);
  for (int i = 0; i < k; ++i) prev.points.push_back(a[i] + Eigen::Vector3d(0.02, 0, 0));
  const Selection tracked = sel.select(views, &prev);
  for (int c : tracked.person) assert_int_equal(c, 1);
  SelectOptions no_track;
  no_track.track = false;
  PersonSelector sel2(rig, k, no_track);
  for (int c : sel2.select(views, &prev).person) assert_int_equal(c, 0);
}

static void test_bad_input(void**) {
  const Rig rig = ring_rig(3);
  PersonSelector sel(rig, 5);
  std::vector<ViewPeople> views(2);
  try {
    sel.select(views, nullptr);
    fail_msg("no error");
  } catch (const Error& e) {
    assert_int_equal(static_cast<int>(e.code()), static_cast<int>(Errc::inval));
  }
  views.resize(3);
  views[1].push_back(Person2D{std::vector<double>(12, 1.0), -1});
  try {
    sel.select(views, nullptr);
    fail_msg("no error");
  } catch (const Error& e) {
    assert_int_equal(static_cast<int>(e.code()), static_cast<int>(Errc::shape));
    assert_non_null(std::strstr(e.what(), "view 1 candidate 0 has 4 keypoints, expected 5"));
  }
  SelectOptions bad;
  bad.max_error_px = -1;
  try {
    PersonSelector s2(rig, 5, bad);
    fail_msg("no error");
  } catch (const Error& e) {
    assert_non_null(std::strstr(e.what(), "max_error_px"));
  }
}

// Mean reprojection error (px) of a frame triangulated with the given choice.
static double choice_error(Triangulator& tri, const std::vector<ViewPeople>& views,
                           const std::vector<int>& choice, int k) {
  std::vector<double> buf(views.size() * k * 3);
  std::vector<TriPoint> X(k);
  fill_frame(views, choice, k, buf.data());
  tri.run(buf.data(), k, X.data());
  double sum = 0;
  int n = 0;
  for (size_t v = 0; v < views.size(); ++v)
    for (int j = 0; j < k; ++j) {
      const double* o = &buf[(v * k + j) * 3];
      if (X[j].status != TriStatus::ok || o[2] < 0.05) continue;
      sum += tri.reprojection_error(static_cast<int>(v), X[j].X, o[0], o[1]), ++n;
    }
  return n ? sum / n : INFINITY;
}

// The Pose2Sim balancing trial: cam01 and cam02 hold a background person in
// every frame (cam01 frame 37 two). In the files as shipped, people[0] happens
// to be the main person everywhere, so naive selection would not fail on them;
// reversing the candidate order (what another detector may well output) makes
// people[0] the bystander. Selection must pick the same main person either way,
// in all four views of all 100 frames, while people[0] fails on the reversed files.
static void test_pose2sim_demo(void**) {
  MVFIT_SKIP_WITHOUT_SHARED_DATA("pose2sim-demo");
  const std::string root = std::string(MVFIT_SHARED_DATA) + "/pose2sim-demo";
  const Rig rig = calib::load(root + "/calibration/Calib_qualisys.toml");
  const auto dirs = io::discover_camera_dirs(root + "/S00_P00_T01_BalancingTrial/pose");
  const KeypointSequence seq = io::read_keypoint_folders(dirs, 25, io::KeypointFormat::automatic);
  assert_int_equal(seq.num_views(), 4);
  assert_int_equal(seq.num_frames(), 100);
  KeypointSequence rev = seq;
  int multi = 0;
  for (auto& frame : rev.people)
    for (auto& view : frame) {
      multi += view.size() > 1;
      std::reverse(view.begin(), view.end());
    }
  assert_true(multi >= 200);  // cam01 and cam02 in every frame
  const std::vector<Selection> sel = select_sequence(seq, rig);
  const std::vector<Selection> sel_rev = select_sequence(rev, rig);
  Triangulator tri(rig);
  int first_is_main = 0, naive_fails = 0;
  std::vector<double> errs;
  double worst_ratio = INFINITY;
  for (int f = 0; f < seq.num_frames(); ++f) {
    const Selection& s = sel[f];
    assert_int_equal(s.views_used, 4);
    assert_true(s.error_px < 30.0);
    errs.push_back(s.error_px);
    for (int v = 0; v < 4; ++v) {
      const int n = static_cast<int>(seq.people[f][v].size());
      assert_int_equal(sel_rev[f].person[v], n - 1 - s.person[v]);  // the same person
    }
    first_is_main += s.person == std::vector<int>(4, 0);
    // Naive people[0] on the reversed files versus the selection.
    const double naive = choice_error(tri, rev.people[f], std::vector<int>(4, 0), 25);
    const double chosen = choice_error(tri, rev.people[f], sel_rev[f].person, 25);
    naive_fails += sel_rev[f].person != std::vector<int>(4, 0);
    worst_ratio = std::min(worst_ratio, naive / chosen);
  }
  std::sort(errs.begin(), errs.end());
  std::printf("pose2sim demo: selected median reprojection error: median over frames %.2f px, "
              "max %.2f px; people[0] is the selection in %d/100 frames as shipped; on reversed "
              "files people[0] is wrong in %d/100 frames, its mean error >= %.1fx the selection's\n",
              errs[50], errs.back(), first_is_main, naive_fails, worst_ratio);
  assert_int_equal(naive_fails, 100);
  assert_true(worst_ratio > 3.0);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_synthetic_bystander),
      cmocka_unit_test(test_view_without_main_person),
      cmocka_unit_test(test_tracking),
      cmocka_unit_test(test_bad_input),
      cmocka_unit_test(test_pose2sim_demo),
  };
  return mvfit_test_exit(cmocka_run_group_tests(tests, nullptr, nullptr));
}
